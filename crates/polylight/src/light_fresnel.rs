//! Schlick Fresnel weighted per light instead of per lobe.
//!
//! The table's split (Heitz et al. 2016, sec. 4: `specular = LTC integral * (f0 norm + (1 -
//! f0) fresnel)`) gives every light the Fresnel weight averaged over the whole lobe, `fresnel /
//! norm`. That average is right for a light that covers the lobe and wrong for one that covers
//! a part of it where `(1 - V.H)^5` differs from the average: at grazing views a light near the
//! mirror direction sees `V.H` near `V.z` and a weight several times the lobe's average, so for
//! `f0 = 0.04` the split under-lights it by up to 6x (measured with the validation crate's
//! configs, where it sets most of the large errors at grazing views).
//!
//! Here the weight is taken where the light is. The clipped image's vector form factor `F`
//! (whose `z` is the LTC integral `I`) points at the image's solid-angle centroid in the LTC's
//! space; `M F` maps that direction back to the surface (the light's own direction in the limit
//! of a small light, a representative one otherwise), and `w_light = (1 - V.H)^5` there. The
//! weight used is `s w_lobe + (1 - s) w_light`, with `s = min(1, I / h)` the share of the LTC's
//! mass above the horizon (`h`) that the light holds: the lobe average for a light holding all
//! of it (so a light covering the hemisphere shades exactly as the split does), the light's own
//! weight for a small light (`s -> 0`, exact in the limit). The linear blend is a heuristic,
//! not tuned (`I^2` and `sqrt(I)` blends were measured and did no better); its accuracy is
//! measured against the Monte Carlo ground truth in `polylight-validation` (`tests/accuracy.rs`).
//!
//! Costs one 3x3 product, a normalisation and the weight per light over the split; the
//! integral is the same.

use crate::brdf::fresnel::schlick_weight;
use crate::ltc::horizon_mass;
use crate::polygon::{Polygon, Sides, clipped_vector_form_factor};
use crate::shade::SpecularLobe;
use crate::table::LtcTable;
use glam::{DMat3, DVec3};

/// How specular shading weighs Schlick's Fresnel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fresnel {
    /// The table's two terms, `f0 norm + (1 - f0) fresnel`, for every light: what engines that
    /// read these tables do.
    #[default]
    Split,
    /// The weight at the light's own direction, blended toward the lobe average by the share
    /// of the lobe the light holds ([`LightFresnelLobe`]).
    PerLight,
}

/// The GGX lobe of one view and material, ready to shade lights with per-light Fresnel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightFresnelLobe {
    /// Local frame to the LTC's space (the table's `M^-1` composed with the view's azimuth).
    m_inv: DMat3,
    /// The LTC's space to the local frame.
    m: DMat3,
    /// Unit local view.
    view: DVec3,
    /// The table's `norm`.
    norm: f64,
    /// `fresnel / norm`: the lobe's average Schlick weight (0 where `norm` is not positive).
    lobe_weight: f64,
    /// The LTC's mass above the horizon: the integral of a light holding all of the lobe.
    horizon_mass: f64,
}

/// One light's LTC integral and Schlick weight: its specular for any `f0`
/// ([`LightFresnel::specular`]), e.g. one per colour channel from one integral.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightFresnel {
    /// The LTC integral, clipped to the horizon, in [0, 1].
    pub integral: f64,
    /// The table's `norm`.
    pub norm: f64,
    /// The Schlick weight `(1 - V.H)^5` given to the light, in [0, 1].
    pub weight: f64,
}

impl LightFresnel {
    /// `integral * norm * (f0 + (1 - f0) weight)`.
    #[must_use]
    pub fn specular(&self, f0: f64) -> f64 {
        self.integral * self.norm * (f0 + (1.0 - f0) * self.weight)
    }
}

impl LightFresnelLobe {
    /// Looks up the lobe for GGX `alpha` and unit local `view`, as [`SpecularLobe::unit`] does.
    #[must_use]
    pub fn new(table: &LtcTable, alpha: f64, view: DVec3) -> Self {
        let (lobe, entry) = SpecularLobe::unit(table, alpha, view);
        let norm = f64::from(entry.norm);
        let lobe_weight = if norm > 0.0 { (f64::from(entry.fresnel) / norm).clamp(0.0, 1.0) } else { 0.0 };
        let view = view.normalize_or_zero();
        // Tables are only checked finite, and bilinear filtering could in principle land on a
        // singular matrix: then there is no direction to map back, the horizon mass is 0 and
        // every light gets the lobe average (the split), never NaN.
        let invertible = lobe.m_inv.determinant().is_normal();
        let m = if invertible { lobe.m_inv.inverse() } else { DMat3::ZERO };
        let horizon_mass = if invertible { horizon_mass(lobe.m_inv) } else { 0.0 };
        Self { m_inv: lobe.m_inv, m, view, norm, lobe_weight, horizon_mass }
    }

    /// The LTC's mass above the horizon ([`horizon_mass`]): the integral of a light that holds
    /// the whole lobe.
    #[must_use]
    pub fn horizon_mass(&self) -> f64 {
        self.horizon_mass
    }

    /// The light's integral and weight (light clipped to the horizon first, as
    /// [`SpecularLobe::integrate`] does; the same integral bit for bit).
    #[must_use]
    pub fn integrate(&self, polygon: &Polygon, sides: Sides) -> LightFresnel {
        let Some(f) = clipped_vector_form_factor(polygon, sides, self.m_inv, true) else {
            return LightFresnel { integral: 0.0, norm: self.norm, weight: self.lobe_weight };
        };
        let integral = f.z.max(0.0);
        let towards_light = (self.m * f).normalize_or_zero();
        let half = (self.view + towards_light).normalize_or_zero();
        let light_weight = schlick_weight(self.view.dot(half));
        // The share of the lobe's mass above the horizon that the light holds.
        let share = if self.horizon_mass > 0.0 { (integral / self.horizon_mass).min(1.0) } else { 1.0 };
        LightFresnel { integral, norm: self.norm, weight: share * self.lobe_weight + (1.0 - share) * light_weight }
    }
}

/// The specular of `polygon` with `fresnel`: [`SpecularLobe::integrate`] (as
/// [`crate::shade()`]) for [`Fresnel::Split`], [`specular_light_fresnel`] for
/// [`Fresnel::PerLight`].
#[must_use]
pub fn specular_with(
    table: &LtcTable,
    alpha: f64,
    f0: f64,
    view: DVec3,
    polygon: &Polygon,
    sides: Sides,
    fresnel: Fresnel,
) -> f64 {
    match fresnel {
        Fresnel::Split => SpecularLobe::new(table, alpha, f0, view).integrate(polygon, sides),
        Fresnel::PerLight => specular_light_fresnel(table, alpha, f0, view, polygon, sides),
    }
}

/// Specular of the origin (normal +z) lit by `polygon`, for GGX `alpha`, Schlick `f0` and unit
/// local `view`, with per-light Fresnel ([`LightFresnelLobe`]); the light clipped to the
/// horizon.
#[must_use]
pub fn specular_light_fresnel(
    table: &LtcTable,
    alpha: f64,
    f0: f64,
    view: DVec3,
    polygon: &Polygon,
    sides: Sides,
) -> f64 {
    LightFresnelLobe::new(table, alpha, view).integrate(polygon, sides).specular(f0)
}
