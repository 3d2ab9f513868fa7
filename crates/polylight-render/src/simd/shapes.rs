//! The shape-light pass: tubes, disks, ellipses and spheres (Heitz and Hill 2017,
//! `polylight::shape`) shaded four points at a time in f64 lanes, with the core's math
//! ([`super::line`], [`super::ellipse`], [`super::sphere`], [`super::horizon`]), so the result
//! is `cpu::shade_point`'s up to rounding.
//!
//! Each point's frame, lobe and albedos are computed once per point, in lanes too, and shared
//! by every shape light ([`shade_shape_row`]: `polylight::ShadingFrame::new` and
//! `polylight::SpecularLobe::unit` in f64 lanes, the table through [`MaterialTables::lookup`],
//! bit-exact with `LtcTable::lookup`); each light is moved to the lanes' local frames and
//! integrated twice (`M^-1` for the specular term, the identity for the diffuse term).

use super::ellipse::ellipse_integrate;
use super::lanes64::{D, D3, LANES64, M3};
use super::line::{TubeLanes, line_integral, tube_integrate};
use super::sphere::sphere_integrate;
use super::table::MaterialTables;
use crate::intersect::Hit;
use crate::{Material, ShapeLight};
use glam::{DMat3, DVec3};
use polylight::polygon::Sides;
use polylight::shape::Shape;

/// A shape light in world space, prepared once per frame.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Prepared {
    Tube { p0: DVec3, p1: DVec3, radius: f64, ends: [(DVec3, DVec3, DVec3); 2] },
    Ellipse { center: DVec3, u: DVec3, v: DVec3, two_sided: bool },
    Sphere { center: DVec3, radius: f64 },
}

/// A shape light ready for [`shade_shape_row`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneShapeLight {
    shape: Prepared,
    radiance: DVec3,
}

impl LaneShapeLight {
    /// Prepares `light` (world space): a tube's end disks are taken once here.
    #[must_use]
    pub fn new(light: &ShapeLight) -> Self {
        let shape = match light.shape {
            Shape::Tube(t) => Prepared::Tube {
                p0: t.p0(),
                p1: t.p1(),
                radius: t.radius(),
                ends: t.end_disks().map(|d| (d.center(), d.axis_u(), d.axis_v())),
            },
            Shape::Ellipse(e) => Prepared::Ellipse {
                center: e.center(),
                u: e.axis_u(),
                v: e.axis_v(),
                two_sided: e.sides() == Sides::Two,
            },
            Shape::Sphere(s) => Prepared::Sphere { center: s.center(), radius: s.radius() },
        };
        Self { shape, radiance: light.radiance() }
    }
}

/// Lanes of points: positions, rotations to the local frames, lobes.
struct PointLanes {
    position: D3,
    to_local: M3,
    m_inv: M3,
}

impl PointLanes {
    /// World point `w` in each lane's local frame.
    #[inline(always)]
    fn point(&self, w: DVec3) -> D3 {
        self.to_local.mul(D3::splat(w).minus(self.position))
    }

    /// World vector `w` in each lane's local frame.
    #[inline(always)]
    fn vector(&self, w: DVec3) -> D3 {
        self.to_local.mul(D3::splat(w))
    }
}

/// `Shape::integrate`'s final guard: NaN as 0, clamped to `[0, 1]` (a normalised distribution
/// integrates to at most 1 over any set of directions).
#[inline(always)]
fn guard(x: D) -> D {
    x.is_nan().select(D::ZERO, x.max(D::ZERO).min(D::ONE))
}

/// The specular (`M^-1`) and diffuse (identity) integrals of `light` in the lanes of `points`.
#[inline(always)]
fn integrals(light: &Prepared, points: &PointLanes) -> (D, D) {
    let identity = M3::splat(DMat3::IDENTITY);
    match *light {
        Prepared::Tube { p0, p1, radius, ends } => {
            let tube = TubeLanes {
                p0: points.point(p0),
                p1: points.point(p1),
                radius,
                ends: ends.map(|(c, u, v)| (points.point(c), points.vector(u), points.vector(v))),
            };
            (tube_integrate(&tube, &points.m_inv), diffuse_tube(&tube, &identity))
        }
        Prepared::Ellipse { center, u, v, two_sided } => {
            let (c, u, v) = (points.point(center), points.vector(u), points.vector(v));
            (ellipse_integrate(c, u, v, two_sided, &points.m_inv), ellipse_integrate(c, u, v, two_sided, &identity))
        }
        Prepared::Sphere { center, radius } => {
            let c = points.point(center);
            (sphere_integrate(c, radius, &points.m_inv, false), sphere_integrate(c, radius, &identity, true))
        }
    }
}

