//! Closed-form ray intersections of the built-in primitives, in their local space.

use super::T_MIN;
use glam::DVec3;

/// The square `|x|, |z| <= 1`, `y = 0`: `t = -o.y / d.y`; local normal +y.
pub(super) fn hit_plane(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
    let t = -o.y / d.y;
    if t <= T_MIN || !t.is_finite() {
        return None;
    }
    let p = o + d * t;
    (p.x.abs() <= 1.0 && p.z.abs() <= 1.0).then_some((t, DVec3::Y))
}

/// The cube `[-1, 1]^3` by slabs: `t` enters at the largest of the per-axis entries and leaves at
/// the smallest exit; from inside, the exit is the hit. The local normal is the axis of the hit
/// point's largest coordinate, with its sign.
pub(super) fn hit_box(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
    let inv = d.recip();
    let (a, b) = ((DVec3::NEG_ONE - o) * inv, (DVec3::ONE - o) * inv);
    // NaN (0 * inf, a ray in a face's plane) is dropped by max/min: treated as no constraint.
    let t_near = a.min(b).max_element();
    let t_far = a.max(b).min_element();
    if t_near > t_far || t_far <= T_MIN || t_near.is_nan() {
        return None;
    }
    let t = if t_near > T_MIN { t_near } else { t_far };
    let p = o + d * t;
    let q = p.abs();
    let normal = if q.x >= q.y && q.x >= q.z {
        DVec3::new(p.x.signum(), 0.0, 0.0)
    } else if q.y >= q.z {
        DVec3::new(0.0, p.y.signum(), 0.0)
    } else {
        DVec3::new(0.0, 0.0, p.z.signum())
    };
    Some((t, normal))
}

/// The unit sphere: roots of `|o + t d|^2 = 1`, i.e. `t = (-b -+ sqrt(b^2 - a c)) / a` with
/// `a = d.d`, `b = o.d`, `c = o.o - 1`; the local normal is the hit point.
pub(super) fn hit_sphere(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
    let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
    let disc = b * b - a * c;
    if disc < 0.0 || disc.is_nan() {
        return None;
    }
    let root = disc.sqrt();
    let t = [(-b - root) / a, (-b + root) / a].into_iter().find(|&t| t > T_MIN)?;
    Some((t, o + d * t))
}
