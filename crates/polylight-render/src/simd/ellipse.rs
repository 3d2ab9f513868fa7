//! Ellipse and disk lights in f64 lanes: `polylight::shape::ellipse` four points at a time.
//!
//! Heitz and Hill, "Real-Time Line- and Disk-Light Shading with Linearly Transformed Cosines"
//! (SIGGRAPH 2017 course), "disk lights": `M^-1` maps the ellipse to an ellipse whose cone has
//! a closed-form vector form factor, taken through the sphere approximation of the horizon
//! ([`super::horizon::sphere_form_factor`]). The steps and their guards are the core's; two
//! differences, both only in rounding: the principal axes come from the trig-free Jacobi
//! rotation (Golub and Van Loan, "Matrix Computations", 4th ed., sec. 8.5.2) instead of
//! `0.5 atan2`, and the secular equation's Newton iteration runs in every lane until each
//! lane has met the core's stopping rule.

use super::horizon::sphere_form_factor;
use super::lanes64::{ALL64, D, D3, M3, not64};

/// The unclipped vector form factor of the ellipse `center + cos t u + sin t v` (relative to the
/// shading point, local frame) under `m_inv`, and the lanes where it lights the point
/// (`polylight::shape::Ellipse::transformed_vector_form_factor`: not a one-sided ellipse seen
/// from behind, not its plane through the point, not degenerate).
#[inline(always)]
#[must_use]
pub fn transformed_vector_form_factor(center: D3, u: D3, v: D3, two_sided: bool, m_inv: &M3) -> (D3, D) {
    let side = -center.dot(u.cross(v));
    let facing = if two_sided { side.simd_ne(D::ZERO) & not64(side.is_nan()) } else { side.simd_gt(D::ZERO) };
    if !facing.any() {
        // Seen from behind in every lane (a tube's far end): nothing to integrate.
        return (D3::default(), facing);
    }
    // Everything below is invariant to a common scale: bring it near 1 first.
    let scale = center.max_abs().max(u.max_abs()).max(v.max_abs());
    let inv = facing.select(D::ONE / scale, D::ONE);
    let (c, u, v) = (m_inv.mul(center.scale(inv)), m_inv.mul(u.scale(inv)), m_inv.mul(v.scale(inv)));
    let (f, ok) = cone_form_factor(c, u, v);
    (f, ok & facing)
}

/// The LTC integral over the ellipse per lane (`polylight::shape::Ellipse::integrate`): 0 where
/// it lies wholly below the true horizon, else the sphere approximation of its transformed
/// vector form factor.
#[inline(always)]
#[must_use]
pub fn ellipse_integrate(center: D3, u: D3, v: D3, two_sided: bool, m_inv: &M3) -> D {
    let top = center.z + (u.z * u.z + v.z * v.z).sqrt();
    let above = top.simd_gt(D::ZERO);
    if !above.any() {
        return D::ZERO;
    }
    let (f, ok) = transformed_vector_form_factor(center, u, v, two_sided, m_inv);
    let lit = above & ok;
    if !lit.any() {
        return D::ZERO;
    }
    lit.select(sphere_form_factor(f), D::ZERO)
}

