//! Shared helpers for the integration tests: scene fixtures, statistics
//! (regularized incomplete gamma / chi-square tail) and deterministic 1D
//! adaptive quadrature. Self-contained: nothing from the core crate.

#![allow(dead_code)]

use glam::DVec3;
use polylight_reference::Estimate;
use std::f64::consts::PI;

/// View direction in the xz-plane at `deg` degrees from the normal.
pub fn view_deg(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, t.cos())
}

/// Newell normal (test-local, independent of the crate).
pub fn newell(vertices: &[DVec3]) -> DVec3 {
    let n = vertices.len();
    (0..n).fold(DVec3::ZERO, |acc, i| acc + vertices[i].cross(vertices[(i + 1) % n]))
}

/// Reorders the vertices so the one-sided light faces the origin.
pub fn facing_origin(mut vertices: Vec<DVec3>) -> Vec<DVec3> {
    if newell(&vertices).dot(vertices[0]) > 0.0 {
        vertices.reverse();
    }
    vertices
}

/// Axis-aligned square of half size `h` in the plane `z = height`, facing down.
pub fn square_overhead(half: f64, height: f64) -> Vec<DVec3> {
    facing_origin(vec![
        DVec3::new(-half, -half, height),
        DVec3::new(half, -half, height),
        DVec3::new(half, half, height),
        DVec3::new(-half, half, height),
    ])
}

/// A square of half size `half` centred at `dist * dir`, facing the origin.
pub fn square_towards(dir: DVec3, dist: f64, half: f64) -> Vec<DVec3> {
    let n = dir.normalize();
    let u = n.any_orthonormal_vector();
    let w = n.cross(u);
    let c = n * dist;
    facing_origin(vec![c + half * (-u - w), c + half * (u - w), c + half * (u + w), c + half * (-u + w)])
}

/// Rotation about the x axis.
pub fn rot_x(p: DVec3, deg: f64) -> DVec3 {
    let (s, c) = deg.to_radians().sin_cos();
    DVec3::new(p.x, c * p.y - s * p.z, s * p.y + c * p.z)
}

/// Rotation about the y axis.
pub fn rot_y(p: DVec3, deg: f64) -> DVec3 {
    let (s, c) = deg.to_radians().sin_cos();
    DVec3::new(c * p.x + s * p.z, p.y, -s * p.x + c * p.z)
}

/// A named light fixture.
pub struct Light {
    pub name: &'static str,
    pub vertices: Vec<DVec3>,
}

/// Tilted triangle, above the horizon.
pub fn tilted_triangle() -> Vec<DVec3> {
    facing_origin(vec![DVec3::new(-1.0, 0.5, 1.0), DVec3::new(1.5, -0.5, 2.0), DVec3::new(0.2, 1.5, 0.6)])
}

/// Non-convex L-shaped hexagon (notch at +x +y), tilted and placed on the
/// -x side (where the highlight of views in +x falls).
pub fn l_hexagon() -> Vec<DVec3> {
    let base = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)];
    facing_origin(
        base.iter()
            .map(|&(x, y)| {
                let p = DVec3::new(x - 1.0, y - 1.0, 0.0);
                rot_y(rot_x(p, 25.0), -35.0) + DVec3::new(-1.2, 0.1, 1.6)
            })
            .collect(),
    )
}

/// Vertical quad in the plane x = -1.5 crossing the horizon.
pub fn partly_below() -> Vec<DVec3> {
    facing_origin(vec![
        DVec3::new(-1.5, -1.0, -0.7),
        DVec3::new(-1.5, 1.0, -0.7),
        DVec3::new(-1.5, 1.0, 1.2),
        DVec3::new(-1.5, -1.0, 1.2),
    ])
}

/// Tiny square (half size 0.03) at distance 1 in the mirror direction of `view`.
pub fn tiny_in_highlight(view: DVec3) -> Vec<DVec3> {
    let mirror = DVec3::new(-view.x, -view.y, view.z);
    square_towards(mirror, 1.0, 0.03)
}

/// Huge square (half size 20) at height 1.
pub fn huge() -> Vec<DVec3> {
    square_overhead(20.0, 1.0)
}

/// True when `a` and `b` agree within `k` combined standard errors.
pub fn agree(a: Estimate, b: Estimate, k: f64) -> bool {
    (a.mean - b.mean).abs() <= k * (a.stderr * a.stderr + b.stderr * b.stderr).sqrt()
}

/// `(a - b) / sqrt(sa^2 + sb^2)`.
pub fn z_score(a: Estimate, b: Estimate) -> f64 {
    (a.mean - b.mean) / (a.stderr * a.stderr + b.stderr * b.stderr).sqrt()
}

