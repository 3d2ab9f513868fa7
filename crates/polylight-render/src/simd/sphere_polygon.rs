//! Polygon lights under the sphere approximation in f64 lanes: `polylight::horizon::
//! transformed_sphere_form_factor` four points at a time, for the CPU renderer's
//! [`polylight::Horizon::SphereApproximation`] mode.

use super::horizon::sphere_form_factor;
use super::lanes64::{D, D3, M3};
use std::f64::consts::TAU;

/// `v / |v|`, or 0 where `|v|` is 0 or not finite (glam's `normalize_or_zero`).
#[inline(always)]
fn normalize_or_zero(v: D3) -> D3 {
    let recip = D::ONE / v.length();
    let ok = recip.is_finite() & recip.simd_gt(D::ZERO);
    D3::select(ok, v.scale(recip), D3::default())
}

/// `polylight::polygon::edge_integral_exact` per lane: `theta * normalize(a x b)` for unit `a`,
/// `b` (Heitz et al. 2016, eq. 11), theta from `atan2(|a x b|, a . b)`; 0 for parallel or
/// opposite vertices.
#[inline(always)]
fn edge_integral_exact(a: D3, b: D3) -> D3 {
    let c = a.cross(b);
    let s = c.length();
    let nonzero = s.simd_gt(D::ZERO);
    let theta = s.atan2(a.dot(b));
    let scale = nonzero.select(theta / nonzero.select(s, D::ONE), D::ZERO);
    c.scale(scale)
}

/// The sphere approximation of the horizon-clipped integral of the polygon whose vertices in
/// each lane's local frame are `local`, under `m_inv`: the unclipped vector form factor of its
/// image (`orientation` is -1 where the light is seen from its front, whose contour then runs
/// counter-clockwise, else 1) through the clipped cap of [`sphere_form_factor`]
/// (`polylight::horizon`; Heitz and Hill, SIGGRAPH 2017 course). The caller zeroes the lanes a
/// light does not reach (behind a one-sided light, wholly below the horizon).
#[inline(always)]
#[must_use]
pub fn sphere_polygon_integral(local: &[D3], m_inv: &M3, orientation: D) -> D {
    let Some(&first) = local.first() else { return D::ZERO };
    let first = normalize_or_zero(m_inv.mul(first));
    let mut sum = D3::default();
    let mut a = first;
    for k in 1..=local.len() {
        let b = local.get(k).map_or(first, |v| normalize_or_zero(m_inv.mul(*v)));
        sum = sum.plus(edge_integral_exact(a, b));
        a = b;
    }
    sphere_form_factor(sum.scale(orientation / D::splat(TAU)))
}
