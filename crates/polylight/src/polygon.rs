//! Planar polygonal lights: validation, horizon clipping and the closed-form contour integral.
//!
//! A [`Polygon`] holds 3 to [`MAX_VERTICES`] vertices of a simple planar polygon (convex or
//! not), given relative to the shading point. Its *normal* is the Newell normal, i.e. the
//! right-hand rule: a one-sided light emits toward the side from which its vertices are seen
//! counter-clockwise.

mod clip;
mod contour;
mod edge;

pub use clip::clip_to_upper_hemisphere;
pub use contour::{CONTOUR_CAPACITY, Contour};
pub use edge::{edge_integral_exact, edge_integral_fast, theta_over_sin_fast};

use glam::{DMat3, DVec3};
use std::f64::consts::TAU;

/// Most vertices a light polygon may have.
pub const MAX_VERTICES: usize = 16;

/// Relative tolerance of the planarity check: every vertex must lie within
/// `PLANARITY_TOLERANCE * diameter` of the polygon's best-fit plane.
pub const PLANARITY_TOLERANCE: f64 = 1e-4;

/// What is wrong with a polygon.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than 3 or more than [`MAX_VERTICES`] vertices.
    #[error("polygon has {0} vertices; it needs 3 to {MAX_VERTICES}")]
    VertexCount(usize),
    /// A coordinate is NaN or infinite.
    #[error("polygon vertex {index} is not finite: {vertex:?}")]
    NotFinite {
        /// Index of the vertex.
        index: usize,
        /// Its coordinates.
        vertex: [f64; 3],
    },
    /// The vertices span no area (collinear or coincident).
    #[error("polygon is degenerate: its vertices span no area")]
    Degenerate,
    /// Two non-adjacent edges cross or touch (the polygon is not simple).
    #[error("polygon is self-intersecting: edge {first} crosses edge {second} (edge i joins vertices i and i+1)")]
    SelfIntersecting {
        /// The first edge.
        first: usize,
        /// The second edge.
        second: usize,
    },
    /// A vertex lies too far from the plane of the others.
    #[error("polygon is not planar: vertex {index} is {distance:.3e} from the plane (tolerance {tolerance:.3e})")]
    NotPlanar {
        /// Index of the worst vertex.
        index: usize,
        /// Its distance from the best-fit plane.
        distance: f64,
        /// The allowed distance.
        tolerance: f64,
    },
}

/// A validated planar polygon, vertices relative to the shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    vertices: [DVec3; MAX_VERTICES],
    len: usize,
    normal: DVec3,
    /// The power of two the stored vertices were multiplied by.
    scale: f64,
}

impl Polygon {
    /// Validates `vertices`: 3..=16 finite points spanning an area, lying in one plane, and
    /// forming a simple polygon (no two edges cross or touch, convex or not).
    ///
    /// The vertices are stored scaled by a power of two (exact) so the largest coordinate is
    /// in [0.5, 1): every integral here is scale invariant, and this keeps squares and cross
    /// products of coordinates from 1e-300 to 1e300 away from underflow and overflow.
    pub fn new(vertices: &[DVec3]) -> Result<Self, PolygonError> {
        let len = vertices.len();
        if !(3..=MAX_VERTICES).contains(&len) {
            return Err(PolygonError::VertexCount(len));
        }
        if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(PolygonError::NotFinite { index, vertex: vertices[index].to_array() });
        }
        let largest = vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f64::max);
        if largest == 0.0 {
            return Err(PolygonError::Degenerate);
        }
        let mut stored = [DVec3::ZERO; MAX_VERTICES];
        let (half, rest) = power_of_two_scale(largest);
        for (s, v) in stored.iter_mut().zip(vertices) {
            *s = *v * half * rest;
        }
        let vertices = &stored[..len];
        let newell = newell_normal(vertices);
        let diameter = vertices.iter().flat_map(|a| vertices.iter().map(move |b| a.distance(*b))).fold(0.0, f64::max);
        // Area below (1e-12 diameter)^2 is indistinguishable from rounding noise.
        let area2 = newell.length();
        if area2.is_nan() || area2 <= 1e-12 * diameter * diameter {
            // No net area, yet the vertices may span a plane: a figure-eight whose two lobes
            // cancel is self-intersecting, not degenerate.
            if let Some(plane) = spanning_normal(vertices, diameter)
                && let Some((first, second)) = crossing_edges(vertices, plane)
            {
                return Err(PolygonError::SelfIntersecting { first, second });
            }
            return Err(PolygonError::Degenerate);
        }
        let normal = newell.normalize();
        let centroid = vertices.iter().copied().sum::<DVec3>() / len as f64;
        let tolerance = PLANARITY_TOLERANCE * diameter;
        let (index, distance) = vertices
            .iter()
            .map(|v| (v - centroid).dot(normal).abs())
            .enumerate()
            .fold((0, 0.0), |best, (i, d)| if d > best.1 { (i, d) } else { best });
        if distance > tolerance {
            return Err(PolygonError::NotPlanar {
                index,
                distance: distance / half / rest,
                tolerance: tolerance / half / rest,
            });
        }
        if let Some((first, second)) = crossing_edges(vertices, normal) {
            return Err(PolygonError::SelfIntersecting { first, second });
        }
        Ok(Self { vertices: stored, len, normal, scale: half * rest })
    }

    /// The same light seen from `origin` in a frame rotated by `rotation` (orthonormal, det +1):
    /// vertex `v` becomes `rotation * (v - origin)`. A rigid motion keeps a polygon planar,
    /// simple and non-degenerate, so nothing is validated again; only the power-of-two scale is
    /// redone for the new coordinates. This is how a renderer moves one validated light to every
    /// shading point.
    #[must_use]
    pub fn relative_to(&self, origin: DVec3, rotation: DMat3) -> Self {
        let mut moved = [DVec3::ZERO; MAX_VERTICES];
        for (m, v) in moved.iter_mut().zip(self.vertices()) {
            *m = rotation * (*v / self.scale - origin);
        }
        let largest = moved[..self.len].iter().map(|v| v.abs().max_element()).fold(0.0, f64::max);
        let (half, rest) = power_of_two_scale(largest);
        for m in &mut moved[..self.len] {
            *m = *m * half * rest;
        }
        Self { vertices: moved, len: self.len, normal: rotation * self.normal, scale: half * rest }
    }

    /// The vertices, in the order given, scaled by a power of two (see [`Polygon::new`]).
    #[must_use]
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices[..self.len]
    }

    /// Unit normal by the right-hand rule (the emitting side of a one-sided light).
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// Signed distance of the shading point (origin) from the polygon's plane, positive on the
    /// side the normal points to.
    #[must_use]
    pub fn origin_side(&self) -> f64 {
        self.scaled_origin_side() / self.scale
    }

    /// [`Polygon::origin_side`] in the stored (scaled) units: the same sign, never
    /// underflowing.
    fn scaled_origin_side(&self) -> f64 {
        let centroid = self.vertices().iter().copied().sum::<DVec3>() / self.len as f64;
        -centroid.dot(self.normal)
    }
}

