//! Line and tube lights in f64 lanes: `polylight::shape::{line, tube}` four points at a time.
//!
//! Heitz and Hill, "Real-Time Line- and Disk-Light Shading with Linearly Transformed Cosines"
//! (SIGGRAPH 2017 course), "line lights": the side of a thin tube of radius `r` is `2 r` times
//! `L h |M^-1| / pi ∫ max(0, y_z) / |y|^4 ds`, `y(s) = M^-1 x(s)`, with the closed-form
//! antiderivative of `polylight::shape::line::line_integral` (same steps, same guards; its
//! difference between the ends taken in closed form, as `polylight-gpu`'s line.wgsl does); the ends
//! are the tube's two one-sided end disks ([`super::ellipse::ellipse_integrate`]).

use super::ellipse::ellipse_integrate;
use super::lanes64::{D, D3, M3, not64};
use std::f64::consts::PI;

/// `polylight::shape::line::line_integral` per lane: the LTC integral, per unit projected
/// width, of the segment `p0 p1` (relative to the shading point, local frame), the segment
/// clipped to `z >= 0` and its image to `y_z >= 0`; 0 for a segment through the point, below
/// the horizon, or a matrix with `det <= 0`. Units: 1 / length.
#[inline(always)]
#[must_use]
pub fn line_integral(p0: D3, p1: D3, m_inv: &M3) -> D {
    let zero = D::ZERO;
    let axis = p1.minus(p0);
    let length = axis.length();
    let det = m_inv.determinant();
    let mut ok = length.simd_gt(zero) & length.is_finite() & det.simd_gt(zero) & det.is_finite();
    let h = p0.cross(axis).length() / length;
    ok &= h.simd_gt(zero);
    let (mut lo, mut hi) = (zero, D::ONE);
    ok &= keep_nonnegative(&mut lo, &mut hi, p0.z, axis.z);
    let (y0, d) = (m_inv.mul(p0), m_inv.mul(axis));
    ok &= keep_nonnegative(&mut lo, &mut hi, y0.z, d.z);
    if !ok.any() {
        return zero;
    }
    let d_len = d.length();
    let d_unit = d.scale(D::ONE / d_len);
    // Arc length `t` from the image's closest point `yc` to the origin, at `s = sc`.
    let sc = -y0.dot(d_unit) / d_len;
    let yc = y0.plus(d.scale(sc));
    let hp = y0.cross(d_unit).length();
    ok &= hp.simd_gt(zero);
    let hp = ok.select(hp, D::ONE);
    let hp2 = hp * hp;
    let (t_hi, t_lo) = ((hi - sc) * d_len, (lo - sc) * d_len);
    // The core's antiderivative
    //   A(t) = yc.z (t / (2 hp^2 q) + atan(t / hp) / (2 hp^3)) - dz / (2 q),  q = hp^2 + t^2,
    // differenced in closed form (one atan2 instead of two atans; no cancellation of the two
    // ends' terms): with dt = t_hi - t_lo > 0 and qq = q_hi q_lo,
    //   t_hi / q_hi - t_lo / q_lo = dt (hp^2 - t_hi t_lo) / qq,
    //   1 / q_hi - 1 / q_lo = -dt (t_hi + t_lo) / qq,
    //   atan(t_hi / hp) - atan(t_lo / hp) = atan2(dt hp, hp^2 + t_hi t_lo), in (0, pi).
    let dt = (hi - lo) * d_len;
    let qq = (hp2 + t_hi * t_hi) * (hp2 + t_lo * t_lo);
    let angle = (dt * hp).atan2(hp2 + t_hi * t_lo);
    let rational = dt * (hp2 - t_hi * t_lo) / (hp2 * qq);
    let half = D::splat(0.5);
    let integral = half * (yc.z * (rational + angle / (hp2 * hp)) + d_unit.z * dt * (t_hi + t_lo) / qq) / d_len;
    ok.select((length * h * det / D::splat(PI) * integral).max(zero), zero)
}

/// Narrows `[lo, hi]` to the `s` where `z0 + s dz >= 0` per lane (the core's
/// `keep_nonnegative`); the lanes where something of positive length is left.
#[inline(always)]
fn keep_nonnegative(lo: &mut D, hi: &mut D, z0: D, dz: D) -> D {
    let zero = D::ZERO;
    let t = -z0 / dz;
    let (rising, falling) = (dz.simd_gt(zero), dz.simd_lt(zero));
    *lo = rising.select(lo.max(t), *lo);
    *hi = falling.select(hi.min(t), *hi);
    let flat_below = not64(rising | falling) & z0.simd_lt(zero);
    not64(flat_below) & lo.simd_lt(*hi)
}

/// A tube in the lanes' local frames: its axis' endpoints and its end disks' centres and
/// semi-axes (`polylight::shape::Tube::end_disks`: at `p1` facing `p1 - p0`, at `p0` facing
/// `p0 - p1`).
#[derive(Clone, Copy, Debug)]
pub struct TubeLanes {
    /// First endpoint.
    pub p0: D3,
    /// Second endpoint.
    pub p1: D3,
    /// Radius.
    pub radius: f64,
    /// The end disks as `(centre, axis_u, axis_v)`, one-sided.
    pub ends: [(D3, D3, D3); 2],
}

/// `polylight::shape::Tube::integrate` per lane: `2 r` times the line integral plus the two
/// end disks (caps, or the openings through which the inner wall is seen).
#[inline(always)]
#[must_use]
pub fn tube_integrate(tube: &TubeLanes, m_inv: &M3) -> D {
    let side = D::splat(2.0 * tube.radius) * line_integral(tube.p0, tube.p1, m_inv);
    tube.ends.iter().fold(side, |sum, (c, u, v)| sum + ellipse_integrate(*c, *u, *v, false, m_inv))
}