/// The tube's diffuse integral (the identity's determinant is exactly 1).
#[inline(always)]
fn diffuse_tube(tube: &TubeLanes, identity: &M3) -> D {
    let side = D::splat(2.0 * tube.radius) * line_integral(tube.p0, tube.p1, identity);
    tube.ends.iter().fold(side, |sum, (c, u, v)| sum + ellipse_integrate(*c, *u, *v, false, identity))
}

/// The materials' Schlick `f0` and diffuse colour in f64, as `cpu::shade_point` takes them.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeMaterials {
    colors: Vec<(DVec3, DVec3)>,
}

impl ShapeMaterials {
    /// `f0` and diffuse colour of each material.
    #[must_use]
    pub fn new(materials: &[Material]) -> Self {
        Self { colors: materials.iter().map(|m| (m.f0(), m.diffuse_color())).collect() }
    }
}

/// `w / |w|` per lane as `polylight::frame`'s `unit` computes it (dividing by the largest
/// component first), and the lanes where it exists (finite, non-zero).
#[inline(always)]
fn unit(w: D3) -> (D3, D) {
    let largest = w.max_abs();
    let finite = w.x.is_finite() & w.y.is_finite() & w.z.is_finite();
    let ok = finite & largest.simd_gt(D::ZERO);
    let scaled = w.scale(D::ONE / ok.select(largest, D::ONE));
    let recip = D::ONE / scaled.length();
    let ok = ok & recip.is_finite() & recip.simd_gt(D::ZERO);
    (scaled.scale(recip), ok)
}

