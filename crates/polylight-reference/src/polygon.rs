//! Planar simple polygons in 3D: plane, in-plane coordinates, area,
//! ray intersection (non-convex aware), ear-clipping triangulation and
//! clipping against the horizon `z >= 0`.

use crate::error::ReferenceError;
use glam::{DVec2, DVec3};

/// Relative tolerance for planarity, as a fraction of the polygon's extent (largest distance
/// from its centroid). The shading code allows 1e-4 of the diameter; since the extent is at
/// least half the diameter, 2e-4 of the extent accepts every polygon the shading code accepts
/// (the small deviation is projected onto the plane).
pub(crate) const PLANARITY_TOLERANCE: f64 = 2e-4;

/// Newell's normal of a polygon (Newell's method; Sutherland, Sproull,
/// Schumacker 1974; Tampieri, "Newell's Method for Computing the Plane
/// Equation of a Polygon", Graphics Gems III, 1992): `sum_i (p_i - c) x
/// (p_{i+1} - c)`. Its length is twice the polygon's area and it points to
/// the side from which the winding is counter-clockwise (right-hand rule).
/// Computed relative to `c` (any point; the vertex average is used) for
/// accuracy.
pub(crate) fn newell_normal(vertices: &[DVec3], c: DVec3) -> DVec3 {
    let n = vertices.len();
    let mut acc = DVec3::ZERO;
    for i in 0..n {
        let a = vertices[i] - c;
        let b = vertices[(i + 1) % n] - c;
        acc += a.cross(b);
    }
    acc
}

/// Twice the signed area of the 2D triangle `(a, b, c)` (positive when
/// counter-clockwise).
pub(crate) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Area of a 3D triangle.
pub(crate) fn triangle_area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    0.5 * (b - a).cross(c - a).length()
}

/// A validated planar simple polygon with its plane frame.
#[derive(Clone, Debug)]
pub(crate) struct PlanarPolygon {
    /// Vertices in 3D (consecutive duplicates removed, projected onto the
    /// plane), original winding.
    pub vertices: Vec<DVec3>,
    /// Unit Newell normal.
    pub normal: DVec3,
    /// Vertex average, a point of the plane.
    pub center: DVec3,
    /// `normal . center`: signed distance from the origin to the plane along
    /// `normal`. The origin is on the side `normal` points to iff it is < 0.
    pub offset: f64,
    /// In-plane orthonormal axes; `(u, w, normal)` is right-handed.
    pub u: DVec3,
    /// Second in-plane axis, `normal x u`.
    pub w: DVec3,
    /// Vertices in the `(u, w)` coordinates relative to `center`;
    /// counter-clockwise (positive signed area) because of the Newell normal.
    pub points: Vec<DVec2>,
    /// Polygon area (in-plane shoelace formula).
    pub area: f64,
}

impl PlanarPolygon {
    /// Builds the polygon. Returns `Ok(None)` for a degenerate polygon (zero
    /// area after removing repeated vertices: zero solid angle), an error for
    /// a non-planar (beyond [`PLANARITY_TOLERANCE`] of its extent) or
    /// self-intersecting one. Vertices within the tolerance are projected
    /// onto the plane through their average with the Newell normal.
    /// Vertices must be finite.
    pub(crate) fn new(vertices: &[DVec3]) -> Result<Option<Self>, ReferenceError> {
        // Remove consecutive duplicates (including the closing pair).
        let mut verts: Vec<DVec3> = Vec::with_capacity(vertices.len());
        for &v in vertices {
            if verts.last() != Some(&v) {
                verts.push(v);
            }
        }
        while verts.len() > 1 && verts.first() == verts.last() {
            verts.pop();
        }
        if verts.len() < 3 {
            return Ok(None);
        }
        let center = verts.iter().copied().sum::<DVec3>() / verts.len() as f64;
        let newell = newell_normal(&verts, center);
        let extent = verts.iter().map(|&v| (v - center).length()).fold(0.0, f64::max);
        let nlen = newell.length();
        // Area below ~1e-14 of extent^2 is numerically indistinguishable from 0.
        if nlen.is_nan() || nlen <= 1e-14 * extent * extent {
            return Ok(None);
        }
        let normal = newell / nlen;

        // Planarity.
        let tolerance = PLANARITY_TOLERANCE * extent;
        let (index, distance) = verts
            .iter()
            .enumerate()
            .map(|(i, &v)| (i, normal.dot(v - center).abs()))
            .fold((0, 0.0), |best, cur| if cur.1 > best.1 { cur } else { best });
        if distance > tolerance {
            return Err(ReferenceError::NonPlanar { index, distance, tolerance });
        }

        // Project onto the plane (moves vertices by at most `tolerance`) so
        // that sampling, intersection and quadrature see one exact plane.
        for v in &mut verts {
            *v -= normal * normal.dot(*v - center);
        }

        let u = normal.any_orthonormal_vector();
        let w = normal.cross(u);
        let points: Vec<DVec2> = verts
            .iter()
            .map(|&v| {
                let d = v - center;
                DVec2::new(d.dot(u), d.dot(w))
            })
            .collect();
        let signed = signed_area_2d(&points);
        if signed.is_nan() || signed <= 0.0 {
            // Cannot happen for a Newell normal of a planar polygon, except
            // through rounding on degenerate input.
            return Ok(None);
        }
        check_simple(&points)?;
        Ok(Some(PlanarPolygon {
            offset: normal.dot(center),
            vertices: verts,
            normal,
            center,
            u,
            w,
            points,
            area: signed,
        }))
    }

