//! The linearly transformed cosine distribution (Heitz, Dupuy, Hill, Neubelt 2016).
//!
//! A direction `w_o` drawn from the clamped cosine `D_o(w_o) = max(0, w_o.z) / pi` is mapped to
//! `w = M w_o / |M w_o|`. The density of `w` is (paper, eq. 1)
//! `D(w) = D_o(M^-1 w / |M^-1 w|) |det M^-1| / |M^-1 w|^3`.

use crate::brdf::Lambert;
use crate::polygon::{Polygon, Sides, transformed_form_factor};
use glam::{DMat3, DVec2, DVec3};
use std::f64::consts::FRAC_1_PI;

/// The mass `∫_{z>0} D` of the LTC with inverse matrix `m_inv` above the horizon, in closed
/// form: the horizon maps to the half-space `{w_o : n . w_o > 0}`, `n = M^T e_z`, of the
/// clamped cosine, whose mass there is `(1 + n.z / |n|) / 2`. 0 for a matrix without a finite
/// inverse.
#[must_use]
pub fn horizon_mass(m_inv: DMat3) -> f64 {
    horizon_mass_from_m(m_inv.inverse())
}

/// [`horizon_mass`] from `M` itself (only its third row is read), for callers that already
/// hold it. 0 for a matrix that is not finite or whose third row is 0.
#[must_use]
pub fn horizon_mass_from_m(m: DMat3) -> f64 {
    let n = m.row(2);
    let mass = 0.5 * (1.0 + n.z / n.length());
    if mass.is_finite() { mass } else { 0.0 }
}

/// An LTC: the matrix `M`, its inverse and `|det M^-1|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ltc {
    m: DMat3,
    m_inv: DMat3,
    det_m_inv: f64,
}

/// Error for a matrix that cannot define an LTC.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("LTC matrix is singular, not finite or flips orientation (det M^-1 = {0})")]
pub struct SingularMatrix(pub f64);

impl Ltc {
    /// The clamped cosine itself (`M = I`): the diffuse case.
    pub const IDENTITY: Self = Self { m: DMat3::IDENTITY, m_inv: DMat3::IDENTITY, det_m_inv: 1.0 };

    /// An LTC from `M^-1`. The determinant must be finite and positive (a negative one would
    /// mirror the lobe; scale `M^-1` by -1 to fix that, the distribution is scale invariant).
    pub fn from_m_inv(m_inv: DMat3) -> Result<Self, SingularMatrix> {
        let det = m_inv.determinant();
        if !det.is_finite() || det <= 0.0 || !m_inv.is_finite() {
            return Err(SingularMatrix(det));
        }
        Ok(Self { m: m_inv.inverse(), m_inv, det_m_inv: det })
    }

    /// An LTC from `M`.
    pub fn from_m(m: DMat3) -> Result<Self, SingularMatrix> {
        Self::from_m_inv(m.inverse())
    }

    /// `M`.
    #[must_use]
    pub fn m(&self) -> DMat3 {
        self.m
    }

    /// `M^-1`.
    #[must_use]
    pub fn m_inv(&self) -> DMat3 {
        self.m_inv
    }

    /// The density `D(w)` for a unit direction `w` (paper, eq. 1). Written without square roots:
    /// `D = max(0, (M^-1 w).z) / pi * det(M^-1) / |M^-1 w|^4`.
    #[must_use]
    pub fn eval(&self, w: DVec3) -> f64 {
        let wo = self.m_inv * w;
        let len2 = wo.length_squared();
        if wo.z <= 0.0 || len2 == 0.0 {
            return 0.0;
        }
        wo.z * FRAC_1_PI * self.det_m_inv / (len2 * len2)
    }

    /// The LTC is normalised, so its pdf is `eval`.
    #[must_use]
    pub fn pdf(&self, w: DVec3) -> f64 {
        self.eval(w)
    }

    /// Samples `w = M w_o / |M w_o|` with `w_o` cosine distributed (paper, section 3.2).
    #[must_use]
    pub fn sample(&self, u: DVec2) -> DVec3 {
        (self.m * Lambert.sample(u)).normalize_or(DVec3::Z)
    }

    /// `∫_P D(w) dw` over the polygon (paper, eq. 10): transform the vertices by `M^-1` and take
    /// the clipped form factor of the image.
    #[must_use]
    pub fn integrate(&self, polygon: &Polygon, sides: Sides) -> f64 {
        transformed_form_factor(polygon, sides, self.m_inv, false)
    }

    /// `∫_{P ∩ H+} D(w) dw`: the light clipped to the surface's upper hemisphere first. This is
    /// what shading uses: the BRDF is zero below the horizon, so the LTC's leaked mass there must
    /// not pick up light, and a light below the surface gives exactly 0.
    #[must_use]
    pub fn integrate_above_horizon(&self, polygon: &Polygon, sides: Sides) -> f64 {
        transformed_form_factor(polygon, sides, self.m_inv, true)
    }
}
