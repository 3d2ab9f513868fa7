//! The sphere approximation of the horizon (`polylight::horizon`) in the f32 kernel's lanes:
//! the unclipped polygon's vector form factor through the horizon-clipped cap, with no clipping.
//!
//! The edges use the kernel's fast `theta / sin` fit ([`theta_over_sin_fit`]); `acos` and
//! `atan` are Cephes' single-precision polynomials (Moshier, "Methods and Programs for
//! Mathematical Functions", 1989), written over [`Lane`] so both lane types share them and
//! compute the same bits. Tested against f64 over their whole ranges (`tests/simd_clipless.rs`).

use super::clip::LtcClipSum;
use super::edge::{theta_over_sin_fit, with_obtuse};
use super::lanes::{Lane, V3, not};
use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// The edge integral `theta * normalize(a x b) / (2 pi)` between unit vectors `a` and `b`, all
/// three components, by the fast form of [`super::edge::edge_z`] (Heitz et al. 2016, eq. 11).
#[inline(always)]
#[must_use]
pub fn edge_vector<L: Lane>(a: V3<L>, b: V3<L>) -> V3<L> {
    let c = a.cross(b);
    let x = a.dot(b);
    let v = theta_over_sin_fit(x.abs());
    let positive = x.simd_gt(L::ZERO);
    if positive.all() {
        return c.scale(v);
    }
    // Obtuse edges: `theta/sin = pi/sin - (pi - theta)/sin`, `sin = |a x b|` (edge_z's reasons).
    c.scale(with_obtuse(x, v, c.dot(c)))
}

/// `asin(s)` for `s` in `[0, 0.5]`: Cephes `asinf`'s polynomial in `z = s^2`.
#[inline(always)]
fn asin_small<L: Lane>(s: L, z: L) -> L {
    let p = (((L::splat(4.216_32e-2) * z + L::splat(2.418_131e-2)) * z + L::splat(4.547_002_6e-2)) * z
        + L::splat(7.495_300_3e-2))
        * z
        + L::splat(1.666_675_2e-1);
    p * z * s + s
}

/// `acos(y)` for `y` in `[-1, 1]` (Cephes `acosf`): `pi/2 - asin(|y|)` for `|y| <= 0.5`, else
/// `2 asin(sqrt((1 - |y|) / 2))`; `pi - acos(|y|)` for negative `y`.
#[inline(always)]
#[must_use]
pub fn acos<L: Lane>(y: L) -> L {
    let a = y.abs();
    let big = a.simd_gt(L::splat(0.5));
    let z = big.select(L::splat(0.5) * (L::ONE - a), a * a);
    let s = big.select(z.sqrt(), a);
    let asin = asin_small(s, z);
    let positive = big.select(asin + asin, L::splat(FRAC_PI_2) - asin);
    (y.simd_ge(L::ZERO)).select(positive, L::splat(PI) - positive)
}

/// `atan(t)` for `t >= 0` (Cephes `atanf`): reduced to `|x| <= tan(pi/8)` by `pi/2 + atan(-1/t)`
/// beyond `tan(3 pi / 8)` and `pi/4 + atan((t - 1) / (t + 1))` beyond `tan(pi/8)`, then an odd
/// polynomial. `+inf` gives `pi/2`.
#[inline(always)]
#[must_use]
pub fn atan_nonnegative<L: Lane>(t: L) -> L {
    let far = t.simd_gt(L::splat(2.414_213_6));
    let mid = t.simd_gt(L::splat(0.414_213_57)) & not(far);
    let safe = far.select(t, L::ONE);
    let x = far.select(-L::ONE / safe, mid.select((t - L::ONE) / (t + L::ONE), t));
    let base = far.select(L::splat(FRAC_PI_2), mid.select(L::splat(FRAC_PI_4), L::ZERO));
    let z = x * x;
    let p = ((L::splat(8.053_744_5e-2) * z - L::splat(1.387_768_6e-1)) * z + L::splat(1.997_771_1e-1)) * z
        - L::splat(3.333_295e-1);
    base + (p * z * x + x)
}

