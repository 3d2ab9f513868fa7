//! A BVH over every mesh triangle of a scene, in world space (`obvhs`'s PLOC-built BVH2).
//!
//! Traversal is f32 (obvhs' boxes and rays); every triangle test is the f64 watertight test of
//! [`super::triangle`] against the original f64 ray, so hits are as exact as the analytic
//! primitives'. Three things keep the f32 traversal from losing a hit the f64 test would find:
//! each triangle's box is padded by `BOX_PAD` times the scene's largest coordinate (f32
//! rounding of box corners, ray origin and slab distances is below 1e-7 of that); the f32 ray
//! starts where the f64 ray enters the meshes' padded bounds, so its origin is no larger than
//! the scene; and the distance handed back to obvhs for pruning is rounded up.

use super::T_MIN;
use super::triangle::{ShearedRay, hit_triangle};
use crate::camera_ray::Ray;
use crate::{ObjectShape, Scene};
use glam::{DVec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::builder::build_bvh2;
use obvhs::ray::{Ray as BvhRay, RayHit};
use std::time::Duration;

/// Relative padding of triangle boxes: 40x the f32 unit round-off (6e-8).
const BOX_PAD: f64 = 2.4e-6;

/// One triangle in world space.
#[derive(Clone, Copy, Debug)]
struct WorldTriangle {
    positions: [DVec3; 3],
    /// Unit vertex normals, world space.
    normals: [DVec3; 3],
    material: usize,
}

/// A mesh hit: distance, unit shading normal facing the ray, material.
pub(super) type MeshHit = (f64, DVec3, usize);

/// Every mesh triangle of a scene and a BVH over them.
#[derive(Clone)]
pub(super) struct MeshBvh {
    bvh: Bvh2,
    triangles: Vec<WorldTriangle>,
    /// The padded bounds of all triangles, f64.
    lo: DVec3,
    hi: DVec3,
}

impl std::fmt::Debug for MeshBvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshBvh")
            .field("triangles", &self.triangles.len())
            .field("nodes", &self.bvh.nodes.len())
            .field("bounds", &(self.lo, self.hi))
            .finish()
    }
}

impl MeshBvh {
    /// The triangles of every [`ObjectShape::Mesh`] object of `scene`, placed by its transform; `None`
    /// when there are none.
    pub(super) fn new(scene: &Scene) -> Option<Self> {
        let mut triangles = Vec::new();
        for object in &scene.objects {
            let ObjectShape::Mesh(index) = object.shape else { continue };
            let Some(mesh) = scene.meshes.get(index) else { continue };
            let m = object.transform.matrix();
            let normal_to_world = m.matrix3.inverse().transpose();
            let positions: Vec<DVec3> = mesh.positions.iter().map(|&p| m.transform_point3(p)).collect();
            let normals: Vec<DVec3> =
                mesh.normals.iter().map(|&n| (normal_to_world * n).try_normalize().unwrap_or(DVec3::Z)).collect();
            for t in &mesh.triangles {
                let [a, b, c] = t.map(|i| i as usize);
                if a.max(b).max(c) >= positions.len() || a.max(b).max(c) >= normals.len() {
                    continue; // not from a validated scene; nothing sensible to draw
                }
                triangles.push(WorldTriangle {
                    positions: [positions[a], positions[b], positions[c]],
                    normals: [normals[a], normals[b], normals[c]],
                    material: object.material,
                });
            }
        }
        if triangles.is_empty() {
            return None;
        }
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for t in &triangles {
            for p in t.positions {
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        let pad = BOX_PAD * lo.abs().max(hi.abs()).max_element().max(f64::MIN_POSITIVE);
        let to_f32 = |v: DVec3| Vec3A::from_array(v.to_array().map(|c| (c as f32).clamp(-f32::MAX, f32::MAX)));
        let boxes: Vec<Aabb> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.positions;
                Aabb { min: to_f32(a.min(b).min(c) - pad), max: to_f32(a.max(b).max(c) + pad) }
            })
            .collect();
        let bvh = build_bvh2(&boxes, BvhBuildParams::medium_build(), &mut Duration::default());
        Some(Self { bvh, triangles, lo: lo - pad, hi: hi + pad })
    }

    /// The nearest triangle along `ray` with `T_MIN < t < t_max`.
    ///
    /// The shading normal is the barycentric interpolation of the vertex normals, normalised
    /// (Phong shading; the geometric normal where they cancel). Meshes are two-sided surfaces
    /// like the plane: the geometric normal is turned to face the ray, and the shading normal
    /// is flipped to its side.
    pub(super) fn intersect(&self, ray: &Ray, t_max: f64) -> Option<MeshHit> {
        // Where the f64 ray is inside the padded bounds (slabs; NaN from 0 * inf is ignored).
        let inv = ray.dir.recip();
        let (a, b) = ((self.lo - ray.origin) * inv, (self.hi - ray.origin) * inv);
        let (enter, exit) = (a.min(b).max_element(), a.max(b).min_element().min(t_max));
        if enter.is_nan() || exit < enter || exit <= T_MIN {
            return None;
        }
        let start = enter.max(0.0);
        let origin = ray.at(start);
        let dir = ray.dir.as_vec3a();
        // A zero direction component becomes a tiny one of its sign: finite reciprocals, so the
        // slab test never forms 0 * inf (obvhs' own `Ray::new` clamps to 1/EPSILON instead,
        // which clips boxes along near-axis rays).
        let inv_dir = dir.to_array().map(|c| if c.abs() < 1e-30 { 1e30f32.copysign(c) } else { 1.0 / c });
        let bvh_ray = BvhRay {
            origin: origin.as_vec3a(),
            direction: dir,
            inv_direction: Vec3A::from_array(inv_dir),
            tmin: 0.0,
            tmax: if t_max.is_finite() { ((t_max - start) as f32).next_up() } else { f32::INFINITY },
        };
        let sheared = ShearedRay::new(ray);
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        let mut bvh_hit = RayHit::none();
        self.bvh.ray_traverse(bvh_ray, &mut bvh_hit, |_, id| {
            let k = self.bvh.primitive_indices[id] as usize;
            match hit_triangle(&sheared, &self.triangles[k].positions) {
                Some((t, weights)) if t < t_max && best.is_none_or(|(bt, ..)| t < bt) => {
                    best = Some((t, k, weights));
                    ((t - start) as f32).next_up()
                }
                _ => f32::INFINITY,
            }
        });
        let (t, k, w) = best?;
        let tri = &self.triangles[k];
        let [p0, p1, p2] = tri.positions;
        let mut geometric = (p1 - p0).cross(p2 - p0).try_normalize().unwrap_or(-ray.dir);
        if geometric.dot(ray.dir) > 0.0 {
            geometric = -geometric;
        }
        let interpolated = tri.normals[0] * w[0] + tri.normals[1] * w[1] + tri.normals[2] * w[2];
        let mut normal = interpolated.try_normalize().unwrap_or(geometric);
        if normal.dot(geometric) < 0.0 {
            normal = -normal;
        }
        Some((t, normal, tri.material))
    }
}
