//! Per-light corrections of the table's specular: Schlick Fresnel and the lobe's shape taken at
//! the light instead of averaged over the lobe.
//!
//! The table gives every light the lobe's averages. Its Fresnel split (Heitz et al. 2016, sec.
//! 4: `specular = LTC integral * (f0 norm + (1 - f0) fresnel)`) gives every light the Schlick
//! weight averaged over the lobe, `fresnel / norm`; and `norm * D_ltc` stands for `f cos`
//! everywhere, exact in total (the norm is the lobe's albedo) but not direction by direction.
//! Both are right for a light that covers the lobe and wrong for one that covers a part of it:
//! at grazing views a light near the mirror direction sees `V.H` near `V.z` and a Schlick weight
//! several times the average (for `f0 = 0.04` the split under-lights it up to 6x), and a light
//! off the lobe's peak, in its tail or at the horizon sees the fitted LTC's shape error
//! directly (measured with the validation crate's configs, where these set most of the large
//! errors).
//!
//! Here both are taken where the light is. The clipped image's vector form factor `F` (whose
//! `z` is the LTC integral `I`) points at the image's solid-angle centroid in the LTC's space;
//! `M F` maps that direction `L` back to the surface (the light's own direction in the limit of
//! a small light, a representative one otherwise). There
//! - [`Fresnel::PerLight`] takes the Schlick weight `w_light = (1 - V.H)^5`;
//! - [`LobeShape::PerLight`] takes the ratio `r = f cos(L) / (norm D_ltc(L))` of the true
//!   lobe to the table's stand-in for it (GGX, the shading API's BRDF), which scales the
//!   integral.
//!
//! Each is blended toward the table's average by the share `s = min(1, I / h)` of the LTC's
//! mass above the horizon (`h`) that the light holds: the Fresnel weight as `s w_lobe + (1 - s)
//! w_light`, the ratio as `t + (1 - t) r` with `t = s^(1/3)`. So a light holding all of the lobe
//! shades exactly as the table does (whose totals are exact), and a small light gets the true
//! BRDF at its direction (`s -> 0`, exact in the limit). The blends are heuristics measured
//! against the Monte Carlo ground truth in `polylight-validation` (`tests/accuracy.rs`, the
//! `accuracy_cached` example). For the ratio, a larger exponent on `s` trusts the point ratio
//! over more of the light (lower medians), a smaller one less; 1/3 is the one that keeps every
//! bucket of both config sets below the published table's error in the same mode (the
//! exponents compared and their figures are in `docs/accuracy.md`).
//!
//! Costs over the table's shading: one 3x3 product, a normalisation and the Schlick weight per
//! light; the ratio adds one GGX evaluation and one LTC density. The integral is the same.

use crate::brdf::Ggx;
use crate::brdf::fresnel::schlick_weight;
use crate::ltc::horizon_mass_from_m;
use crate::polygon::{Polygon, Sides, clipped_vector_form_factor};
use crate::shade::SpecularLobe;
use crate::table::{LtcTable, TableEntry};
use glam::{DMat3, DVec3};

/// How specular shading weighs Schlick's Fresnel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Fresnel {
    /// The table's two terms, `f0 norm + (1 - f0) fresnel`, for every light: what engines that
    /// read these tables do.
    #[default]
    Split,
    /// The weight at the light's own direction, blended toward the lobe average by the share
    /// of the lobe the light holds.
    PerLight,
}

/// What specular shading takes for the lobe's shape.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LobeShape {
    /// The table's LTC alone, `norm * D_ltc`: what engines that read these tables do.
    #[default]
    Ltc,
    /// The LTC scaled by the ratio of the true lobe to it at the light's direction, blended
    /// toward 1 by the share of the lobe the light holds.
    PerLight,
}

/// The specular shading mode: Fresnel and lobe, each the table's or per light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SpecularMode {
    /// How Schlick's Fresnel is weighed.
    pub fresnel: Fresnel,
    /// What stands for the lobe's shape.
    pub lobe: LobeShape,
}

