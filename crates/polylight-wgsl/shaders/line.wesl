// Line lights: polylight::shape::line in f32 (pure functions, no bindings).

import package::horizon::HORIZON_PI;

// [lo, hi] narrowed to the s where z0 + s dz >= 0 (polylight::shape::line's keep_nonnegative);
// empty ranges come back with lo >= hi.
fn line_keep_nonnegative(range: vec2<f32>, z0: f32, dz: f32) -> vec2<f32> {
    var r = range;
    if dz > 0.0 {
        r.x = max(r.x, -z0 / dz);
    } else if dz < 0.0 {
        r.y = min(r.y, -z0 / dz);
    } else if z0 < 0.0 {
        r = vec2<f32>(1.0, 0.0);
    }
    return r;
}

// The LTC integral, per unit projected width, of the segment p0 p1 (relative to the shading
// point, local frame): polylight::shape::line::line_integral, Heitz and Hill, "Real-Time Line-
// and Disk-Light Shading with Linearly Transformed Cosines" (SIGGRAPH 2017 course, "line
// lights"), with D(w) = D_o(M^-1 w) |M^-1| / |M^-1 w|^3 (Heitz et al. 2016, eq. 1):
// ∫ D dw = L h |M^-1| / pi ∫ max(0, y_z) / |y|^4 ds, y(s) = M^-1 x(s), h the distance to the
// axis, the segment clipped to z >= 0 and its image to y_z >= 0 (intervals of the same s).
// Closed-form antiderivative in the arc length t from the image's closest point to the origin:
// ∫ (yc.z + t dz) / (hp^2 + t^2)^2 dt
//   = yc.z (t / (2 hp^2 (hp^2 + t^2)) + atan(t / hp) / (2 hp^3)) - dz / (2 (hp^2 + t^2)).
// 0 for a segment through the point, below the horizon, or a det <= 0 matrix. Units 1 / length.
// In f32 its terms (qq ~ |p|^8, hp^3) overflow for |p| beyond ~1e9 and underflow (lose
// precision) below ~1e-5: it is evaluated only on points brought near 1 by line_scale
// (line_integral, tube_integrate).
fn line_integral_near_unit(p0: vec3<f32>, p1: vec3<f32>, m_inv: mat3x3<f32>) -> f32 {
    let axis = p1 - p0;
    let len = length(axis);
    let det = determinant(m_inv);
    if !(len > 0.0 && det > 0.0) {
        return 0.0;
    }
    let h = length(cross(p0, axis)) / len;
    var range = line_keep_nonnegative(vec2<f32>(0.0, 1.0), p0.z, axis.z);
    if !(h > 0.0) || range.x >= range.y {
        return 0.0;
    }
    let y0 = m_inv * p0;
    let d = m_inv * axis;
    range = line_keep_nonnegative(range, y0.z, d.z);
    if range.x >= range.y {
        return 0.0;
    }
    let d_len = length(d);
    let d_unit = d / d_len;
    let sc = -dot(y0, d_unit) / d_len;
    let yc = y0 + d * sc;
    let hp = length(cross(y0, d_unit));
    if !(hp > 0.0) {
        return 0.0;
    }
    let hp2 = hp * hp;
    let t_hi = (range.y - sc) * d_len;
    let t_lo = (range.x - sc) * d_len;
    // The antiderivative's differences in cancellation-free form (f32): with dt = t_hi - t_lo,
    // t_hi / q_hi - t_lo / q_lo = dt (hp^2 - t_hi t_lo) / (q_hi q_lo),
    // 1 / q_hi - 1 / q_lo = -dt (t_hi + t_lo) / (q_hi q_lo),
    // atan(t_hi / hp) - atan(t_lo / hp) = atan2(dt hp, hp^2 + t_hi t_lo).
    let dt = (range.y - range.x) * d_len;
    let qq = (hp2 + t_hi * t_hi) * (hp2 + t_lo * t_lo);
    let angle = atan2(dt * hp, hp2 + t_hi * t_lo);
    let rational = dt * (hp2 - t_hi * t_lo) / (2.0 * hp2 * qq);
    let integral = (yc.z * (rational + angle / (2.0 * hp2 * hp)) + d_unit.z * dt * (t_hi + t_lo) / (2.0 * qq)) / d_len;
    return max(len * h * det / HORIZON_PI * integral, 0.0);
}

// The segment's largest coordinate magnitude: the common scale line_integral_near_unit divides
// out (as ellipse_vector_form_factor does). 0 only for p0 = p1 = 0.
fn line_scale(p0: vec3<f32>, p1: vec3<f32>) -> f32 {
    let a0 = abs(p0);
    let a1 = abs(p1);
    return max(max(a0.x, max(a0.y, a0.z)), max(a1.x, max(a1.y, a1.z)));
}

// line_integral_near_unit at any scale: the integral has units 1 / length, so
// I(p0, p1) = I(p0 / s, p1 / s) / s (polylight::shape::line::line_integral, in f64, needs no
// rescaling).
fn line_integral(p0: vec3<f32>, p1: vec3<f32>, m_inv: mat3x3<f32>) -> f32 {
    let scale = line_scale(p0, p1);
    if !(scale > 0.0) {
        return 0.0;
    }
    let inv = 1.0 / scale;
    return line_integral_near_unit(p0 * inv, p1 * inv, m_inv) * inv;
}
