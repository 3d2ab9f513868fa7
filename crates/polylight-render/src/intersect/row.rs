//! Primary visibility a whole image row at a time: what [`SceneGeometry::intersect`] gives for
//! each pixel's ray, bit for bit, with the per-row work hoisted and the planes (the common
//! analytic primitive: floors, walls) tested in branch-free loops over the row.
//!
//! Per object the ray origin's local image `A^-1 (o - t)` is the same for every pixel, so it
//! is computed once; a plane then costs one division per pixel (`t = -o.y / d.y`), and its
//! world normal (`normalize(A^-T y)`, flipped to face the ray) is computed once per object.

use super::primitives::{hit_box, hit_sphere};
use super::{Hit, Prepared, SceneGeometry, T_MIN};
use crate::ObjectShape;
use crate::camera_ray::{Ray, RayRows};
use glam::{DMat3, DVec3};

/// No object hit (yet) at a pixel.
const NO_OBJECT: u64 = u64::MAX;

/// Reusable per-row buffers for [`SceneGeometry::intersect_row`] (one per thread).
#[derive(Clone, Debug, Default)]
pub struct RowScratch {
    /// Unit ray directions, x, y, z.
    dir: [Vec<f64>; 3],
    /// Nearest analytic hit distance so far.
    t: Vec<f64>,
    /// Index into the prepared objects of that hit, or [`NO_OBJECT`] (u64: as wide as the
    /// distances, so the plane loop's selects vectorise).
    object: Vec<u64>,
    /// Its local normal (boxes and spheres; a plane's is +y).
    local_normal: [Vec<f64>; 3],
    /// The discriminant of the pixel's ray against the current object's bounding sphere
    /// (negative: the ray misses it; f64, so that the loop computing it vectorises).
    bound_disc: Vec<f64>,
}

/// Takes a row's hits in pixel order. A trait rather than a closure: a method inlines into the
/// AVX2 function that runs the row (`simd::dispatch::visibility_row`), a closure may not.
pub trait RowHits {
    /// The hit (or miss) of pixel `x`.
    fn hit(&mut self, x: usize, hit: Option<Hit>);
}

/// Collects the hits.
impl RowHits for Vec<Option<Hit>> {
    fn hit(&mut self, _x: usize, hit: Option<Hit>) {
        self.push(hit);
    }
}

impl SceneGeometry {
    /// The nearest hit of each pixel `0..width` of row `y`, in order, passed to `emit`: equal
    /// to [`Self::intersect`] of [`crate::CameraRays::ray`] at each pixel.
    #[inline(always)]
    pub fn intersect_row(&self, rows: &RayRows, y: u32, width: u32, scratch: &mut RowScratch, emit: &mut impl RowHits) {
        rows.row(y, width, &mut scratch.dir);
        let n = scratch.dir[0].len();
        // Resized once (rows share a width), then filled: `fill` vectorises, a `resize` from
        // empty writes element by element.
        scratch.t.resize(n, f64::INFINITY);
        scratch.t.fill(f64::INFINITY);
        scratch.object.resize(n, NO_OBJECT);
        scratch.object.fill(NO_OBJECT);
        let origin = rows.rays().origin();
        for (index, object) in self.objects.iter().enumerate() {
            let index = index as u64;
            let o = object.world_to_local.transform_point3(origin);
            match object.shape {
                ObjectShape::Plane => plane_row(o, object, index, scratch),
                ObjectShape::Box | ObjectShape::Sphere => solid_row(o, object, index, scratch),
                ObjectShape::Mesh(_) => {}
            }
        }
        let [dx, dy, dz] = &scratch.dir;
        let dirs = dx[..n].iter().zip(&dy[..n]).zip(&dz[..n]);
        // Boxes and spheres wrote their normals; a row without them may leave them unsized (or
        // sized by an earlier scene, unread: no pixel's hit is then a box or sphere).
        let [nx, ny, nz] = &scratch.local_normal;
        let normals = (nx.len() >= n).then(|| (&nx[..n], &ny[..n], &nz[..n]));
        for (i, (((&x, &y), &z), (&t, &object))) in
            dirs.zip(scratch.t[..n].iter().zip(&scratch.object[..n])).enumerate()
        {
            let ray = Ray { origin, dir: DVec3::new(x, y, z) };
            let local_normal = normals.map_or(DVec3::ZERO, |(nx, ny, nz)| DVec3::new(nx[i], ny[i], nz[i]));
            emit.hit(i, self.finish_hit(&ray, t, object, local_normal));
        }
    }

    /// The hit of one pixel from its nearest analytic hit (`object` and distance `t`): the
    /// meshes up to it, else the object's normal and position, as [`Self::intersect`] makes them.
    #[inline(always)]
    fn finish_hit(&self, ray: &Ray, t: f64, object: u64, local_normal: DVec3) -> Option<Hit> {
        let t_max = if object == NO_OBJECT { f64::INFINITY } else { t };
        if let Some((t, normal, material)) = self.meshes.as_ref().and_then(|m| m.intersect(ray, t_max)) {
            return Some(Hit { t, position: ray.at(t), normal, material });
        }
        let object = self.objects.get(object as usize)?;
        let normal = if object.shape == ObjectShape::Plane {
            let normal = object.plane_normal;
            if normal.dot(ray.dir) > 0.0 { -normal } else { normal }
        } else {
            (object.normal_to_world * local_normal).normalize()
        };
        Some(Hit { t, position: ray.at(t), normal, material: object.material })
    }
}

