//! Exact clipping of a closed contour to the upper half-space z >= 0.

use super::Contour;
use glam::DVec3;

/// Clips the closed contour `points` to `z >= 0` (Sutherland and Hodgman, "Reentrant Polygon
/// Clipping", CACM 1974), writing the result to `out`.
///
/// Exact for non-convex polygons too, as far as the contour integral is concerned: when several
/// pieces remain, the connecting segments all lie on the line where the polygon's plane meets
/// z = 0, and as a 1-chain on that line they equal the true boundary (a line carries no cycles),
/// so extra back-and-forth segments cancel in the edge sum.
pub fn clip_to_upper_hemisphere(points: &[DVec3], out: &mut Contour) {
    out.clear();
    let n = points.len();
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        let a_in = a.z >= 0.0;
        let b_in = b.z >= 0.0;
        if a_in {
            out.push(a);
        }
        if a_in != b_in {
            // The crossing point, computed from the lower-index side for symmetry-free rounding.
            let t = a.z / (a.z - b.z);
            let mut p = a + (b - a) * t;
            p.z = 0.0;
            out.push(p);
        }
    }
}
