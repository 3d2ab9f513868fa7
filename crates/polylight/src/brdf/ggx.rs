//! Isotropic GGX (Trowbridge-Reitz) microfacet BRDF with height-correlated Smith masking.
//!
//! Vocabulary follows pbrt: `d` (normal distribution), `lambda`, `g1`, `g2`, `pdf`, `sample_wm`.
//! All directions are unit vectors in the local frame (normal +z).

use glam::{DVec2, DVec3};
use std::f64::consts::{PI, TAU};

/// The isotropic GGX distribution with parameter `alpha` (alpha = roughness^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ggx {
    alpha: f64,
}

/// Error returned by [`Ggx::try_new`].
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("alpha = {0} is outside [{min}, 1]", min = Ggx::ALPHA_MIN)]
pub struct AlphaOutOfRange(pub f64);

impl Ggx {
    /// Smallest supported alpha. Below it the lobe is narrower (about 0.006 degrees) than
    /// the angular resolution of an f32 unit vector near the peak (about 3e-4 rad), so the
    /// f32 shading path could not resolve it and the fitted matrices lose precision.
    pub const ALPHA_MIN: f64 = 1e-4;

    /// GGX with `alpha` clamped to `[ALPHA_MIN, 1]`; NaN becomes `ALPHA_MIN`.
    #[must_use]
    pub fn new(alpha: f64) -> Self {
        let alpha = if alpha.is_nan() { Self::ALPHA_MIN } else { alpha.clamp(Self::ALPHA_MIN, 1.0) };
        Self { alpha }
    }

    /// GGX with `alpha` in `[ALPHA_MIN, 1]`, or an error naming the value.
    pub fn try_new(alpha: f64) -> Result<Self, AlphaOutOfRange> {
        if (Self::ALPHA_MIN..=1.0).contains(&alpha) { Ok(Self { alpha }) } else { Err(AlphaOutOfRange(alpha)) }
    }

    /// GGX from perceptual roughness (`alpha = roughness^2`, then clamped as in [`Ggx::new`]).
    #[must_use]
    pub fn from_roughness(roughness: f64) -> Self {
        Self::new(roughness * roughness)
    }

    /// The GGX parameter.
    #[must_use]
    pub fn alpha(self) -> f64 {
        self.alpha
    }

    /// Normal distribution `D(m) = alpha^2 / (pi (m.z^2 (alpha^2 - 1) + 1)^2)` for unit `m`, zero
    /// for m.z <= 0.
    ///
    /// Walter et al., "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007, eq. 33.
    #[must_use]
    pub fn d(self, m: DVec3) -> f64 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        // Equal to m.z^2 (a2 - 1) + 1 for unit m, without its cancellation near the peak
        // (relative error eps / alpha^2 there).
        let t = (m.x * m.x + m.y * m.y) + m.z * m.z * a2;
        a2 / (PI * t * t)
    }

    /// Smith `Lambda(w) = (sqrt(1 + alpha^2 tan^2 theta) - 1) / 2`; infinite at and below the horizon.
    ///
    /// Heitz, "Understanding the Masking-Shadowing Function", JCGT 3(2) 2014, eq. 72. Written as
    /// `x / (2 (sqrt(1 + x) + 1))` to stay accurate when `alpha tan theta` is small.
    #[must_use]
    pub fn lambda(self, w: DVec3) -> f64 {
        if w.z <= 0.0 {
            return f64::INFINITY;
        }
        let tan2 = (w.x * w.x + w.y * w.y) / (w.z * w.z);
        let x = self.alpha * self.alpha * tan2;
        x / (2.0 * ((1.0 + x).sqrt() + 1.0))
    }

    /// Smith masking `G1(w) = 1 / (1 + Lambda(w))`.
    #[must_use]
    pub fn g1(self, w: DVec3) -> f64 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Height-correlated masking-shadowing `G2 = 1 / (1 + Lambda(V) + Lambda(L))`
    /// (Heitz 2014, eq. 99).
    #[must_use]
    pub fn g2(self, v: DVec3, l: DVec3) -> f64 {
        1.0 / (1.0 + self.lambda(v) + self.lambda(l))
    }

    /// The fitted lobe `f * cos(theta_L) = D(H) G2(V, L) / (4 V.z)` with Fresnel 1; zero when
    /// either direction is at or below the horizon.
    #[must_use]
    pub fn eval_cos(self, v: DVec3, l: DVec3) -> f64 {
        if v.z <= 0.0 || l.z <= 0.0 {
            return 0.0;
        }
        let h = v + l;
        let len2 = h.length_squared();
        if len2 == 0.0 {
            return 0.0;
        }
        let h = h / len2.sqrt();
        self.d(h) * self.g2(v, l) / (4.0 * v.z)
    }

    /// Density of visible normals `D_V(m) = G1(V) max(0, V.m) D(m) / V.z`
    /// (Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), eq. 1).
    #[must_use]
    pub fn pdf_wm(self, v: DVec3, m: DVec3) -> f64 {
        if v.z <= 0.0 {
            return 0.0;
        }
        self.g1(v) * v.dot(m).max(0.0) * self.d(m) / v.z
    }

    /// Samples a visible normal from `D_V` with the spherical-cap method
    /// (Dupuy and Benyoub, "Sampling Visible GGX Normals with Spherical Caps", HPG 2023, listing 3).
    #[must_use]
    pub fn sample_wm(self, v: DVec3, u: DVec2) -> DVec3 {
        // Stretch the view into the configuration where the microsurface is a unit hemisphere.
        let vh = DVec3::new(self.alpha * v.x, self.alpha * v.y, v.z).normalize();
        let phi = TAU * u.x;
        let z = (1.0 - u.y) * (1.0 + vh.z) - vh.z;
        let sin_theta = (1.0 - z * z).clamp(0.0, 1.0).sqrt();
        let cap = DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), z);
        let hh = cap + vh;
        DVec3::new(self.alpha * hh.x, self.alpha * hh.y, hh.z.max(0.0)).normalize_or(DVec3::Z)
    }

    /// Samples a light direction by reflecting `V` about a visible normal; may fall below the
    /// horizon (then `eval_cos` is 0 and the sample carries no energy).
    #[must_use]
    pub fn sample_l(self, v: DVec3, u: DVec2) -> DVec3 {
        let m = self.sample_wm(v, u);
        2.0 * v.dot(m) * m - v
    }

    /// Solid-angle density of [`Ggx::sample_l`]: `D_V(H) / (4 V.H) = G1(V) D(H) / (4 V.z)`.
    #[must_use]
    pub fn pdf_l(self, v: DVec3, l: DVec3) -> f64 {
        let h = v + l;
        let len2 = h.length_squared();
        if len2 == 0.0 || v.z <= 0.0 {
            return 0.0;
        }
        let h = h / len2.sqrt();
        if v.dot(h) <= 0.0 {
            return 0.0;
        }
        self.g1(v) * self.d(h) / (4.0 * v.z)
    }
}