/// Two powers of two whose product brings `largest` (> 0) into [0.5, 1); two factors, because
/// the single factor overflows for subnormal inputs. A zero `largest` (all vertices at the
/// origin, possible only after moving a light onto its shading point) gives (1, 1).
fn power_of_two_scale(largest: f64) -> (f64, f64) {
    if largest == 0.0 {
        return (1.0, 1.0);
    }
    let exponent = largest.log2().floor() as i32 + 1;
    (2f64.powi(-exponent / 2), 2f64.powi(-exponent - (-exponent / 2)))
}

/// Newell's normal: twice the vector area of the polygon (exact for planar simple polygons,
/// convex or not), taken about the first vertex to avoid cancellation far from the origin.
#[must_use]
pub fn newell_normal(vertices: &[DVec3]) -> DVec3 {
    let n = vertices.len();
    let o = vertices[0];
    (1..n.saturating_sub(1)).map(|i| (vertices[i] - o).cross(vertices[i + 1] - o)).sum::<DVec3>()
}

/// A unit normal of a plane the vertices span (the largest `(v_i - v_0) x (v_j - v_0)`), None
/// when they are collinear to rounding.
fn spanning_normal(vertices: &[DVec3], diameter: f64) -> Option<DVec3> {
    let o = vertices[0];
    let largest = (1..vertices.len())
        .flat_map(|i| (i + 1..vertices.len()).map(move |j| (vertices[i] - o).cross(vertices[j] - o)))
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?;
    (largest.length() > 1e-12 * diameter * diameter).then(|| largest.normalize())
}

/// The first pair of non-adjacent edges (edge `i` joins vertices `i` and `i + 1`) that cross
/// or touch, in the polygon's plane.
fn crossing_edges(vertices: &[DVec3], normal: DVec3) -> Option<(usize, usize)> {
    let u = normal.any_orthonormal_vector();
    let w = normal.cross(u);
    let n = vertices.len();
    let p: Vec<(f64, f64)> = vertices.iter().map(|v| (v.dot(u), v.dot(w))).collect();
    let orient = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    let on_segment = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        c.0 >= a.0.min(b.0) && c.0 <= a.0.max(b.0) && c.1 >= a.1.min(b.1) && c.1 <= a.1.max(b.1)
    };
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            let (a, b, c, d) = (p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]);
            let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
            let proper = (o1 > 0.0) != (o2 > 0.0)
                && (o3 > 0.0) != (o4 > 0.0)
                && o1 != 0.0
                && o2 != 0.0
                && o3 != 0.0
                && o4 != 0.0;
            let touching = (o1 == 0.0 && on_segment(a, b, c))
                || (o2 == 0.0 && on_segment(a, b, d))
                || (o3 == 0.0 && on_segment(c, d, a))
                || (o4 == 0.0 && on_segment(c, d, b));
            if proper || touching {
                return Some((i, j));
            }
        }
    }
    None
}