/// `m (x, y, z)` in `DMat3 * DVec3`'s order of operations (so the same bits as
/// `DAffine3::transform_vector3`), on scalars so that the row loops vectorise.
#[inline(always)]
fn local_direction(m: &DMat3, x: f64, y: f64, z: f64) -> (f64, f64, f64) {
    (
        m.x_axis.x * x + m.y_axis.x * y + m.z_axis.x * z,
        m.x_axis.y * x + m.y_axis.y * y + m.z_axis.y * z,
        m.x_axis.z * x + m.y_axis.z * y + m.z_axis.z * z,
    )
}

/// `hit_plane` of every pixel's ray (local origin `o`) against one plane, keeping the nearer
/// hits: `DAffine3::transform_vector3` and `hit_plane`'s operations in their order.
#[inline(always)]
fn plane_row(o: DVec3, object: &Prepared, index: u64, scratch: &mut RowScratch) {
    let m = object.world_to_local.matrix3;
    let n = scratch.t.len();
    let [dx, dy, dz] = &scratch.dir;
    let (dx, dy, dz, best_t, best) = (&dx[..n], &dy[..n], &dz[..n], &mut scratch.t[..n], &mut scratch.object[..n]);
    for i in 0..n {
        let (lx, ly, lz) = local_direction(&m, dx[i], dy[i], dz[i]);
        let t = -o.y / ly;
        let (px, pz) = (o.x + lx * t, o.z + lz * t);
        // A hit's t is finite and the distance without a hit is infinite, so `t < best_t` is
        // `intersect`'s "no hit yet or nearer"; selects rather than branches, to vectorise.
        let nearer = t > T_MIN && t.is_finite() && px.abs() <= 1.0 && pz.abs() <= 1.0 && t < best_t[i];
        best_t[i] = if nearer { t } else { best_t[i] };
        best[i] = if nearer { index } else { best[i] };
    }
}

/// A box or sphere against every pixel's ray: first, in one branch-free loop over the row,
/// which rays meet the object's bounding sphere; then the scalar test of those alone. Most of a
/// row's rays miss a small object (the default scene at 1280x720: the boxes and spheres took a
/// quarter of the frame's time, tested at every pixel).
#[inline(always)]
fn solid_row(o: DVec3, object: &Prepared, index: u64, scratch: &mut RowScratch) {
    let n = scratch.t.len();
    for normal in &mut scratch.local_normal {
        normal.resize(n, 0.0);
    }
    // The local cube [-1, 1]^3 lies in the sphere of radius sqrt(3), the unit sphere in itself.
    // The margin (1e-4 of r^2) dwarfs the rounding of the discriminant, so no ray that hits is
    // dropped (the row test compares every pixel with `intersect`).
    let r2 = if object.shape == ObjectShape::Box { 3.0 } else { 1.0 } * (1.0 + 1e-4);
    let c = o.dot(o) - r2;
    let m = object.world_to_local.matrix3;
    let [dx, dy, dz] = &scratch.dir;
    let (dx, dy, dz) = (&dx[..n], &dy[..n], &dz[..n]);
    scratch.bound_disc.resize(n, 0.0);
    for (((disc, &x), &y), &z) in scratch.bound_disc.iter_mut().zip(dx).zip(dy).zip(dz) {
        let (lx, ly, lz) = local_direction(&m, x, y, z);
        let b = o.x * lx + o.y * ly + o.z * lz;
        *disc = b * b - (lx * lx + ly * ly + lz * lz) * c;
    }
    // The buffers as slices of one length, taken once: indexing the scratch's vectors inside
    // the loop reloads and bounds-checks each of them per pixel.
    let (disc, best_t, best) = (&scratch.bound_disc[..n], &mut scratch.t[..n], &mut scratch.object[..n]);
    let [nx, ny, nz] = &mut scratch.local_normal;
    let (nx, ny, nz) = (&mut nx[..n], &mut ny[..n], &mut nz[..n]);
    let is_box = object.shape == ObjectShape::Box;
    for i in 0..n {
        // Not `>= 0`: a NaN ray goes on to the exact test, which rejects it.
        if disc[i] < 0.0 {
            continue;
        }
        let dir = DVec3::new(dx[i], dy[i], dz[i]);
        let d = object.world_to_local.transform_vector3(dir);
        let hit = if is_box { hit_box(o, d) } else { hit_sphere(o, d) };
        if let Some((t, normal)) = hit
            && (best[i] == NO_OBJECT || t < best_t[i])
        {
            best_t[i] = t;
            best[i] = index;
            (nx[i], ny[i], nz[i]) = (normal.x, normal.y, normal.z);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CameraRays;

    /// Every pixel of every shipped scene (planes, boxes, spheres, meshes), and of a plane
    /// seen from below: the row path gives exactly `intersect`'s hits.
    #[test]
    fn rows_equal_per_pixel_intersections() {
        let scenes = crate::test_scenes::shipped_and_below(&["default", "mesh", "shapes", "grazing", "many"]);
        let (w, h) = (61, 37);
        let (mut hits, mut total) = (0, 0);
        for scene in &scenes {
            let geometry = SceneGeometry::new(scene);
            let rays = CameraRays::new(&scene.camera, w, h);
            let rows = RayRows::new(rays);
            let mut scratch = RowScratch::default();
            for y in 0..h {
                let mut row: Vec<Option<Hit>> = Vec::new();
                geometry.intersect_row(&rows, y, w, &mut scratch, &mut row);
                assert_eq!(row.len(), w as usize);
                for (x, got) in row.into_iter().enumerate() {
                    let want = geometry.intersect(&rays.ray(x as u32, y));
                    assert_eq!(got, want, "pixel ({x}, {y})");
                    hits += usize::from(want.is_some());
                    total += 1;
                }
            }
        }
        assert!(hits > total / 2 && hits < total, "{hits} hits of {total}");
    }
}
