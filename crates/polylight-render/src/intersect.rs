//! Ray casting against the scene's analytic primitives (plane square, box, sphere).
//!
//! Each object is intersected in its local space: with `world = A local + t`, the ray maps to
//! `o' = A^-1 (o - t)`, `d' = A^-1 d`, which keeps the ray parameter, so distances compare
//! across objects. Normals map by the inverse transpose, `n = normalize(A^-T n')`. A linear scan
//! over the objects is all these few closed-form primitives need; glTF meshes (which would want
//! a BVH) are not supported yet.

use crate::camera_ray::Ray;
use crate::{Scene, Shape};
use glam::{DAffine3, DMat3, DVec3};

/// Hits closer than this along a ray (in world units) are ignored.
pub const T_MIN: f64 = 1e-9;

/// The nearest surface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray.
    pub t: f64,
    /// World position.
    pub position: DVec3,
    /// Unit shading normal, world space. The plane square is a thin two-sided surface: its normal
    /// is flipped to face the ray. Boxes and spheres are solids and keep the outward normal (a
    /// ray from inside sees their back faces, below the horizon).
    pub normal: DVec3,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// One object, ready for intersection.
#[derive(Clone, Copy, Debug)]
struct Prepared {
    shape: Shape,
    world_to_local: DAffine3,
    /// `A^-T`: local normals to world normals.
    normal_to_world: DMat3,
    material: usize,
}

/// The scene's objects prepared for ray casting.
#[derive(Clone, Debug)]
pub struct SceneGeometry {
    objects: Vec<Prepared>,
}

impl SceneGeometry {
    /// Prepares every object of `scene` (transforms are invertible: the scene rejects zero
    /// scales).
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let objects = scene
            .objects
            .iter()
            .map(|o| {
                let m = o.transform.matrix();
                Prepared {
                    shape: o.shape,
                    world_to_local: m.inverse(),
                    normal_to_world: m.matrix3.inverse().transpose(),
                    material: o.material,
                }
            })
            .collect();
        Self { objects }
    }

    /// The nearest hit along `ray` with `t > T_MIN`, if any.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut best: Option<(f64, DVec3, &Prepared)> = None;
        for object in &self.objects {
            let origin = object.world_to_local.transform_point3(ray.origin);
            let dir = object.world_to_local.transform_vector3(ray.dir);
            let hit = match object.shape {
                Shape::Plane => hit_plane(origin, dir),
                Shape::Box => hit_box(origin, dir),
                Shape::Sphere => hit_sphere(origin, dir),
            };
            if let Some((t, local_normal)) = hit
                && best.is_none_or(|(best_t, ..)| t < best_t)
            {
                best = Some((t, local_normal, object));
            }
        }
        best.map(|(t, local_normal, object)| {
            let mut normal = (object.normal_to_world * local_normal).normalize();
            if object.shape == Shape::Plane && normal.dot(ray.dir) > 0.0 {
                normal = -normal;
            }
            Hit { t, position: ray.at(t), normal, material: object.material }
        })
    }
}

/// The square `|x|, |z| <= 1`, `y = 0`: `t = -o.y / d.y`; local normal +y.
fn hit_plane(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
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
fn hit_box(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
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
fn hit_sphere(o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
    let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
    let disc = b * b - a * c;
    if disc < 0.0 || disc.is_nan() {
        return None;
    }
    let root = disc.sqrt();
    let t = [(-b - root) / a, (-b + root) / a].into_iter().find(|&t| t > T_MIN)?;
    Some((t, o + d * t))
}