    /// In-plane coordinates of a 3D point (assumed on the plane).
    pub(crate) fn to_plane(&self, p: DVec3) -> DVec2 {
        let d = p - self.center;
        DVec2::new(d.dot(self.u), d.dot(self.w))
    }

    /// Crossing-number (even-odd) point-in-polygon test in the plane
    /// (Shimrat 1962, Algorithm 112; Haines, "Point in Polygon Strategies",
    /// Graphics Gems IV, 1994). Exact for simple polygons, convex or not.
    pub(crate) fn contains(&self, q: DVec2) -> bool {
        let pts = &self.points;
        let n = pts.len();
        let mut inside = false;
        let mut j = n - 1;
        for i in 0..n {
            let (pi, pj) = (pts[i], pts[j]);
            if (pi.y > q.y) != (pj.y > q.y) {
                let x = pj.x + (q.y - pj.y) * (pi.x - pj.x) / (pi.y - pj.y);
                if q.x < x {
                    inside = !inside;
                }
            }
            j = i;
        }
        inside
    }

    /// Intersects the ray `t * dir`, `t > 0`, from the origin with the
    /// polygon. Returns the ray parameter `t` (the distance for unit `dir`).
    pub(crate) fn intersect(&self, dir: DVec3) -> Option<f64> {
        let denom = self.normal.dot(dir);
        if denom == 0.0 {
            return None;
        }
        let t = self.offset / denom;
        if !t.is_finite() || t <= 0.0 {
            return None;
        }
        if self.contains(self.to_plane(t * dir)) { Some(t) } else { None }
    }

    /// Ear-clipping triangulation (Meisters 1975, "Polygons have ears";
    /// O(n^3), fine for the small polygons used here). Returns triangles as
    /// vertex-index triples, counter-clockwise in the plane. Their areas sum
    /// to the polygon's area.
    pub(crate) fn triangulate(&self) -> Result<Vec<[usize; 3]>, ReferenceError> {
        ear_clip(&self.points)
    }
}

/// Signed area (shoelace formula) of a 2D polygon; positive when
/// counter-clockwise.
pub(crate) fn signed_area_2d(points: &[DVec2]) -> f64 {
    let n = points.len();
    let mut acc = 0.0;
    for i in 0..n {
        acc += points[i].perp_dot(points[(i + 1) % n]);
    }
    0.5 * acc
}

/// Rejects polygons with two properly crossing non-adjacent edges.
fn check_simple(points: &[DVec2]) -> Result<(), ReferenceError> {
    let n = points.len();
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        for j in (i + 2)..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the wrap-around
            }
            let (c, d) = (points[j], points[(j + 1) % n]);
            let d1 = orient(a, b, c);
            let d2 = orient(a, b, d);
            let d3 = orient(c, d, a);
            let d4 = orient(c, d, b);
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return Err(ReferenceError::SelfIntersecting { first: i, second: j });
            }
        }
    }
    Ok(())
}

/// Ear clipping of a counter-clockwise simple 2D polygon.
fn ear_clip(points: &[DVec2]) -> Result<Vec<[usize; 3]>, ReferenceError> {
    let scale = points.iter().map(|p| p.x.abs().max(p.y.abs())).fold(0.0, f64::max);
    // Corners with |orient| below this are treated as collinear.
    let flat = 1e-14 * scale * scale;
    let mut idx: Vec<usize> = (0..points.len()).collect();
    let mut tris = Vec::with_capacity(points.len().saturating_sub(2));
    while idx.len() > 3 {
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ip, ic, inx) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (points[ip], points[ic], points[inx]);
            let o = orient(a, b, c);
            if o <= flat {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                if j == ip || j == ic || j == inx {
                    return false;
                }
                let q = points[j];
                if q == a || q == b || q == c {
                    return false;
                }
                orient(a, b, q) >= 0.0 && orient(b, c, q) >= 0.0 && orient(c, a, q) >= 0.0
            });
            if !blocked {
                tris.push([ip, ic, inx]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // No proper ear: drop a (numerically) collinear corner, which
            // removes only a zero-area sliver.
            let k = (0..m).find(|&k| {
                let (ip, ic, inx) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
                orient(points[ip], points[ic], points[inx]).abs() <= flat
            });
            match k {
                Some(k) => {
                    idx.remove(k);
                }
                None => return Err(ReferenceError::TriangulationFailed { remaining: m }),
            }
        }
    }
    if idx.len() == 3 && orient(points[idx[0]], points[idx[1]], points[idx[2]]) > 0.0 {
        tris.push([idx[0], idx[1], idx[2]]);
    }
    Ok(tris)
}