impl SpecularMode {
    /// The table alone (the default): [`crate::shade()`]'s specular, bit for bit.
    pub const TABLE: Self = Self { fresnel: Fresnel::Split, lobe: LobeShape::Ltc };
    /// Per-light Fresnel, the table's lobe.
    pub const PER_LIGHT_FRESNEL: Self = Self { fresnel: Fresnel::PerLight, lobe: LobeShape::Ltc };
    /// The lobe per light, the table's Fresnel split.
    pub const PER_LIGHT_LOBE: Self = Self { fresnel: Fresnel::Split, lobe: LobeShape::PerLight };
    /// Fresnel and lobe both per light: the most accurate.
    pub const PER_LIGHT: Self = Self { fresnel: Fresnel::PerLight, lobe: LobeShape::PerLight };

    /// A short name: `table`, `per-light-fresnel`, `per-light` or `per-light-lobe`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match (self.fresnel, self.lobe) {
            (Fresnel::Split, LobeShape::Ltc) => "table",
            (Fresnel::PerLight, LobeShape::Ltc) => "per-light-fresnel",
            (Fresnel::PerLight, LobeShape::PerLight) => "per-light",
            (Fresnel::Split, LobeShape::PerLight) => "per-light-lobe",
        }
    }
}

impl std::fmt::Display for SpecularMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The GGX lobe of one view and material, ready to shade lights per light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerLightLobe {
    /// Local frame to the LTC's space (the table's `M^-1` composed with the view's azimuth).
    m_inv: DMat3,
    /// The LTC's space to the local frame (zero for a singular `M^-1`).
    m: DMat3,
    /// `|det M^-1|`, the density's scale.
    det_m_inv: f64,
    /// The BRDF the ratio compares the LTC with.
    ggx: Ggx,
    /// Unit local view.
    view: DVec3,
    /// The table's `norm`.
    norm: f64,
    /// `fresnel / norm`: the lobe's average Schlick weight (0 where `norm` is not positive).
    lobe_weight: f64,
    /// The LTC's mass above the horizon: the integral of a light holding all of the lobe.
    horizon_mass: f64,
}

/// One light's LTC integral, Schlick weight and lobe ratio: its specular for any `f0`
/// ([`LightTerms::specular`]), e.g. one per colour channel from one integral.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    /// The LTC integral, clipped to the horizon, in [0, 1].
    pub integral: f64,
    /// The table's `norm`.
    pub norm: f64,
    /// The Schlick weight `(1 - V.H)^5` given to the light, in [0, 1].
    pub weight: f64,
    /// The factor on the integral for the lobe's shape at the light (1 for [`LobeShape::Ltc`]),
    /// finite and not negative; `integral * ratio <= 1`, so no light reflects more than the
    /// lobe's albedo `norm`.
    pub ratio: f64,
}

impl LightTerms {
    /// `integral * norm * ratio * (f0 + (1 - f0) weight)`.
    #[must_use]
    pub fn specular(&self, f0: f64) -> f64 {
        self.integral * self.norm * self.ratio * (f0 + (1.0 - f0) * self.weight)
    }
}

impl PerLightLobe {
    /// Looks up the lobe for GGX `alpha` and unit local `view`, as [`SpecularLobe::unit`] does.
    /// A view at the horizon (`z = 0`) gets a lobe ratio of `t` (GGX is 0 there by
    /// convention); renderers shade such views black before they get here.
    #[must_use]
    pub fn new(table: &LtcTable, alpha: f64, view: DVec3) -> Self {
        let (lobe, entry) = SpecularLobe::unit(table, alpha, view);
        Self::from_lookup(lobe, entry, alpha, view)
    }

    /// [`Self::new`] from a lookup already made: `lobe` and `entry` as [`SpecularLobe::unit`]
    /// returns them for the same `alpha` and `view` (a renderer that also needs the table's
    /// albedo per colour channel looks up once).
    #[must_use]
    pub fn from_lookup(lobe: SpecularLobe, entry: TableEntry, alpha: f64, view: DVec3) -> Self {
        let norm = f64::from(entry.norm);
        let lobe_weight = if norm > 0.0 { (f64::from(entry.fresnel) / norm).clamp(0.0, 1.0) } else { 0.0 };
        // Tables are only checked finite, and bilinear filtering could in principle land on a
        // singular matrix: then there is no direction to map back, the horizon mass is 0 and
        // every light gets the table's averages, never NaN.
        let m_inv = lobe.m_inv;
        let det_m_inv = m_inv.determinant().abs();
        let invertible = det_m_inv.is_normal();
        let m = if invertible { m_inv.inverse() } else { DMat3::ZERO };
        let horizon_mass = if invertible { horizon_mass_from_m(m) } else { 0.0 };
        Self {
            m_inv,
            m,
            det_m_inv,
            ggx: Ggx::new(alpha),
            view: view.normalize_or_zero(),
            norm,
            lobe_weight,
            horizon_mass,
        }
    }

