//! The z component of one edge's contour integral, one chunk of lanes at a time.

use super::lanes::{Lane, V3};

/// The rational part of [`polylight::polygon::theta_over_sin_fast`] in f32 lanes: Hill and
/// Heitz's fit of `theta / sin(theta) / (2 pi)` from `y = |cos(theta)|` ("Real-Time Area
/// Lighting: a Journey from Research to Production", SIGGRAPH 2016 course).
#[inline(always)]
#[must_use]
pub fn theta_over_sin_fit<L: Lane>(y: L) -> L {
    let a = L::splat(0.8543985) + (L::splat(0.4965155) + L::splat(0.0145206) * y) * y;
    let b = L::splat(3.417594) + (L::splat(4.1616724) + y) * y;
    a / b
}

/// `z` of the edge integral `theta * normalize(a x b) / (2 pi)` between unit vectors `a` and
/// `b` by the fast form (Heitz et al. 2016, eq. 11; Lambert 1760): `(a x b).z` times
/// `theta / sin(theta) / (2 pi)`, which for `a . b > 0` is [`theta_over_sin_fit`] and otherwise
/// `0.5 / sin - fit(|a . b|)` (`theta/sin = pi/sin - (pi - theta)/sin`), as in
/// [`polylight::polygon::theta_over_sin_fast`] with its floor `sin^2 >= 1e-7`.
///
/// One deliberate difference: for obtuse edges `sin` is `|a x b|`, not `sqrt(1 - (a.b)^2)`.
/// Equal in exact arithmetic, but in f32 the latter loses all digits for nearly opposite
/// vertices (a shading point close to a light's plane): its relative error is `eps / sin^2`
/// against `eps / sin` for the cross product.
#[inline(always)]
#[must_use]
pub fn edge_z<L: Lane>(a: V3<L>, b: V3<L>) -> L {
    let cross_z = a.x * b.y - a.y * b.x;
    let x = a.dot(b);
    let v = theta_over_sin_fit(x.abs());
    let positive = x.simd_gt(L::ZERO);
    // Edges spanning more than 90 degrees are rare for lights at any distance: pay for the
    // square root only when a lane has one.
    if positive.all() {
        return cross_z * v;
    }
    let cross_x = a.y * b.z - a.z * b.y;
    let cross_y = a.z * b.x - a.x * b.z;
    cross_z * with_obtuse(x, v, cross_x * cross_x + cross_y * cross_y + cross_z * cross_z)
}

/// `theta / sin(theta) / (2 pi)` for a chunk with some obtuse edge: the fit `v` where
/// `x = cos(theta) > 0`, else `0.5 / sin - v` with `sin^2 = sin2` (from `|a x b|`, see
/// [`edge_z`]) floored at 1e-7, as in [`polylight::polygon::theta_over_sin_fast`].
#[inline(always)]
#[must_use]
pub fn with_obtuse<L: Lane>(x: L, v: L, sin2: L) -> L {
    let far = L::splat(0.5) / sin2.max(L::splat(1e-7)).sqrt() - v;
    x.simd_gt(L::ZERO).select(v, far)
}

/// [`edge_z`] of the directions of `a` and `b = a + e`, from the edge vector `e` and
/// `inverse = 1 / (|a| |b|)`: `(a x b).z = (a x e).z`, accurate when `e` is (a difference of
/// small offsets), where `a x b` of two nearly parallel vectors would cancel to the rounding of
/// `a` and `b`. The same fit and obtuse branch as [`edge_z`].
#[inline(always)]
#[must_use]
pub fn edge_z_along<L: Lane>(a: V3<L>, b: V3<L>, e: V3<L>, inverse: L) -> L {
    let cross_z = (a.x * e.y - a.y * e.x) * inverse;
    let x = a.dot(b) * inverse;
    let v = theta_over_sin_fit(x.abs());
    let positive = x.simd_gt(L::ZERO);
    if positive.all() {
        return cross_z * v;
    }
    let cross_x = (a.y * e.z - a.z * e.y) * inverse;
    let cross_y = (a.z * e.x - a.x * e.z) * inverse;
    cross_z * with_obtuse(x, v, cross_x * cross_x + cross_y * cross_y + cross_z * cross_z)
}