/// The vector form factor of the cone from the origin over the ellipse `c + cos t u + sin t v`
/// and the lanes where it is defined (`polylight::shape::ellipse::cone_form_factor`: principal
/// semi-axes `E1 v1`, `E2 v2`; in the frame `(v1, v2, v3)` the cone with `a = (l / E1)^2`,
/// `b = (l / E2)^2` has form factor `eps / sqrt((a + eps)(b + eps) s'(eps))` along its axis).
#[inline(always)]
#[must_use]
pub fn cone_form_factor(c: D3, u: D3, v: D3) -> (D3, D) {
    let (zero, one) = (D::ZERO, D::ONE);
    let (d11, d22, d12) = (u.dot(u), v.dot(v), u.dot(v));
    // tan of the Jacobi angle, the root of t^2 + 2 k t - 1 = 0 of magnitude <= 1.
    let k = (d11 - d22) / (d12 + d12);
    let t = one.copysign(k) / (k.abs() + (one + k * k).sqrt());
    let t = (d12.simd_eq(zero) | k.is_nan()).select(zero, t);
    let cos = one / (one + t * t).sqrt();
    let sin = t * cos;
    let (w1, w2) = (u.scale(cos).plus(v.scale(sin)), v.scale(cos).minus(u.scale(sin)));
    let (e1, e2) = (w1.length(), w2.length());
    let mut ok = e1.simd_gt(zero) & e2.simd_gt(zero);
    let (v1, v2) = (w1.scale(one / e1), w2.scale(one / e2));
    let v3 = v1.cross(v2);
    let l = c.dot(v3);
    let flip = l.simd_lt(zero);
    let (v3, l) = (D3::select(flip, v3.scale(-one), v3), flip.select(-l, l));
    ok &= l.simd_gt(zero);
    let (x0, y0) = (c.dot(v1) / l, c.dot(v2) / l);
    let (a, b) = ((l / e1) * (l / e1), (l / e2) * (l / e2));
    // Lanes without a cone iterate on a harmless well-posed problem.
    let (a, b) = (ok.select(a, one), ok.select(b, one));
    let (x0, y0) = (ok.select(x0, zero), ok.select(y0, zero));
    let eps = negative_eigenvalue(a, b, x0, y0);
    let (ax, by) = (a * x0 / (a + eps), b * y0 / (b + eps));
    let slope = one + ax * ax + by * by;
    let form_factor = eps / ((a + eps) * (b + eps) * slope).sqrt();
    let axis = v1.scale(ax).plus(v2.scale(by)).plus(v3);
    let f = axis.scale(form_factor / axis.length());
    ok &= f.x.is_finite() & f.y.is_finite() & f.z.is_finite();
    (D3::select(ok, f, D3::default()), ok)
}

/// `eps > 0`, minus the cone's negative eigenvalue, per lane: the root of the secular equation
/// `eps (1 + a x0^2 / (a + eps) + b y0^2 / (b + eps)) = 1` in `[1 / (1 + x0^2 + y0^2), 1]` by
/// bracketed Newton, exactly the steps and stopping rule of
/// `polylight::shape::ellipse::negative_eigenvalue` in each lane.
#[inline(always)]
#[must_use]
pub fn negative_eigenvalue(a: D, b: D, x0: D, y0: D) -> D {
    let one = D::ONE;
    let (x2, y2) = (x0 * x0, y0 * y0);
    let (ka, kb) = (a * x2, b * y2);
    let mut lo = one / (one + x2 + y2);
    let mut hi = one;
    let mut eps = (one / (one + ka / (a + lo) + kb / (b + lo))).max(lo).min(hi);
    let mut active = ALL64;
    for _ in 0..100 {
        let (ra, rb) = (a / (a + eps), b / (b + eps));
        let f = eps * (one + x2 * ra + y2 * rb) - one;
        active &= f.simd_ne(D::ZERO);
        lo = (active & f.simd_lt(D::ZERO)).select(eps, lo);
        hi = (active & f.simd_gt(D::ZERO)).select(eps, hi);
        let slope = one + x2 * ra * ra + y2 * rb * rb;
        let newton = eps - f / slope;
        let next = (newton.simd_gt(lo) & newton.simd_lt(hi)).select(newton, D::splat(0.5) * (lo + hi));
        let converged = (next - eps).abs().simd_le(D::splat(1e-15) * eps);
        eps = active.select(next, eps);
        active &= not64(converged);
        if !active.any() {
            break;
        }
    }
    eps
}

/// glam's `DVec3::any_orthonormal_vector` per lane (Duff et al., "Building an Orthonormal
/// Basis, Revisited", JCGT 6(1), 2017), as `polylight::shape::Ellipse::disk` picks a disk's
/// first semi-axis: for unit `n`.
#[inline(always)]
#[must_use]
pub fn any_orthonormal(n: D3) -> D3 {
    let sign = D::ONE.copysign(n.z);
    let a = -D::ONE / (sign + n.z);
    let b = n.x * n.y * a;
    D3 { x: b, y: sign + n.y * n.y * a, z: -n.y }
}
