//! The `#[repr(C)]` twins of the modules' light structs. Each struct's size and field offsets
//! are tested against naga's layout of the WGSL struct (`tests/layout.rs`): `vec3<f32>` is
//! 16-aligned, so every `[f32; 3]` is followed by a 4-byte scalar.

use bytemuck::{Pod, Zeroable};
use glam::DVec3;
use polylight::polygon::MAX_VERTICES;

/// WGSL `polylight::polygon::Light`: a polygon of up to 16 vertices stored as offsets from its
/// centroid.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightData {
    /// Emitted radiance `color * intensity`.
    pub radiance: [f32; 3],
    /// Number of vertices (3..=16).
    pub vertex_count: u32,
    /// Unit Newell normal (the emitting side of a one-sided light).
    pub normal: [f32; 3],
    /// 1 if two-sided.
    pub two_sided: u32,
    /// Mean of the vertices.
    pub centroid: [f32; 3],
    /// 1 if the polygon is convex ([`is_convex`]): the shader's single-exit clipping path.
    pub convex: u32,
    /// The largest `|vertex - centroid|` (f64, rounded up to f32).
    pub radius: f32,
    /// Padding.
    pub pad0: u32,
    /// Padding.
    pub pad1: u32,
    /// Padding.
    pub pad2: u32,
    /// `vertex - centroid` (f64 difference rounded to f32), `w = 0`.
    pub offsets: [[f32; 4]; MAX_VERTICES],
}

impl LightData {
    /// A planar polygon of 3 to 16 `vertices` (more are dropped), counter-clockwise seen from
    /// its lit side, with unit normal `normal` (the emitting side of a one-sided light) and
    /// emitted radiance `radiance` (`color * intensity`). The centroid and the offsets are
    /// taken in f64, so a small light far from the origin keeps its shape in f32.
    #[must_use]
    pub fn from_polygon(vertices: &[DVec3], normal: DVec3, two_sided: bool, radiance: DVec3) -> Self {
        let n = vertices.len().min(MAX_VERTICES);
        let centroid = vertices[..n].iter().copied().sum::<DVec3>() / n as f64;
        let mut offsets = [[0.0; 4]; MAX_VERTICES];
        let mut radius = 0.0f64;
        for (o, v) in offsets.iter_mut().zip(vertices) {
            let d = *v - centroid;
            radius = radius.max(d.length());
            *o = [d.x as f32, d.y as f32, d.z as f32, 0.0];
        }
        Self {
            radiance: f32x3(radiance),
            vertex_count: n as u32,
            normal: f32x3(normal),
            two_sided: u32::from(two_sided),
            centroid: f32x3(centroid),
            convex: u32::from(is_convex(&vertices[..n], normal)),
            // Rounded up by one part in 2^23 so no f32 offset is longer.
            radius: (radius * (1.0 + 1.2e-7)) as f32,
            pad0: 0,
            pad1: 0,
            pad2: 0,
            offsets,
        }
    }
}

/// Whether the planar polygon `vertices` (normal `normal`) is convex: every turn is to the
/// same side of `normal` (none strictly against it, collinear vertices allowed) and the
/// exterior angles add up to one full turn (which rules out star polygons such as a
/// pentagram). A line then crosses its boundary at most twice, which the shader's convex
/// clipping path relies on; anything else takes the general path.
#[must_use]
pub fn is_convex(vertices: &[DVec3], normal: DVec3) -> bool {
    let n = vertices.len();
    if n < 3 {
        return false;
    }
    let mut turning = 0.0;
    for i in 0..n {
        let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
        let (e0, e1) = (b - a, c - b);
        let sin = e0.cross(e1).dot(normal);
        if sin < 0.0 {
            return false;
        }
        turning += sin.atan2(e0.dot(e1));
    }
    (turning - std::f64::consts::TAU).abs() < 1e-6
}

/// WGSL `polylight::shapes::SHAPE_LIGHT_*` codes ([`ShapeLightData::kind`]).
pub mod shape_light_kind {
    /// A tube (cylinder about a segment).
    pub const TUBE: u32 = 0;
    /// An ellipse or disk.
    pub const ELLIPSE: u32 = 1;
    /// A sphere.
    pub const SPHERE: u32 = 2;
}

/// WGSL `polylight::shapes::SHAPE_LIGHT_*` flag bits ([`ShapeLightData::flags`]).
pub mod shape_light_flags {
    /// The ellipse emits on both sides. (No bit for a tube's end caps: the core shades open
    /// and capped ends alike, `polylight::shape::tube`, so the shader has nothing to read.)
    pub const TWO_SIDED: u32 = 1;
}

/// WGSL `polylight::shapes::ShapeLight`: one tube, ellipse (disk) or sphere light in world space.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ShapeLightData {
    /// Emitted radiance `color * intensity`.
    pub radiance: [f32; 3],
    /// A [`shape_light_kind`].
    pub kind: u32,
    /// Tube: `p0`; ellipse and sphere: the centre.
    pub a: [f32; 3],
    /// Tube and sphere radius (0 for ellipses).
    pub radius: f32,
    /// Tube: `p1 - p0` (the f64 difference, rounded); ellipse: `axis_u`.
    pub b: [f32; 3],
    /// [`shape_light_flags`].
    pub flags: u32,
    /// Ellipse: `axis_v`.
    pub c: [f32; 3],
    /// Padding to 64 bytes.
    pub pad0: u32,
}

impl ShapeLightData {
    /// From a validated world-space shape and its radiance (what `polylight_render`'s scene
    /// shape light holds).
    #[must_use]
    pub fn new(shape: &polylight::shape::Shape, radiance: DVec3) -> Self {
        use polylight::shape::Shape as S;
        let (kind, a, radius, b, flags, c) = match shape {
            S::Tube(t) => (shape_light_kind::TUBE, t.p0(), t.radius(), t.p1() - t.p0(), 0, DVec3::ZERO),
            S::Ellipse(e) => (
                shape_light_kind::ELLIPSE,
                e.center(),
                0.0,
                e.axis_u(),
                if e.sides() == polylight::Sides::Two { shape_light_flags::TWO_SIDED } else { 0 },
                e.axis_v(),
            ),
            S::Sphere(s) => (shape_light_kind::SPHERE, s.center(), s.radius(), DVec3::ZERO, 0, DVec3::ZERO),
        };
        Self {
            radiance: f32x3(radiance),
            kind,
            a: f32x3(a),
            radius: radius as f32,
            b: f32x3(b),
            flags,
            c: f32x3(c),
            pad0: 0,
        }
    }
}

fn f32x3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}