/// `(1/pi) ∫_cap max(0, w.z) dw` for a cap of half-angle sigma (`sin^2 sigma`) centred at
/// `cos theta` from the normal: `polylight::horizon::clipped_cap_form_factor` (Snyder 1996, in
/// Lagarde and de Rousiers' form) per lane, NaN inputs as 0, results in `[0, 1]`.
#[inline(always)]
#[must_use]
pub fn clipped_cap_form_factor<L: Lane>(cos_theta: L, sin2_sigma: L) -> L {
    let (zero, one) = (L::ZERO, L::ONE);
    let cos_theta = cos_theta.is_nan().select(zero, cos_theta).max(-one).min(one);
    let sin2_sigma = sin2_sigma.is_nan().select(zero, sin2_sigma).max(zero).min(one);
    let above = (cos_theta * cos_theta).simd_ge(sin2_sigma);
    let whole = sin2_sigma * cos_theta.max(zero);
    if above.all() {
        return whole;
    }
    // Straddling lanes: sin theta > sin sigma > 0 (the others are discarded below).
    let sin_theta = (one - cos_theta * cos_theta).max(zero).sqrt();
    let x = (one / sin2_sigma.max(L::splat(f32::MIN_POSITIVE)) - one).max(zero).sqrt();
    let y = (-x * cos_theta / sin_theta.max(L::splat(f32::MIN_POSITIVE))).max(-one).min(one);
    let s = sin_theta * (one - y * y).max(zero).sqrt();
    let general = (cos_theta * acos(y) - x * s) * sin2_sigma + atan_nonnegative(s / x);
    let hemisphere = cos_theta * L::splat(FRAC_PI_2) + L::splat(FRAC_PI_2);
    let energy = sin2_sigma.simd_ge(one).select(hemisphere, general);
    let straddling = (energy / L::splat(PI)).max(zero).min(one);
    above.select(whole, straddling)
}

/// The clipped cap of the vector form factor `f` (`|f| = sin^2 sigma`, centre along `f`):
/// `polylight::horizon::sphere_form_factor` per lane, 0 where `f` is zero or not finite.
#[inline(always)]
#[must_use]
pub fn sphere_form_factor<L: Lane>(f: V3<L>) -> L {
    let len = f.dot(f).sqrt();
    let ok = len.is_finite() & len.simd_gt(L::ZERO);
    let safe = ok.select(len, L::ONE);
    ok.select(clipped_cap_form_factor(f.z / safe, safe.min(L::ONE)), L::ZERO)
}

/// Diffuse and specular integrals of the polygon with vertices `local` (each lane's local
/// frame) by the sphere approximation: the unclipped vector form factors under the identity and
/// under `m_inv`, turned toward the emitting side by `orientation` (-1 where the light is seen
/// from its front, whose contour then runs counter-clockwise), through the clipped cap.
/// `polylight::horizon::transformed_sphere_form_factor` for both; the caller zeroes the lanes a
/// light does not reach (behind a one-sided light, wholly below the horizon).
#[inline(always)]
#[must_use]
pub fn sphere_integrals<L: Lane>(local: &[V3<L>], m_inv: [L; 4], orientation: L) -> (L, L) {
    let ltc = LtcClipSum::new(m_inv);
    let Some(&first) = local.first() else { return (L::ZERO, L::ZERO) };
    let (first_unit, first_image) = (first.normalize_or_zero(), ltc.transform(first).normalize_or_zero());
    let (mut unit, mut image) = (first_unit, first_image);
    let (mut diffuse, mut specular) = (V3::splat([0.0; 3]), V3::splat([0.0; 3]));
    for k in 1..=local.len() {
        let (next_unit, next_image) = match local.get(k) {
            None => (first_unit, first_image),
            Some(&v) => (v.normalize_or_zero(), ltc.transform(v).normalize_or_zero()),
        };
        diffuse = diffuse.plus(edge_vector(unit, next_unit));
        specular = specular.plus(edge_vector(image, next_image));
        (unit, image) = (next_unit, next_image);
    }
    (sphere_form_factor(diffuse.scale(orientation)), sphere_form_factor(specular.scale(orientation)))
}
