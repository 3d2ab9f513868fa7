//! The Lambertian (diffuse) BRDF.

use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_PI, TAU};

/// Lambertian reflection with unit albedo: `f cos = max(0, L.z) / pi`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lambert;

impl Lambert {
    /// `f * cos(theta_L)`, zero below the horizon.
    #[must_use]
    pub fn eval_cos(self, l: DVec3) -> f64 {
        l.z.max(0.0) * FRAC_1_PI
    }

    /// Cosine-weighted hemisphere sample (Malley's method on the unit disk).
    #[must_use]
    pub fn sample(self, u: DVec2) -> DVec3 {
        let r = u.x.sqrt();
        let phi = TAU * u.y;
        let z = (1.0 - u.x).max(0.0).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }

    /// Solid-angle density of [`Lambert::sample`].
    #[must_use]
    pub fn pdf(self, l: DVec3) -> f64 {
        self.eval_cos(l)
    }
}
