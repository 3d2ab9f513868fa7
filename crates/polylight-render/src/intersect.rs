//! Ray casting against the scene: analytic primitives (plane square, box, sphere) and glTF
//! triangle meshes.
//!
//! Each primitive is intersected in its local space: with `world = A local + t`, the ray maps
//! to `o' = A^-1 (o - t)`, `d' = A^-1 d`, which keeps the ray parameter, so distances compare
//! across objects. Normals map by the inverse transpose, `n = normalize(A^-T n')`. A linear scan
//! serves the few closed-form primitives; mesh triangles go into one world-space BVH
//! (`obvhs`, traversed in f32, every triangle test exact in f64: see `mesh_bvh`), searched
//! only up to the nearest primitive hit.

mod mesh_bvh;
mod primitives;
mod row;
mod triangle;

use crate::camera_ray::Ray;
use crate::{ObjectShape, Scene};
use glam::{DAffine3, DMat3, DVec3};
use mesh_bvh::MeshBvh;
use primitives::{hit_box, hit_plane, hit_sphere};
pub use row::{RowHits, RowScratch};

/// Hits closer than this along a ray (in world units) are ignored.
pub const T_MIN: f64 = 1e-9;

/// The nearest surface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray.
    pub t: f64,
    /// World position, `ray.at(t)` (not offset).
    pub position: DVec3,
    /// Unit shading normal, world space. The plane square and meshes are thin two-sided
    /// surfaces: their normal is flipped to face the ray (for meshes, the barycentric
    /// interpolation of the vertex normals, flipped to the side of the geometric normal that
    /// faces the ray). Boxes and spheres are solids and keep the outward normal (a ray from
    /// inside sees their back faces, below the horizon).
    pub normal: DVec3,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// One analytic primitive, ready for intersection.
#[derive(Clone, Copy, Debug)]
struct Prepared {
    shape: ObjectShape,
    world_to_local: DAffine3,
    /// `A^-T`: local normals to world normals.
    normal_to_world: DMat3,
    /// A plane's world normal, `normalize(A^-T y)` (before facing the ray).
    plane_normal: DVec3,
    material: usize,
}

/// The scene's objects prepared for ray casting.
#[derive(Clone, Debug)]
pub struct SceneGeometry {
    objects: Vec<Prepared>,
    meshes: Option<MeshBvh>,
}

impl SceneGeometry {
    /// Prepares every object of `scene` (transforms are invertible: the scene rejects zero
    /// scales) and builds the BVH over the mesh triangles in world space.
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let objects = scene
            .objects
            .iter()
            .filter(|o| !matches!(o.shape, ObjectShape::Mesh(_)))
            .map(|o| {
                let m = o.transform.matrix();
                let normal_to_world = m.matrix3.inverse().transpose();
                Prepared {
                    shape: o.shape,
                    world_to_local: m.inverse(),
                    normal_to_world,
                    plane_normal: (normal_to_world * DVec3::Y).normalize(),
                    material: o.material,
                }
            })
            .collect();
        Self { objects, meshes: MeshBvh::new(scene) }
    }

    /// The nearest hit along `ray` with `t > T_MIN`, if any.
    #[must_use]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut best: Option<(f64, DVec3, &Prepared)> = None;
        for object in &self.objects {
            let origin = object.world_to_local.transform_point3(ray.origin);
            let dir = object.world_to_local.transform_vector3(ray.dir);
            let hit = match object.shape {
                ObjectShape::Plane => hit_plane(origin, dir),
                ObjectShape::Box => hit_box(origin, dir),
                ObjectShape::Sphere => hit_sphere(origin, dir),
                ObjectShape::Mesh(_) => None,
            };
            if let Some((t, local_normal)) = hit
                && best.is_none_or(|(best_t, ..)| t < best_t)
            {
                best = Some((t, local_normal, object));
            }
        }
        let t_max = best.map_or(f64::INFINITY, |(t, ..)| t);
        if let Some((t, normal, material)) = self.meshes.as_ref().and_then(|m| m.intersect(ray, t_max)) {
            return Some(Hit { t, position: ray.at(t), normal, material });
        }
        best.map(|(t, local_normal, object)| {
            let mut normal = (object.normal_to_world * local_normal).normalize();
            if object.shape == ObjectShape::Plane && normal.dot(ray.dir) > 0.0 {
                normal = -normal;
            }
            Hit { t, position: ray.at(t), normal, material: object.material }
        })
    }
}