// ---------------------------------------------------------------------------
// Special functions.

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, n = 9; ~1e-15 relative).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula.
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized upper incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a)
/// (series for x < a + 1, Lentz continued fraction otherwise; Numerical
/// Recipes 3rd ed., Sec. 6.2).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0 && x >= 0.0, "gamma_q({a}, {x})");
    if x == 0.0 {
        return 1.0;
    }
    let prefactor = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let mut ap = a;
        let mut del = 1.0 / a;
        let mut sum = del;
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * prefactor
    } else {
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        prefactor * h
    }
}

/// Upper tail P[X > x] of the chi-square distribution with `dof` degrees
/// of freedom.
pub fn chi2_sf(x: f64, dof: f64) -> f64 {
    gamma_q(0.5 * dof, 0.5 * x)
}

/// Pearson chi-square test with pooling of cells whose expected count is
/// below 5. Returns `(statistic, degrees of freedom, p-value)`, or an error
/// message if a sample fell into a cell of zero expectation.
pub fn chi2_test(observed: &[f64], expected: &[f64]) -> Result<(f64, usize, f64), String> {
    const MIN_EXPECTED: f64 = 5.0;
    let mut cells: Vec<(f64, f64)> = Vec::new();
    let (mut pool_o, mut pool_e) = (0.0, 0.0);
    for (i, (&o, &e)) in observed.iter().zip(expected).enumerate() {
        if e <= 1e-12 && o > 0.0 {
            return Err(format!("cell {i}: {o} samples where the pdf integrates to {e}"));
        }
        if e < MIN_EXPECTED {
            pool_o += o;
            pool_e += e;
        } else {
            cells.push((o, e));
        }
    }
    if pool_e >= MIN_EXPECTED {
        cells.push((pool_o, pool_e));
    } else if pool_e > 0.0 || pool_o > 0.0 {
        // Merge the too-small pool into the smallest regular cell.
        let k = (0..cells.len())
            .min_by(|&i, &j| cells[i].1.total_cmp(&cells[j].1))
            .ok_or("no cell with enough expectation")?;
        cells[k].0 += pool_o;
        cells[k].1 += pool_e;
    }
    if cells.len() < 2 {
        return Err("fewer than two cells after pooling".into());
    }
    let stat: f64 = cells.iter().map(|&(o, e)| (o - e) * (o - e) / e).sum();
    let dof = cells.len() - 1;
    Ok((stat, dof, chi2_sf(stat, dof as f64)))
}

// ---------------------------------------------------------------------------
// Deterministic adaptive quadrature (1D, nested for 2D).

struct Rules {
    hi: (Vec<f64>, Vec<f64>),
    lo: (Vec<f64>, Vec<f64>),
}

fn rules() -> Rules {
    Rules {
        hi: polylight_reference::quadrature::gauss_legendre(15),
        lo: polylight_reference::quadrature::gauss_legendre(8),
    }
}

fn gl(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64, rule: &(Vec<f64>, Vec<f64>)) -> f64 {
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    let mut s = 0.0;
    for (x, w) in rule.0.iter().zip(&rule.1) {
        s += w * f(m + r * x);
    }
    s * r
}

/// Globally adaptive Gauss–Legendre quadrature of `f` over `[a, b]`: the
/// interval with the largest error estimate `|Q_15 - Q_8|` is bisected
/// until the summed estimate is below `rel_tol * |total|` (or 4000
/// intervals). Optional break points (kinks, jumps, peaks) start the
/// partition.
pub fn integrate(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, rel_tol: f64, breaks: &[f64]) -> f64 {
    let r = rules();
    let mut pts = vec![a];
    pts.extend(breaks.iter().copied().filter(|&x| x > a && x < b));
    pts.push(b);
    pts.sort_by(f64::total_cmp);
    pts.dedup();
    // (a, b, value, error)
    let mut cells: Vec<(f64, f64, f64, f64)> = pts
        .windows(2)
        .map(|w| {
            let hi = gl(&mut f, w[0], w[1], &r.hi);
            let lo = gl(&mut f, w[0], w[1], &r.lo);
            (w[0], w[1], hi, (hi - lo).abs())
        })
        .collect();
    loop {
        let total: f64 = cells.iter().map(|c| c.2).sum();
        let err: f64 = cells.iter().map(|c| c.3).sum();
        if err <= rel_tol * total.abs() || cells.len() >= 4000 {
            return total;
        }
        let k = (0..cells.len()).max_by(|&i, &j| cells[i].3.total_cmp(&cells[j].3)).unwrap();
        let (x0, x1, _, _) = cells.swap_remove(k);
        let xm = 0.5 * (x0 + x1);
        for (u, v) in [(x0, xm), (xm, x1)] {
            let hi = gl(&mut f, u, v, &r.hi);
            let lo = gl(&mut f, u, v, &r.lo);
            cells.push((u, v, hi, (hi - lo).abs()));
        }
    }
}
