//! The closed-form integral of one contour edge (Heitz et al. 2016, eq. 11; Lambert 1760).

use glam::DVec3;

/// Exact edge integral `theta * normalize(a x b)` for unit vectors `a`, `b`, where theta is
/// the angle between them.
///
/// Stable over the whole range: theta comes from `atan2(|a x b|, a.b)` (no `acos` near +-1),
/// and the direction from `(a x b) / |a x b|`, which stays accurate for nearly parallel and
/// nearly opposite vertices. Parallel or exactly opposite vertices (an edge through the
/// shading point) give zero.
#[must_use]
pub fn edge_integral_exact(a: DVec3, b: DVec3) -> DVec3 {
    let c = a.cross(b);
    let s = c.length();
    if s == 0.0 {
        return DVec3::ZERO;
    }
    let theta = s.atan2(a.dot(b));
    c * (theta / s)
}

/// Rational approximation of `theta / sin(theta) / (2 pi)` from `x = cos(theta)`, the form used
/// in shaders (Hill and Heitz, "Real-Time Area Lighting: a Journey from Research to
/// Production", SIGGRAPH 2016 course; a cubic-over-quadratic fit in |x|). For x < 0 it uses
/// `theta/sin = pi/sin - (pi - theta)/sin(pi - theta)`.
#[must_use]
pub fn theta_over_sin_fast(x: f64) -> f64 {
    let y = x.abs();
    let a = 0.8543985 + (0.4965155 + 0.0145206 * y) * y;
    let b = 3.4175940 + (4.1616724 + y) * y;
    let v = a / b;
    if x > 0.0 {
        v
    } else {
        // 1e-7 bounds sin^2 so exactly opposite vertices give a finite value.
        0.5 / (1.0 - x * x).max(1e-7).sqrt() - v
    }
}

/// Fast edge integral `(a x b) * theta/sin(theta)` via [`theta_over_sin_fast`], scaled back to
/// match [`edge_integral_exact`] (which excludes the 1/(2 pi)).
#[must_use]
pub fn edge_integral_fast(a: DVec3, b: DVec3) -> DVec3 {
    a.cross(b) * (theta_over_sin_fast(a.dot(b)) * std::f64::consts::TAU)
}