/// Which sides of a light emit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Sides {
    /// Emits toward its normal only (counter-clockwise winding seen from the lit side).
    #[default]
    One,
    /// Emits on both sides.
    Two,
}

/// The vector form factor `F = (1/2pi) sum_edges theta_ij normalize(p_i x p_j)` of a closed
/// contour, computed with the exact edge integral (Heitz et al. 2016, eq. 11; Arvo 1994).
///
/// For a contour wound clockwise as seen from the origin, `F` points toward the light and `F.z`
/// is the (unclipped) form factor. Vertices need not be unit length; zero vertices are skipped.
#[must_use]
pub fn vector_form_factor(points: &[DVec3]) -> DVec3 {
    let n = points.len();
    let mut sum = DVec3::ZERO;
    for i in 0..n {
        let a = points[i].normalize_or_zero();
        let b = points[(i + 1) % n].normalize_or_zero();
        sum += edge_integral_exact(a, b);
    }
    sum / TAU
}

/// The cosine-weighted solid angle `(1/pi) ∫ max(0, L.z) dL` of the light seen from the
/// origin: the diffuse form factor with the light clipped to the upper hemisphere.
///
/// One-sided lights seen from behind, and lights whose plane contains the origin, give 0.
#[must_use]
pub fn form_factor(polygon: &Polygon, sides: Sides) -> f64 {
    transformed_form_factor(polygon, sides, DMat3::IDENTITY, false)
}

/// The vector form factor of the image of the light under `m_inv`, unclipped, oriented toward
/// the light's emitting side as seen from the origin (so its `z` is the unclipped form factor of
/// a light wholly above the horizon); `None` for a one-sided light seen from behind or a light
/// whose plane contains the origin. The input of the sphere approximation
/// ([`crate::horizon`]).
#[must_use]
pub fn vector_form_factor_of(polygon: &Polygon, sides: Sides, m_inv: DMat3) -> Option<DVec3> {
    let orientation = emitting_orientation(polygon, sides)?;
    Some(orientation * vector_form_factor(image_under(polygon.vertices(), m_inv).points()))
}

/// The sign that orients the light's contour toward its emitting side as seen from the origin
/// (a light lit from its front is counter-clockwise there: -1), or `None` where it gives
/// nothing: a one-sided light seen from behind, a light whose plane contains the origin.
fn emitting_orientation(polygon: &Polygon, sides: Sides) -> Option<f64> {
    let side = polygon.scaled_origin_side();
    if side == 0.0 || (sides == Sides::One && side < 0.0) {
        return None;
    }
    Some(if side > 0.0 { -1.0 } else { 1.0 })
}

/// The points mapped by `m_inv`.
fn image_under(points: &[DVec3], m_inv: DMat3) -> Contour {
    let mut image = Contour::new();
    for p in points {
        image.push(m_inv * *p);
    }
    image
}

/// `(1/pi) ∫ max(0, w.z) dw` over the image of the light under the linear map `m_inv`
/// (which must have a positive determinant), the image clipped to the upper hemisphere: the
/// LTC integral of Heitz et al. 2016, eq. 10.
///
/// With `clip_horizon_first`, the light is first clipped to the true horizon z >= 0, so the
/// parts of an LTC lobe that leak below the surface never pick up light from below it, and a
/// light entirely below the horizon gives exactly 0.
#[must_use]
pub fn transformed_form_factor(polygon: &Polygon, sides: Sides, m_inv: DMat3, clip_horizon_first: bool) -> f64 {
    // Rounding can leave a tiny negative value for lights grazing the horizon.
    clipped_vector_form_factor(polygon, sides, m_inv, clip_horizon_first).map_or(0.0, |f| f.z.max(0.0))
}

/// The vector form factor of the image of the light under `m_inv` clipped to the upper
/// hemisphere, oriented toward the light's emitting side, whose `z` is
/// [`transformed_form_factor`] (up to its clamp at 0): `None` where that is 0 by construction
/// (a one-sided light seen from behind, a light whose plane contains the origin, nothing left
/// after clipping). Its direction is the light's solid-angle centroid in the LTC's space.
#[must_use]
pub fn clipped_vector_form_factor(
    polygon: &Polygon,
    sides: Sides,
    m_inv: DMat3,
    clip_horizon_first: bool,
) -> Option<DVec3> {
    let orientation = emitting_orientation(polygon, sides)?;
    let image = if clip_horizon_first {
        let mut horizon = Contour::new();
        clip_to_upper_hemisphere(polygon.vertices(), &mut horizon);
        image_under(horizon.points(), m_inv)
    } else {
        image_under(polygon.vertices(), m_inv)
    };
    if image.len() < 3 {
        return None;
    }
    let mut clipped = Contour::new();
    clip_to_upper_hemisphere(image.points(), &mut clipped);
    if clipped.len() < 3 {
        return None;
    }
    Some(orientation * vector_form_factor(clipped.points()))
}
