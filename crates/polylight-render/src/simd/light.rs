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
        let mut vertices = [[0.0; 3]; MAX_VERTICES];
        let len = light.vertices.len().min(MAX_VERTICES);
        for (out, v) in vertices.iter_mut().zip(&light.vertices) {
            *out = (*v - eye).as_vec3().to_array();
        }
        let normal = light.normal();
        // The scalar path's side test uses the polygon's centroid: so does this plane.
        let centroid = light.vertices[..len].iter().copied().sum::<DVec3>() / len as f64 - eye;
        Self {
            vertices,
            len,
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
