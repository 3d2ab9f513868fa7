//! The sphere approximation of the horizon-clipped form factor in f64 lanes:
//! `polylight::horizon::{clipped_cap_form_factor, sphere_form_factor}` four points at a time.

use super::lanes64::{D, D3, nan_to};
use std::f64::consts::{FRAC_PI_2, PI};

/// `(1/pi) ∫_cap max(0, w.z) dw` for a spherical cap of half-angle `sigma` (given as
/// `sin^2 sigma`) centred at `cos theta` from the normal, per lane: Snyder, "Area Light Sources
/// for Real-Time Graphics" (MSR-TR-96-11, 1996), in the form of Lagarde and de Rousiers,
/// "Moving Frostbite to PBR" (SIGGRAPH 2014 course, listing 7), exactly as
/// `polylight::horizon::clipped_cap_form_factor` (NaN inputs as 0, results in `[0, 1]`).
#[inline(always)]
#[must_use]
pub fn clipped_cap_form_factor(cos_theta: D, sin2_sigma: D) -> D {
    let (zero, one) = (D::ZERO, D::ONE);
    let cos_theta = nan_to(cos_theta, zero).max(-one).min(one);
    let sin2_sigma = nan_to(sin2_sigma, zero).max(zero).min(one);
    let above = (cos_theta * cos_theta).simd_ge(sin2_sigma);
    let whole = sin2_sigma * cos_theta.max(zero);
    if above.all() {
        return whole;
    }
    // Straddling lanes: sin theta > sin sigma >= 0 and sigma > 0 (others are discarded).
    let sin_theta = (one - cos_theta * cos_theta).sqrt();
    let x = (one / sin2_sigma - one).sqrt();
    let y = (-x * cos_theta / sin_theta).max(-one).min(one);
    let s = sin_theta * (one - y * y).sqrt();
    let general = (cos_theta * y.acos() - x * s) * sin2_sigma + (s / x).atan();
    let hemisphere = cos_theta * D::splat(FRAC_PI_2) + D::splat(FRAC_PI_2);
    let energy = sin2_sigma.simd_ge(one).select(hemisphere, general);
    let straddling = (energy / D::splat(PI)).max(zero).min(one);
    above.select(whole, straddling)
}

/// `polylight::horizon::sphere_form_factor` per lane: the clipped form factor of the cap with
/// the unclipped vector form factor `f` (Heitz and Hill 2017, "Real-Time Line- and Disk-Light
/// Shading with LTCs": `|f| = sin^2 sigma`, centre at `f.z / |f|`); 0 where `f` is zero or not
/// finite.
#[inline(always)]
#[must_use]
pub fn sphere_form_factor(f: D3) -> D {
    let len = f.length();
    let ok = len.is_finite() & len.simd_gt(D::ZERO);
    let safe = ok.select(len, D::ONE);
    ok.select(clipped_cap_form_factor(f.z / safe, safe.min(D::ONE)), D::ZERO)
}
