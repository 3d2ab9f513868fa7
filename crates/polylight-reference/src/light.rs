//! A polygonal emitter prepared for one shading point: facing test, the
//! part above the horizon triangulated, uniform area sampling and the
//! matching solid-angle density.

use crate::error::ReferenceError;
use crate::polygon::{PlanarPolygon, clip_triangle_above_horizon, triangle_area};
use glam::DVec3;

/// An emitter that can contribute to the shading point at the origin.
#[derive(Clone, Debug)]
pub struct PreparedLight {
    /// The full polygon (used for ray intersection).
    pub(crate) polygon: PlanarPolygon,
    /// Triangles covering the polygon clipped to `z >= 0`.
    pub triangles: Vec<[DVec3; 3]>,
    /// Running sums of the triangle areas (last entry = `area`).
    cumulative: Vec<f64>,
    /// Area of the polygon clipped to `z >= 0`.
    pub area: f64,
    /// `|offset|`: distance from the origin to the light's plane.
    pub height: f64,
}

impl PreparedLight {
    /// Prepares the light. Returns `Ok(None)` when the light contributes
    /// exactly nothing: degenerate polygon, plane through the shading point,
    /// one-sided light facing away (`dot(n, p0) >= 0` with `n` the Newell
    /// normal), or no part above the horizon.
    ///
    /// The polygon is triangulated first (ear clipping, so non-convex
    /// polygons are fine) and each triangle is then clipped against
    /// `z >= 0`; this is the same region as clipping the polygon first, but
    /// never produces the zero-width bridges that clipping a non-convex
    /// polygon can create.
    pub fn new(vertices: &[DVec3], two_sided: bool) -> Result<Option<Self>, ReferenceError> {
        let Some(polygon) = PlanarPolygon::new(vertices)? else {
            return Ok(None);
        };
        let lit = if two_sided { polygon.offset != 0.0 } else { polygon.offset < 0.0 };
        if !lit {
            return Ok(None);
        }
        let mut triangles = Vec::new();
        for t in polygon.triangulate()? {
            let tri = t.map(|i| polygon.vertices[i]);
            triangles.extend(clip_triangle_above_horizon(tri));
        }
        let mut cumulative = Vec::with_capacity(triangles.len());
        let mut area = 0.0;
        for t in &triangles {
            area += triangle_area(t[0], t[1], t[2]);
            cumulative.push(area);
        }
        // Clipping only removes area.
        debug_assert!(area <= polygon.area * (1.0 + 1e-9), "clipped area {area} exceeds polygon area {}", polygon.area);
        if area.is_nan() || area <= 0.0 {
            return Ok(None);
        }
        let height = polygon.offset.abs();
        Ok(Some(PreparedLight { polygon, triangles, cumulative, area, height }))
    }

    /// Uniform area sampling of the clipped polygon: a triangle chosen with
    /// probability proportional to its area, then a uniform point in it
    /// (Turk, "Generating Random Points in Triangles", Graphics Gems, 1990:
    /// `s = sqrt(u1)`, barycentrics `(1 - s, s (1 - u2), s u2)`).
    ///
    /// Returns the unit direction `L` to the point and its solid-angle
    /// density `pdf_w = pdf_A d^2 / |cos theta_light| = d^3 / (A h)`
    /// (`d` = distance, `h` = plane distance, since `|n . p| = h` on the
    /// plane).
    pub fn sample(&self, u0: f64, u1: f64, u2: f64) -> (DVec3, f64) {
        let x = u0 * self.area;
        let k = self.cumulative.partition_point(|&c| c <= x).min(self.triangles.len() - 1);
        let [a, b, c] = self.triangles[k];
        let s = u1.sqrt();
        let p = a * (1.0 - s) + b * (s * (1.0 - u2)) + c * (s * u2);
        let d = p.length();
        (p / d, d * d * d / (self.area * self.height))
    }

    /// Solid-angle density of [`Self::sample`] in the unit direction `l`:
    /// `Some(pdf)` if the ray from the origin along `l` hits the clipped
    /// polygon (i.e. hits the polygon with `l.z > 0`), `None` otherwise.
    pub fn pdf(&self, l: DVec3) -> Option<f64> {
        if l.z.is_nan() || l.z <= 0.0 {
            return None;
        }
        let t = self.polygon.intersect(l)?;
        Some(t * t * t / (self.area * self.height))
    }
}
