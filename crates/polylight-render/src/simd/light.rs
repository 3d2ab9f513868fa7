//! Lights prepared for the kernel: f32 vertices relative to the eye.

use crate::Light;
use glam::DVec3;
use polylight::Horizon;
use polylight::polygon::MAX_VERTICES;

/// One light in the kernel's units: positions relative to the eye (where f32 is most precise
/// for what the camera sees), in f32.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelLight {
    /// Vertices relative to the eye; the first `len` are used.
    pub vertices: [[f32; 3]; MAX_VERTICES],
    /// Number of vertices (3 to 16).
    pub len: usize,
    /// The vertices' centroid relative to the eye.
    pub centroid: [f32; 3],
    /// Vertex minus centroid (computed in f64): the light's shape to f32 rounding of its size,
    /// wherever it is; the first `len` are used.
    pub offsets: [[f32; 3]; MAX_VERTICES],
    /// The largest `|offset|`: every vertex is within it of the centroid.
    pub radius: f32,
    /// Unit right-hand-rule normal (the lit side of a one-sided light).
    pub normal: [f32; 3],
    /// `normal . centroid` (eye-relative): a point `p` is on the lit side when
    /// `normal . p - plane > 0`.
    pub plane: f32,
    /// Emitted radiance `color * intensity`.
    pub radiance: [f32; 3],
    /// Emits on both sides.
    pub two_sided: bool,
    /// How the kernel treats the horizon for this light: clipped (exact), or the sphere
    /// approximation ([`super::clipless`]).
    pub horizon: Horizon,
}

impl KernelLight {
    /// `light` for a camera at `eye` (world space, f64 until the final rounding).
    #[must_use]
    pub fn new(light: &Light, eye: DVec3) -> Self {
        let len = light.vertices.len().min(MAX_VERTICES);
        let world_centroid = light.vertices[..len].iter().copied().sum::<DVec3>() / len as f64;
        let (mut vertices, mut offsets) = ([[0.0; 3]; MAX_VERTICES], [[0.0; 3]; MAX_VERTICES]);
        for ((out, offset), v) in vertices.iter_mut().zip(&mut offsets).zip(&light.vertices) {
            *out = (*v - eye).as_vec3().to_array();
            *offset = (*v - world_centroid).as_vec3().to_array();
        }
        let normal = light.normal();
        // The scalar path's side test uses the polygon's centroid: so does this plane.
        let centroid = world_centroid - eye;
        Self {
            vertices,
            len,
            centroid: centroid.as_vec3().to_array(),
            offsets,
            radius: light.vertices[..len].iter().map(|v| v.distance(world_centroid)).fold(0.0, f64::max) as f32,
            normal: normal.as_vec3().to_array(),
            plane: normal.dot(centroid) as f32,
            radiance: light.radiance().as_vec3().to_array(),
            two_sided: light.two_sided,
            horizon: Horizon::Clip,
        }
    }

    /// The light with the horizon treated by `horizon`.
    #[must_use]
    pub fn with_horizon(self, horizon: Horizon) -> Self {
        Self { horizon, ..self }
    }
}
