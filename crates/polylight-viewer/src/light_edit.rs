//! Editing a [`Light`]: move, rotate, scale, vertex count and in-plane vertex edits, each
//! result re-validated by [`Polygon::new`] (the check the scene loader applies), so an edit
//! that would make an invalid light is refused and the light stays as it was.

use glam::{DQuat, DVec3};
use polylight::Polygon;
use polylight::polygon::MAX_VERTICES;
use polylight::texture::TexturedQuad;
use polylight_render::Light;

/// Why an edit was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The edited vertices do not form a valid light polygon.
    #[error("the edited light is not a valid polygon: {0}")]
    Polygon(String),
    /// A vertex count outside 3..=16.
    #[error("a light has 3 to {MAX_VERTICES} vertices, got {0}")]
    VertexCount(usize),
    /// A non-finite or non-positive factor, or a non-finite offset.
    #[error("{0}")]
    Value(String),
}

/// The mean of the vertices (the point edits rotate and scale about).
#[must_use]
pub fn centroid(light: &Light) -> DVec3 {
    light.vertices.iter().copied().sum::<DVec3>() / light.vertices.len() as f64
}

/// `light` with new world-space vertices (winding kept as given), validated.
pub fn with_vertices(light: &Light, vertices: Vec<DVec3>) -> Result<Light, EditError> {
    let polygon = Polygon::new(&vertices).map_err(|e| EditError::Polygon(e.to_string()))?;
    // A textured light's texture coordinates need a convex quad (the scene loader's check).
    if light.texture.is_some() {
        TexturedQuad::new(polygon).map_err(|e| EditError::Polygon(format!("a textured light: {e}")))?;
    }
    Ok(Light { vertices, polygon, ..light.clone() })
}

/// Translated by `delta` (world space).
pub fn translate(light: &Light, delta: DVec3) -> Result<Light, EditError> {
    if !delta.is_finite() {
        return Err(EditError::Value(format!("the offset must be finite, got {delta}")));
    }
    with_vertices(light, light.vertices.iter().map(|v| *v + delta).collect())
}

/// Rotated by `degrees` about the line through the centroid along `axis` (right-handed).
pub fn rotate(light: &Light, axis: DVec3, degrees: f64) -> Result<Light, EditError> {
    let Some(axis) = axis.try_normalize().filter(|_| degrees.is_finite()) else {
        return Err(EditError::Value(format!("cannot rotate by {degrees} degrees about {axis}")));
    };
    let c = centroid(light);
    let q = DQuat::from_axis_angle(axis, degrees.to_radians());
    with_vertices(light, light.vertices.iter().map(|v| c + q * (*v - c)).collect())
}

/// Scaled by `factor` (> 0) about the centroid.
pub fn scale(light: &Light, factor: f64) -> Result<Light, EditError> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(EditError::Value(format!("the scale factor must be finite and > 0, got {factor}")));
    }
    let c = centroid(light);
    with_vertices(light, light.vertices.iter().map(|v| c + (*v - c) * factor).collect())
}

/// The light's plane: unit `(u, v)` axes with `u x v = normal`, `u` toward the first vertex.
#[must_use]
pub fn plane_axes(light: &Light) -> (DVec3, DVec3) {
    let n = light.normal();
    let c = centroid(light);
    let first = light.vertices[0] - c;
    let u = (first - n * first.dot(n)).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
    (u, n.cross(u))
}

/// A regular polygon of `count` vertices in the light's plane, about its centroid, as far out
/// as its farthest vertex, first vertex where the first vertex was, counter-clockwise about
/// the normal (so a one-sided light keeps its emitting side).
pub fn regular(light: &Light, count: usize) -> Result<Light, EditError> {
    if !(3..=MAX_VERTICES).contains(&count) {
        return Err(EditError::VertexCount(count));
    }
    let c = centroid(light);
    let radius = light.vertices.iter().map(|v| (*v - c).length()).fold(0.0, f64::max);
    let (u, v) = plane_axes(light);
    let vertices = (0..count)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / count as f64;
            c + (u * phi.cos() + v * phi.sin()) * radius
        })
        .collect();
    with_vertices(light, vertices)
}

/// The vertices as `(u, v)` coordinates in the light's plane ([`plane_axes`], origin at the
/// centroid): what the panel edits, so that edits keep the light planar.
#[must_use]
pub fn plane_coordinates(light: &Light) -> Vec<[f64; 2]> {
    let c = centroid(light);
    let (u, v) = plane_axes(light);
    light.vertices.iter().map(|p| [(*p - c).dot(u), (*p - c).dot(v)]).collect()
}

/// Vertex `index` moved to plane coordinates `uv` (of [`plane_coordinates`] of the same
/// light), validated: a self-intersecting result is refused.
pub fn set_vertex_in_plane(light: &Light, index: usize, uv: [f64; 2]) -> Result<Light, EditError> {
    if index >= light.vertices.len() || !uv.iter().all(|x| x.is_finite()) {
        return Err(EditError::Value(format!("no vertex {index} or a non-finite coordinate {uv:?}")));
    }
    let c = centroid(light);
    let (u, v) = plane_axes(light);
    let mut vertices = light.vertices.clone();
    vertices[index] = c + u * uv[0] + v * uv[1];
    with_vertices(light, vertices)
}