/// Clips a 3D triangle against the half-space `z >= 0` (Sutherland–Hodgman,
/// 1974, one plane) and fan-triangulates the convex result: 0, 1 or 2
/// triangles. Points created on the clip line get `z = 0` exactly.
pub(crate) fn clip_triangle_above_horizon(tri: [DVec3; 3]) -> Vec<[DVec3; 3]> {
    let mut out: Vec<DVec3> = Vec::with_capacity(4);
    for i in 0..3 {
        let a = tri[i];
        let b = tri[(i + 1) % 3];
        let a_in = a.z >= 0.0;
        let b_in = b.z >= 0.0;
        if a_in {
            out.push(a);
        }
        if a_in != b_in {
            let s = a.z / (a.z - b.z);
            let mut p = a + (b - a) * s;
            p.z = 0.0;
            out.push(p);
        }
    }
    let mut tris = Vec::with_capacity(2);
    for k in 1..out.len().saturating_sub(1) {
        let t = [out[0], out[k], out[k + 1]];
        if triangle_area(t[0], t[1], t[2]) > 0.0 {
            tris.push(t);
        }
    }
    tris
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Vec<DVec3> {
        // L-shaped hexagon in the plane z = 1, counter-clockwise seen from +z.
        [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]
            .iter()
            .map(|&(x, y)| DVec3::new(x, y, 1.0))
            .collect()
    }

    #[test]
    fn newell_area_and_orientation() {
        let poly = PlanarPolygon::new(&l_shape()).unwrap().unwrap();
        assert!((poly.area - 3.0).abs() < 1e-14, "area {}", poly.area);
        assert!((poly.normal - DVec3::Z).length() < 1e-14, "normal {}", poly.normal);
        assert!((poly.offset - 1.0).abs() < 1e-14);
    }

    #[test]
    fn ear_clipping_covers_the_l_shape() {
        let poly = PlanarPolygon::new(&l_shape()).unwrap().unwrap();
        let tris = poly.triangulate().unwrap();
        assert_eq!(tris.len(), 4);
        let sum: f64 = tris.iter().map(|t| 0.5 * orient(poly.points[t[0]], poly.points[t[1]], poly.points[t[2]])).sum();
        assert!((sum - poly.area).abs() < 1e-13, "{sum} vs {}", poly.area);
        // Every triangle centroid lies inside the polygon.
        for t in &tris {
            let c = (poly.points[t[0]] + poly.points[t[1]] + poly.points[t[2]]) / 3.0;
            assert!(poly.contains(c), "centroid {c} outside");
        }
    }

    #[test]
    fn intersection_respects_the_notch() {
        let poly = PlanarPolygon::new(&l_shape()).unwrap().unwrap();
        assert!(poly.intersect(DVec3::new(0.5, 0.5, 1.0).normalize()).is_some());
        assert!(poly.intersect(DVec3::new(1.5, 0.5, 1.0).normalize()).is_some());
        assert!(poly.intersect(DVec3::new(0.5, 1.5, 1.0).normalize()).is_some());
        // The notch (x > 1, y > 1) is outside.
        assert!(poly.intersect(DVec3::new(1.5, 1.5, 1.0).normalize()).is_none());
        // Pointing away from the plane.
        assert!(poly.intersect(DVec3::new(0.5, 0.5, -1.0).normalize()).is_none());
        let t = poly.intersect(DVec3::new(0.5, 0.5, 1.0).normalize()).unwrap();
        assert!((t - 1.5f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn rejects_bow_tie_and_non_planar() {
        let bow = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        // This symmetric bow tie has a zero Newell normal (degenerate); an
        // asymmetric one has a normal and must be rejected as non-simple.
        let mut bow2 = bow;
        bow2[1] = DVec3::new(2.0, 2.0, 1.0);
        bow2[2] = DVec3::new(2.0, 0.0, 1.0);
        assert!(matches!(PlanarPolygon::new(&bow2), Err(ReferenceError::SelfIntersecting { .. })));
        assert!(PlanarPolygon::new(&bow).unwrap().is_none());
        let warped = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.1),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        assert!(matches!(PlanarPolygon::new(&warped), Err(ReferenceError::NonPlanar { index: 2, .. })));
    }

    #[test]
    fn horizon_clipping() {
        let tri = [DVec3::new(0.0, 0.0, -1.0), DVec3::new(2.0, 0.0, 1.0), DVec3::new(0.0, 2.0, 1.0)];
        let parts = clip_triangle_above_horizon(tri);
        let area: f64 = parts.iter().map(|t| triangle_area(t[0], t[1], t[2])).sum();
        let full = triangle_area(tri[0], tri[1], tri[2]);
        // The part with z >= 0 is the triangle minus the corner similar
        // triangle scaled by 1/2 (area 1/4).
        assert!((area - 0.75 * full).abs() < 1e-14, "{area} vs {}", 0.75 * full);
        assert!(parts.iter().flatten().all(|p| p.z >= 0.0));
        let below = [DVec3::new(0.0, 0.0, -1.0), DVec3::new(1.0, 0.0, -1.0), DVec3::new(0.0, 1.0, 0.0)];
        assert!(clip_triangle_above_horizon(below).is_empty());
    }
}
