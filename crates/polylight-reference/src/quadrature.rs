//! Deterministic high-accuracy evaluation of the diffuse form factor by
//! adaptive Gauss–Legendre quadrature over the polygon's area.
//!
//! This deliberately does **not** use the contour (edge-integral) closed
//! form of Lambert (1760) / Baum et al. 1989 / Arvo 1994, which is what the
//! LTC code and its tests rely on; it is an independent check of it.
//!
//! Area form of the form factor of the clipped polygon `P+` (`z >= 0`):
//! `E = (1/pi) \int cos(theta) dw = \int_{P+} cos_s cos_l / (pi d^2) dA`,
//! `cos_s = p.z / d`, `cos_l = h / d` (`h` = distance to the plane), i.e.
//! the integrand is `h p.z / (pi |p|^4)`.

use crate::error::ReferenceError;
use crate::light::PreparedLight;
use crate::query::check_vertices;
use glam::DVec3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

/// Requested relative accuracy of [`diffuse_quadrature`], measured with the
/// (pessimistic) difference of a 10x10 and a 7x7 product rule.
pub const QUADRATURE_RELATIVE_TOLERANCE: f64 = 1e-11;

/// Maximum number of triangle subdivisions before giving up.
const MAX_SPLITS: usize = 50_000;

/// Gauss–Legendre nodes and weights on `[-1, 1]` (Abramowitz & Stegun
/// 25.4.29: nodes are the zeros of `P_n`, weights `2 / ((1 - x^2) P_n'(x)^2)`),
/// found by Newton's method on the three-term recurrence from the usual
/// asymptotic initial guesses `cos(pi (i + 3/4) / (n + 1/2))`. Exact for
/// polynomials of degree `2n - 1`; nodes ascending.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // Recurrence (k+1) P_{k+1} = (2k+1) z P_k - k P_{k-1}.
            let (mut p0, mut p1) = (1.0, z);
            for k in 1..n {
                let p2 = ((2 * k + 1) as f64 * z * p1 - k as f64 * p0) / (k + 1) as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pn1 = if n == 0 { 0.0 } else { p0 };
            // P_n'(z) = n (z P_n - P_{n-1}) / (z^2 - 1).
            dp = n as f64 * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// A product Gauss–Legendre rule on the unit triangle through the
/// collapsed-square (Duffy 1982) map `(s, t) -> A + s (B - A) + s t (C - B)`,
/// Jacobian `2 area s`. Stored as `(s, s t, weight)` on `[0, 1]^2`.
struct TriangleRule {
    nodes: Vec<(f64, f64, f64)>,
}

impl TriangleRule {
    fn new(n: usize) -> Self {
        let (x, w) = gauss_legendre(n);
        let mut nodes = Vec::with_capacity(n * n);
        for i in 0..n {
            let s = 0.5 * (x[i] + 1.0);
            for j in 0..n {
                let t = 0.5 * (x[j] + 1.0);
                // 0.25 from mapping both [-1, 1] to [0, 1].
                nodes.push((s, s * t, 0.25 * w[i] * w[j] * s));
            }
        }
        TriangleRule { nodes }
    }

    fn integrate(&self, tri: &[DVec3; 3], f: &impl Fn(DVec3) -> f64) -> f64 {
        let [a, b, c] = *tri;
        let (ab, bc) = (b - a, c - b);
        let jac = ab.cross(bc).length(); // = 2 area
        let mut sum = 0.0;
        for &(s, st, wt) in &self.nodes {
            sum += wt * f(a + ab * s + bc * st);
        }
        sum * jac
    }
}

struct Cell {
    tri: [DVec3; 3],
    value: f64,
    error: f64,
}

impl PartialEq for Cell {
    fn eq(&self, other: &Self) -> bool {
        self.error.total_cmp(&other.error) == Ordering::Equal
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cell {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// Neumaier's compensated sum.
fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    for v in values {
        let t = sum + v;
        if sum.abs() >= v.abs() {
            comp += (sum - t) + v;
        } else {
            comp += (v - t) + sum;
        }
        sum = t;
    }
    sum + comp
}

/// Globally adaptive quadrature of `f` over a set of triangles: the cell
/// with the largest error estimate `|Q_10x10 - Q_7x7|` is split into four
/// (midpoint subdivision) until the summed estimate is below
/// `rel_tol * |total|`.
fn adaptive_triangles(triangles: &[[DVec3; 3]], f: impl Fn(DVec3) -> f64, rel_tol: f64) -> Result<f64, ReferenceError> {
    let hi = TriangleRule::new(10);
    let lo = TriangleRule::new(7);
    let eval = |tri: [DVec3; 3]| {
        let value = hi.integrate(&tri, &f);
        let error = (value - lo.integrate(&tri, &f)).abs();
        Cell { tri, value, error }
    };
    let mut heap: BinaryHeap<Cell> = triangles.iter().map(|&t| eval(t)).collect();
    let mut splits = 0;
    loop {
        // Recompute the sums exactly each time (cheap next to the rule
        // evaluations for the cell counts reached here) to avoid drift.
        let total = compensated_sum(heap.iter().map(|c| c.value));
        let error: f64 = heap.iter().map(|c| c.error).sum();
        if error <= rel_tol * total.abs() || error == 0.0 {
            return Ok(total);
        }
        if splits >= MAX_SPLITS {
            return Err(ReferenceError::QuadratureNotConverged {
                estimate: total,
                error_bound: error,
                triangles: heap.len(),
            });
        }
        // Split the worst cells: all cells holding the top errors up to half
        // of the current excess, at least one.
        let mut budget = 0.5 * (error - rel_tol * total.abs());
        while budget > 0.0 {
            let Some(cell) = heap.pop() else { break };
            budget -= cell.error;
            let [a, b, c] = cell.tri;
            let (ab, bc, ca) = ((a + b) * 0.5, (b + c) * 0.5, (c + a) * 0.5);
            for t in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
                heap.push(eval(t));
            }
            splits += 1;
            if splits >= MAX_SPLITS {
                break;
            }
        }
    }
}

/// Diffuse form factor `(1/pi) \int cos(theta) dw` of the polygon clipped
/// to `z >= 0`, by adaptive Gauss–Legendre quadrature of the area-form
/// integrand `cos_s cos_l / (pi d^2)` over an ear-clipping triangulation of
/// the polygon, each triangle clipped in-plane to `z >= 0`.
///
/// Returns exactly `0.0` when the light cannot contribute (one-sided and
/// facing away, plane through the shading point, entirely below the
/// horizon, degenerate). Accuracy: relative error well below 1e-9 (the
/// stopping test bounds the error of the 7x7 rule by 1e-11; the 10x10 value
/// returned is more accurate still; measured ~1e-15 against closed forms).
/// The input itself limits accuracy to about `1e-16 * extent / h` when the
/// light's plane passes at distance `h` from the shading point while the
/// polygon has extent `extent` (rounding of the vertex coordinates).
pub fn diffuse_quadrature(vertices: &[DVec3], two_sided: bool) -> Result<f64, ReferenceError> {
    check_vertices(vertices)?;
    let Some(light) = PreparedLight::new(vertices, two_sided)? else {
        return Ok(0.0);
    };
    let h = light.height;
    let integrand = |p: DVec3| {
        let d2 = p.length_squared();
        h * p.z.max(0.0) / (PI * d2 * d2)
    };
    adaptive_triangles(&light.triangles, integrand, QUADRATURE_RELATIVE_TOLERANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        for n in [1usize, 2, 5, 7, 10, 16] {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 { 0.0 } else { 2.0 / (deg as f64 + 1.0) };
                assert!((q - exact).abs() < 1e-14, "n {n} deg {deg}: {q} vs {exact}");
            }
        }
    }

    #[test]
    fn triangle_rule_integrates_monomials() {
        let tri = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0)];
        let rule = TriangleRule::new(7);
        // \int_T x^2 y dA = 2! 1! / 5! = 1/60 on the unit right triangle.
        let q = rule.integrate(&tri, &|p: DVec3| p.x * p.x * p.y);
        assert!((q - 1.0 / 60.0).abs() < 1e-15, "{q}");
        let area = rule.integrate(&tri, &|_| 1.0);
        assert!((area - 0.5).abs() < 1e-15, "{area}");
    }
}
