//! Shading one point by one polygonal light with the LTC tables.

use crate::brdf::Ggx;
use crate::horizon::transformed_sphere_form_factor;
use crate::polygon::{Polygon, Sides, form_factor, transformed_form_factor};
use crate::table::{LtcTable, TableEntry};
use glam::{DMat3, DVec3};

/// How shading treats the part of a light below the horizon.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Horizon {
    /// Clip the light to the true horizon, transform, clip to the LTC's hemisphere: exact.
    #[default]
    Clip,
    /// No clipping: the unclipped vector form factor through the horizon-clipped sphere
    /// integral ([`crate::horizon`]); cheaper, approximate for lights crossing the horizon.
    SphereApproximation,
}

/// Specular and diffuse response of a point to a light of unit radiance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shading {
    /// LTC estimate of `∫_light f_GGX cos F dL` (Schlick F).
    pub specular: f64,
    /// `(1/pi) ∫_light max(0, L.z) dL`: the clipped form factor.
    pub diffuse: f64,
}

/// The specular lobe for one view and material: the filtered table entry as an LTC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularLobe {
    /// `M^-1` composed with the rotation that brings the view into the xz-plane.
    pub m_inv: DMat3,
    /// `f0 norm + (1 - f0) fresnel`.
    pub albedo: f64,
}

impl SpecularLobe {
    /// Looks up the lobe for GGX `alpha` (clamped to `[Ggx::ALPHA_MIN, 1]`), Schlick `f0`, and a
    /// unit local view (normal +z; any azimuth, z clamped to [0, 1]).
    #[must_use]
    pub fn new(table: &LtcTable, alpha: f64, f0: f64, view: DVec3) -> Self {
        let (lobe, entry) = Self::unit(table, alpha, view);
        Self { albedo: entry.albedo(f0), ..lobe }
    }

    /// The lobe with albedo 1, and the filtered table entry it came from (whose `norm` and
    /// `fresnel` give the albedo for any f0, e.g. per colour channel), from one lookup.
    #[must_use]
    pub fn unit(table: &LtcTable, alpha: f64, view: DVec3) -> (Self, TableEntry) {
        let roughness = Ggx::new(alpha).alpha().sqrt();
        let entry = table.lookup(roughness as f32, view.z as f32);
        // Rotate about z so the view's azimuth is 0, the frame the table was fitted in.
        let azimuth = DVec3::new(view.x, view.y, 0.0).try_normalize().unwrap_or(DVec3::X);
        let to_view_frame =
            DMat3::from_cols(DVec3::new(azimuth.x, -azimuth.y, 0.0), DVec3::new(azimuth.y, azimuth.x, 0.0), DVec3::Z);
        (Self { m_inv: entry.m_inv_matrix() * to_view_frame, albedo: 1.0 }, entry)
    }

    /// The LTC specular integral times the albedo, light clipped to the horizon first.
    #[must_use]
    pub fn integrate(&self, polygon: &Polygon, sides: Sides) -> f64 {
        self.albedo * transformed_form_factor(polygon, sides, self.m_inv, true)
    }

    /// [`SpecularLobe::integrate`] with the horizon treatment chosen.
    #[must_use]
    pub fn integrate_with(&self, polygon: &Polygon, sides: Sides, horizon: Horizon) -> f64 {
        match horizon {
            Horizon::Clip => self.integrate(polygon, sides),
            Horizon::SphereApproximation => self.albedo * transformed_sphere_form_factor(polygon, sides, self.m_inv),
        }
    }
}

/// Specular and diffuse shading of the origin (normal +z) by `polygon`, for GGX `alpha`,
/// Schlick `f0` and unit local `view`.
#[must_use]
pub fn shade(table: &LtcTable, alpha: f64, f0: f64, view: DVec3, polygon: &Polygon, sides: Sides) -> Shading {
    let lobe = SpecularLobe::new(table, alpha, f0, view);
    Shading { specular: lobe.integrate(polygon, sides), diffuse: form_factor(polygon, sides) }
}

/// [`shade`] with the horizon treatment chosen (the diffuse term too).
#[must_use]
pub fn shade_with(
    table: &LtcTable,
    alpha: f64,
    f0: f64,
    view: DVec3,
    polygon: &Polygon,
    sides: Sides,
    horizon: Horizon,
) -> Shading {
    let lobe = SpecularLobe::new(table, alpha, f0, view);
    let diffuse = match horizon {
        Horizon::Clip => form_factor(polygon, sides),
        Horizon::SphereApproximation => transformed_sphere_form_factor(polygon, sides, DMat3::IDENTITY),
    };
    Shading { specular: lobe.integrate_with(polygon, sides, horizon), diffuse }
}
