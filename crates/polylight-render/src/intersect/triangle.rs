//! Watertight ray/triangle intersection in f64.

use super::T_MIN;
use crate::camera_ray::Ray;
use glam::DVec3;

/// A ray prepared for [`hit_triangle`]: the axis permutation and shear that map its direction
/// to +z (Woop, Benthin, Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013,
/// section 3, steps 1-2).
#[derive(Clone, Copy, Debug)]
pub(super) struct ShearedRay {
    origin: DVec3,
    /// `kx, ky, kz`: `kz` is the direction's largest axis; `kx, ky` follow it cyclically,
    /// swapped when `d[kz] < 0` so that the winding is preserved.
    axes: [usize; 3],
    /// `(d[kx] / d[kz], d[ky] / d[kz], 1 / d[kz])`.
    shear: DVec3,
}

impl ShearedRay {
    /// Prepares `ray` (its direction must be non-zero and finite).
    pub(super) fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let kz = d.abs().max_position();
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Self { origin: ray.origin, axes: [kx, ky, kz], shear: DVec3::new(d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]) }
    }
}

/// The distance `t > T_MIN` at which the ray meets the triangle `v`, with the barycentric
/// weights of `v[0], v[1], v[2]` at the hit (Woop et al. 2013, section 3, steps 3-6: the
/// vertices are translated to the ray origin and sheared so the ray is the +z axis; the 2D edge
/// functions `U, V, W` of the origin then decide the hit, and a point on a shared edge gives
/// the same edge function, up to sign, in both triangles, so no ray slips between them).
/// Edges and vertices count as inside; a ray in the triangle's plane misses.
pub(super) fn hit_triangle(ray: &ShearedRay, v: &[DVec3; 3]) -> Option<(f64, [f64; 3])> {
    let [kx, ky, kz] = ray.axes;
    let s = ray.shear;
    let [a, b, c] = v.map(|p| p - ray.origin);
    let sheared = |p: DVec3| (p[kx] - s.x * p[kz], p[ky] - s.y * p[kz]);
    let ((ax, ay), (bx, by), (cx, cy)) = (sheared(a), sheared(b), sheared(c));
    let u = cx * by - cy * bx;
    let w_v = ax * cy - ay * cx;
    let w = bx * ay - by * ax;
    if (u < 0.0 || w_v < 0.0 || w < 0.0) && (u > 0.0 || w_v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + w_v + w;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let t = (u * a[kz] + w_v * b[kz] + w * c[kz]) * s.z / det;
    (t > T_MIN && t.is_finite()).then(|| (t, [u / det, w_v / det, w / det]))
}