    /// The LTC's mass above the horizon ([`crate::ltc::horizon_mass`]): the integral of a light that holds
    /// the whole lobe.
    #[must_use]
    pub fn horizon_mass(&self) -> f64 {
        self.horizon_mass
    }

    /// The light's terms in `mode` (light clipped to the horizon first, as
    /// [`SpecularLobe::integrate`] does; the same integral bit for bit).
    #[must_use]
    pub fn integrate(&self, polygon: &Polygon, sides: Sides, mode: SpecularMode) -> LightTerms {
        let table = LightTerms { integral: 0.0, norm: self.norm, weight: self.lobe_weight, ratio: 1.0 };
        let Some(f) = clipped_vector_form_factor(polygon, sides, self.m_inv, true) else { return table };
        let integral = f.z.max(0.0);
        let towards_light = (self.m * f).normalize_or_zero();
        // The share of the lobe's mass above the horizon that the light holds.
        let share = if self.horizon_mass > 0.0 { (integral / self.horizon_mass).min(1.0) } else { 1.0 };
        let weight = match mode.fresnel {
            Fresnel::Split => self.lobe_weight,
            Fresnel::PerLight => {
                let half = (self.view + towards_light).normalize_or_zero();
                share * self.lobe_weight + (1.0 - share) * schlick_weight(self.view.dot(half))
            }
        };
        let ratio = match mode.lobe {
            LobeShape::Ltc => 1.0,
            LobeShape::PerLight => {
                let stand_in = self.norm * self.ltc_density(towards_light);
                let ratio = self.ggx.eval_cos(self.view, towards_light) / stand_in;
                // A direction where the LTC has no density (a light only grazing its support)
                // has no ratio to take: the table's shape stands.
                let ratio = if ratio.is_finite() { ratio } else { 1.0 };
                let t = share.cbrt();
                // No light reflects more than the whole lobe, `norm` (with F = 1): the point
                // ratio of a light whose LTC density is far from uniform cannot overshoot that.
                (t + (1.0 - t) * ratio).min(1.0 / integral)
            }
        };
        LightTerms { integral, weight, ratio, ..table }
    }

    /// The LTC's density at unit `w` (paper, eq. 1, as [`crate::Ltc::eval`]), 0 for a singular
    /// matrix. `|det M^-1|` keeps it non-negative for any table; a matrix with a negative
    /// determinant flips the image's winding, so its lights integrate to 0 and never get here
    /// with a ratio that matters.
    fn ltc_density(&self, w: DVec3) -> f64 {
        let wo = self.m_inv * w;
        let len2 = wo.length_squared();
        if wo.z <= 0.0 || len2 == 0.0 || !self.det_m_inv.is_normal() {
            return 0.0;
        }
        wo.z * std::f64::consts::FRAC_1_PI * self.det_m_inv / (len2 * len2)
    }
}

/// Specular of the origin (normal +z) lit by `polygon`, for GGX `alpha`, Schlick `f0` and unit
/// local `view`, in `mode`; the light clipped to the horizon. [`SpecularMode::TABLE`] is
/// [`SpecularLobe::integrate`] (as [`crate::shade()`]) bit for bit; the others go through
/// [`PerLightLobe`].
#[must_use]
pub fn specular_with(
    table: &LtcTable,
    alpha: f64,
    f0: f64,
    view: DVec3,
    polygon: &Polygon,
    sides: Sides,
    mode: SpecularMode,
) -> f64 {
    if mode == SpecularMode::TABLE {
        return SpecularLobe::new(table, alpha, f0, view).integrate(polygon, sides);
    }
    PerLightLobe::new(table, alpha, view).integrate(polygon, sides, mode).specular(f0)
}