/// The shape lights' shading of the points `hits` seen from `eye` (`None`: no surface), added to
/// `out` (one entry per point): each point's frame (`polylight::ShadingFrame::new`, f64 lanes),
/// lobe (`polylight::SpecularLobe::unit`: the table at the material's roughness and `cos theta`
/// in f32, `M^-1` composed with the view's azimuth rotation) and albedos, as
/// `cpu::shade_point` sets them up, then every light of `lights`, eight points at a time.
/// Points whose view is at or below the horizon (or degenerate) get nothing, as there.
pub fn shade_shape_row(
    hits: &[Option<Hit>],
    eye: DVec3,
    tables: &MaterialTables,
    materials: &ShapeMaterials,
    lights: &[LaneShapeLight],
    out: &mut [DVec3],
) {
    if lights.is_empty() {
        return;
    }
    for (chunk, out) in hits.chunks(2 * LANES64).zip(out.chunks_mut(2 * LANES64)) {
        let Some(filler) = chunk.iter().flatten().next() else { continue };
        // Empty lanes repeat a real point: their work is well-posed and thrown away.
        let hit = |l: usize| chunk.get(l).and_then(Option::as_ref).unwrap_or(filler);
        let hits: [&Hit; 2 * LANES64] = std::array::from_fn(hit);
        let present: [bool; 2 * LANES64] = std::array::from_fn(|l| chunk.get(l).is_some_and(Option::is_some));
        let halves: [Option<(PointLanes, D3, D)>; 2] = std::array::from_fn(|h| {
            let part: [&Hit; LANES64] = std::array::from_fn(|l| hits[h * LANES64 + l]);
            let position = D3::from_lanes(part.map(|h| h.position));
            let (n, n_ok) = unit(D3::from_lanes(part.map(|h| h.normal)));
            let (v, v_ok) = unit(D3::splat(eye).minus(position));
            let cos_theta = n.dot(v);
            let valid = n_ok & v_ok & cos_theta.simd_gt(D::ZERO);
            if !valid.any() {
                return None;
            }
            let t = v.minus(n.scale(cos_theta));
            let recip = D::ONE / t.length();
            let has_tangent = recip.is_finite() & recip.simd_gt(D::ZERO);
            let t1 = D3::select(has_tangent, t.scale(recip), super::ellipse::any_orthonormal(n));
            let t2 = n.cross(t1);
            // Rows T1, T2, N.
            let to_local = M3 {
                cols: [
                    D3 { x: t1.x, y: t2.x, z: n.x },
                    D3 { x: t1.y, y: t2.y, z: n.y },
                    D3 { x: t1.z, y: t2.z, z: n.z },
                ],
            };
            let view = to_local.mul(v);
            Some((PointLanes { position, to_local, m_inv: M3::default() }, view, valid))
        });
        let [first, second] = halves;
        if first.is_none() && second.is_none() {
            continue;
        }
        // The table at each lane's `view.z` in f32, eight lanes at once.
        let view_z: [f32; 2 * LANES64] = std::array::from_fn(|l| {
            let half = if l < LANES64 { &first } else { &second };
            half.as_ref().map_or(1.0, |h| h.1.z.to_array()[l % LANES64] as f32)
        });
        let material: [u32; 2 * LANES64] = std::array::from_fn(|l| hits[l].material as u32);
        let entry = tables.lookup(material, wide::f32x8::new(view_z));
        let channel = |c: wide::f32x8, h: usize| {
            let c = c.to_array();
            D::new(std::array::from_fn(|l| f64::from(c[h * LANES64 + l])))
        };
        for (h, half) in [first, second].into_iter().enumerate() {
            let Some((mut points, view, valid)) = half else { continue };
            let [x, y, z, w] = entry.m_inv.map(|c| channel(c, h));
            // SpecularLobe::unit: the view's azimuth rotated to 0 (X where it has none).
            let len = (view.x * view.x + view.y * view.y).sqrt();
            let recip = D::ONE / len;
            let has_azimuth = recip.is_finite() & recip.simd_gt(D::ZERO);
            let ax = has_azimuth.select(view.x * recip, D::ONE);
            let ay = has_azimuth.select(view.y * recip, D::ZERO);
            // [[x, 0, z], [0, 1, 0], [y, 0, w]] times the columns (ax, -ay, 0), (ay, ax, 0), z.
            points.m_inv = M3 {
                cols: [
                    D3 { x: x * ax, y: -ay, z: y * ax },
                    D3 { x: x * ay, y: ax, z: y * ay },
                    D3 { x: z, y: D::ZERO, z: w },
                ],
            };
            let (norm, fresnel) = (channel(entry.norm, h), channel(entry.fresnel, h));
            let part: [usize; LANES64] = std::array::from_fn(|l| hits[h * LANES64 + l].material);
            let f0 = D3::from_lanes(part.map(|m| materials.colors[m].0));
            let color = D3::from_lanes(part.map(|m| materials.colors[m].1));
            let albedo = D3 {
                x: f0.x * norm + (D::ONE - f0.x) * fresnel,
                y: f0.y * norm + (D::ONE - f0.y) * fresnel,
                z: f0.z * norm + (D::ONE - f0.z) * fresnel,
            };
            let sum = shade_lanes(&points, albedo, color, lights);
            let valid = valid.to_bitmask();
            for l in 0..LANES64 {
                let k = h * LANES64 + l;
                if k < out.len() && present[k] && valid & (1 << l) != 0 {
                    out[k] += sum.lane(l);
                }
            }
        }
    }
}

/// The radiance of every light of `lights` in the lanes of `points` (specular albedo and
/// diffuse colour per lane).
#[inline(always)]
fn shade_lanes(points: &PointLanes, albedo: D3, color: D3, lights: &[LaneShapeLight]) -> D3 {
    let mut sum = D3::default();
    for light in lights {
        let (specular, diffuse) = integrals(&light.shape, points);
        let (specular, diffuse) = (guard(specular), guard(diffuse));
        let r = light.radiance;
        sum.x += D::splat(r.x) * (color.x * diffuse + albedo.x * specular);
        sum.y += D::splat(r.y) * (color.y * diffuse + albedo.y * specular);
        sum.z += D::splat(r.z) * (color.z * diffuse + albedo.z * specular);
    }
    sum
}
