//! Polygons: the edge integral (exact and fast), the vector form factor, the clipped form
//! factor against the analytic rectangle formula and against area quadrature for every
//! horizon-clipping sign pattern of a quad and a pentagon and for non-convex lights, sidedness,
//! the exact zeros, validation errors and the contour capacity.

mod common;

use common::form_factor_by_area;
use glam::{DMat3, DVec3};
use polylight::polygon::{
    CONTOUR_CAPACITY, Contour, MAX_VERTICES, PLANARITY_TOLERANCE, clip_to_upper_hemisphere, edge_integral_exact,
    edge_integral_fast, form_factor, newell_normal, theta_over_sin_fast, transformed_form_factor, vector_form_factor,
};
use polylight::{Ltc, Polygon, PolygonError, Sides};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{PI, TAU};

fn polygon(vertices: &[DVec3]) -> Polygon {
    Polygon::new(vertices).unwrap_or_else(|e| panic!("invalid test polygon {vertices:?}: {e}"))
}

fn reversed(vertices: &[DVec3]) -> Vec<DVec3> {
    vertices.iter().rev().copied().collect()
}

// ------------------------------------------------------------------------------------------
// Edge integrals
// ------------------------------------------------------------------------------------------

/// The edge angles of the sweep: log-spaced from 1e-6 toward 0 and toward pi, linear between.
fn edge_angles() -> Vec<f64> {
    let mut angles = Vec::new();
    for k in 0..=300 {
        let d = 10f64.powf(-6.0 + 6.0 * f64::from(k) / 300.0); // 1e-6 ..= 1
        angles.push(d);
        angles.push(PI - d);
    }
    for k in 1..1000 {
        angles.push(1.0 + (PI - 2.0) * f64::from(k) / 1000.0);
    }
    angles.sort_by(f64::total_cmp);
    angles
}

/// `edge_integral_fast` against `edge_integral_exact` over the whole range of edge angles.
/// With `a = x` and `b = (cos t, sin t, 0)` both are along z and their ratio is the fast
/// `theta / sin theta` over the exact one.
///
/// Measured (and asserted a little above, at 1.5e-6): outside the clamp the rational fit's
/// relative error peaks at 1.424e-6 as theta -> 0 (its value at cos = 1 is
/// 1.3654346 / 8.5792664 = (1 + 1.424e-6) / (2 pi)); elsewhere it stays below 5e-7. This is
/// the approximation's inherent error (Hill and Heitz's cubic-over-quadratic fit in |cos|,
/// meant for f32 shaders). Within 3.2e-4 rad of antipodal vertices (`1 - cos^2 < 1e-7`) the
/// shader's clamp of `sin^2` at 1e-7 takes over: the fast integral tends to
/// `|a x b| pi / sqrt(1e-7)`, i.e. to 0 instead of pi, a relative error approaching -100%
/// (measured 0.997 at pi - 1e-6): an edge passing that close to the shading point.
#[test]
fn fast_edge_integral_error_over_all_angles() {
    let (mut worst_fit, mut worst_fit_at) = (0.0f64, 0.0);
    let mut worst_clamped: f64 = 0.0;
    for t in edge_angles() {
        let (a, b) = (DVec3::X, DVec3::new(t.cos(), t.sin(), 0.0));
        let (exact, fast) = (edge_integral_exact(a, b), edge_integral_fast(a, b));
        assert!(exact.x == 0.0 && exact.y == 0.0 && fast.x == 0.0 && fast.y == 0.0, "off-axis edge vector at {t}");
        let rel = fast.z / exact.z - 1.0;
        let x = a.dot(b);
        if x > 0.0 || 1.0 - x * x >= 1e-7 {
            if rel.abs() > worst_fit {
                (worst_fit, worst_fit_at) = (rel.abs(), t);
            }
        } else {
            worst_clamped = worst_clamped.max(rel.abs());
            // The documented clamp: theta/sin is replaced by 2 pi (0.5 / sqrt(1e-7) - v).
            let want = TAU * theta_over_sin_fast(x) * b.y;
            assert!((fast.z - want).abs() <= 1e-15 * want.abs(), "clamped value at {t}: {} vs {want}", fast.z);
            assert!(
                fast.z.is_finite() && fast.z > 0.0 && fast.z <= exact.z,
                "clamped edge at {t}: fast {} exact {}",
                fast.z,
                exact.z
            );
        }
    }
    println!(
        "fast edge integral: worst relative error {worst_fit:.4e} at theta = {worst_fit_at:.1e}; within the clamp {worst_clamped:.3}"
    );
    assert!(
        worst_fit <= 1.5e-6,
        "fast edge integral: relative error {worst_fit:e} at theta {worst_fit_at} exceeds 1.5e-6"
    );
    assert!(worst_clamped > 0.99, "the clamp region should reach antipodal edges: worst {worst_clamped}");
    // Exactly opposite and exactly equal vertices give 0 in both.
    for (a, b) in [(DVec3::X, -DVec3::X), (DVec3::Y, DVec3::Y)] {
        assert_eq!(edge_integral_exact(a, b), DVec3::ZERO, "exact({a}, {b})");
        assert_eq!(edge_integral_fast(a, b), DVec3::ZERO, "fast({a}, {b})");
    }
}

/// `atan t` for `t <= 1e-3` by its series (independent of `atan2`): 5 terms, truncation
/// below t^11 / 11 < 1e-33.
fn atan_series(t: f64) -> f64 {
    assert!(t <= 1e-3);
    let t2 = t * t;
    t * (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 / 9.0))))
}

/// Nearly parallel and nearly opposite vertices, where `acos(a.b)` would lose every digit.
/// The inputs are small-integer vectors `a = (1, 2, 2)`, `b = +-a + 2^-k d` with
/// `d = (2, -1, 0)` orthogonal to `a`, so `a x b = 2^-k (2, 4, -5)` and `a.b = +-9` are exact
/// in f64 and the true edge integral is known in closed form: direction `(2, 4, -5) / sqrt 45`,
/// angle `atan(2^-k sqrt(5) / 3)` (or pi minus it), here from its series. The edge integral
/// only depends on `a` and `b` through `atan2(|a x b|, a.b)` and `(a x b) / |a x b|`, which are
/// invariant to their lengths, so non-unit inputs are legitimate. Tolerance: 4 ulps.
#[test]
fn exact_edge_integral_is_accurate_for_nearly_parallel_and_opposite_vertices() {
    let a = DVec3::new(1.0, 2.0, 2.0);
    let d = DVec3::new(2.0, -1.0, 0.0);
    let dir = DVec3::new(2.0, 4.0, -5.0) / 45f64.sqrt();
    // Up to k = 50 every coordinate of b, and the products in a x b and a.b, stay exact.
    for k in 10..=50 {
        let e = 2f64.powi(-k);
        let t = e * 5f64.sqrt() / 3.0;
        for (name, b, theta) in [("parallel", a + e * d, atan_series(t)), ("opposite", -a + e * d, PI - atan_series(t))]
        {
            let got = edge_integral_exact(a, b);
            let want = dir * theta;
            let err = (got - want).length() / want.length();
            assert!(
                err <= 4.0 * f64::EPSILON,
                "nearly {name}, offset 2^-{k}: {got:?} vs {want:?} (relative error {err:.1e})"
            );
        }
    }
}

/// Generic unit vectors at well-conditioned angles: `theta = acos(a.b)` is accurate there.
#[test]
fn exact_edge_integral_matches_acos_at_moderate_angles() {
    let mut rng = Pcg64::seed_from_u64(21);
    let mut unit = || {
        DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize()
    };
    for _ in 0..10_000 {
        let (a, b) = (unit(), unit());
        let c = a.dot(b);
        if c.abs() > 0.9 {
            continue;
        }
        let want = a.cross(b).normalize() * c.acos();
        let got = edge_integral_exact(a, b);
        assert!((got - want).length() <= 1e-14, "edge {a:?} -> {b:?}: {got:?} vs {want:?}");
    }
}

// ------------------------------------------------------------------------------------------
// Form factors
// ------------------------------------------------------------------------------------------

/// The form factor of a `x` by `y` rectangle parallel to the receiver at unit height with the
/// receiver below a corner (Howell's catalogue, C-11).
fn corner(x: f64, y: f64) -> f64 {
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / TAU
}

/// Form factor of the rectangle `[x0, x1] x [y0, y1]` at height `h`, by inclusion-exclusion of
/// the four corner rectangles (signed by quadrant).
fn rectangle(x0: f64, x1: f64, y0: f64, y1: f64, h: f64) -> f64 {
    let g = |x: f64, y: f64| x.signum() * y.signum() * corner(x.abs() / h, y.abs() / h);
    g(x1, y1) - g(x0, y1) - g(x1, y0) + g(x0, y0)
}

/// Vertices of the overhead rectangle, wound so that its normal is -z (toward the origin).
fn overhead(x0: f64, x1: f64, y0: f64, y1: f64, h: f64) -> [DVec3; 4] {
    [DVec3::new(x0, y0, h), DVec3::new(x0, y1, h), DVec3::new(x1, y1, h), DVec3::new(x1, y0, h)]
}

/// The corner formula by inclusion-exclusion is only a good reference where its four terms
/// do not cancel much, which holds for these rectangles (see
/// `small_distant_light_matches_area_quadrature` for one where they would).
#[test]
fn overhead_rectangles_match_the_corner_formula() {
    let cases = [
        (-1.0, 1.0, -1.0, 1.0, 1.0),
        (0.2, 1.7, 0.3, 0.9, 1.0),   // not over the receiver
        (-0.4, 2.5, -3.0, 0.1, 0.7), // straddles two quadrants each way
        (-50.0, 50.0, -50.0, 50.0, 1.0),
        (-1e4, 1e4, -1e4, 1e4, 1.0), // almost the whole hemisphere
        (1e-3, 2e-3, -1e-3, 1e-3, 2.0),
    ];
    for (x0, x1, y0, y1, h) in cases {
        let want = rectangle(x0, x1, y0, y1, h);
        let p = polygon(&overhead(x0, x1, y0, y1, h));
        assert!(p.normal().abs_diff_eq(-DVec3::Z, 1e-15), "winding: normal {}", p.normal());
        let one = form_factor(&p, Sides::One);
        let two = form_factor(&p, Sides::Two);
        let err = (one - want).abs() / want;
        println!("rectangle [{x0}, {x1}] x [{y0}, {y1}] at {h}: F = {want:.12e}, relative error {err:.1e}");
        assert!(
            err <= 1e-12,
            "rectangle [{x0}, {x1}] x [{y0}, {y1}] at {h}: form factor {one:.15e}, corner formula {want:.15e}"
        );
        assert_eq!(one, two, "facing light: one- and two-sided differ");
        // Seen from the origin this contour is counter-clockwise (the light faces the origin),
        // so its vector form factor points away from the light: F.z = -(form factor).
        let f = vector_form_factor(p.vertices());
        assert!((f.z + want).abs() <= 1e-12 * want, "vector form factor z = {}, want -{want}", f.z);
    }
}

/// A 0.1 x 0.05 light 8.6 away (form factor 2.8e-7). The corner formula's terms cancel by
/// six digits here, so the reference is the area quadrature (smooth integrand). Measured
/// relative error of the contour integral: 9.9e-12, asserted below 3e-11. That is inherent to
/// the contour form with normalised vertices: each edge's `a x b` of unit vectors 0.01 rad
/// apart carries an absolute error of about eps, i.e. eps / 0.01 relative, and the edge terms
/// (about 1e-3 each) cancel to the 1.8e-6 total.
#[test]
fn small_distant_light_matches_area_quadrature() {
    let (x0, x1, y0, y1, h) = (5.0, 5.1, -7.0, -6.95, 1.0);
    let v = overhead(x0, x1, y0, y1, h);
    let got = form_factor(&polygon(&v), Sides::One);
    let want = form_factor_by_area(&v, DVec3::new(5.05, -6.975, 1.0));
    let err = (got - want).abs() / want;
    println!("small distant light: F = {want:.6e}, relative error {err:.1e}");
    assert!(
        err <= 3e-11,
        "small distant light: form factor {got:.16e}, area quadrature {want:.16e} (relative error {err:.1e})"
    );
}

/// The vector form factor of a square centred on an arbitrary axis `d` at distance 1 points
/// along `d` (by symmetry), with length the on-axis form factor `4 corner(x, x)`. Wound
/// counter-clockwise about `d` (so clockwise as seen from the origin), it points toward it.
#[test]
fn vector_form_factor_of_a_centred_square_points_along_its_axis() {
    let mut rng = Pcg64::seed_from_u64(22);
    for _ in 0..200 {
        let d = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            .normalize();
        let x = rng.random_range(0.01..5.0);
        let e1 = d.any_orthonormal_vector();
        let e2 = d.cross(e1);
        let square = [d + x * (e1 + e2), d + x * (-e1 + e2), d + x * (-e1 - e2), d + x * (e1 - e2)];
        let f = vector_form_factor(&square);
        let want = 4.0 * corner(x, x);
        assert!((f.dot(d) - want).abs() <= 1e-13 * want, "axis {d:?}, half-size {x}: F.d = {}, want {want}", f.dot(d));
        assert!(f.cross(d).length() <= 1e-14, "axis {d:?}, half-size {x}: F = {f:?} is not along the axis");
    }
}

// ------------------------------------------------------------------------------------------
// Every clipping sign pattern
// ------------------------------------------------------------------------------------------

/// A plane for the pattern search: a point, its unit normal (toward the origin) and an
/// in-plane basis `e1` (horizontal), `e2 = n x e1`, so that polygons listed counter-clockwise
/// in `(e1, e2)` have Newell normal `n`.
struct Plane {
    name: &'static str,
    origin: DVec3,
    n: DVec3,
    e1: DVec3,
    e2: DVec3,
}

impl Plane {
    fn new(name: &'static str, origin: DVec3, n: DVec3) -> Self {
        let n = n.normalize();
        let e1 = n.cross(DVec3::Z).normalize();
        let e2 = n.cross(e1);
        assert!(n.dot(origin) < 0.0, "the test planes face the origin");
        Self { name, origin, n, e1, e2 }
    }
    fn at(&self, u: f64, v: f64) -> DVec3 {
        self.origin + u * self.e1 + v * self.e2
    }
}

/// A star-shaped polygon about `kernel` (vertices sorted by angle around it, angular gaps
/// below pi, so it is simple and every fan triangle is positively oriented).
struct Star {
    vertices: Vec<DVec3>,
    kernel: DVec3,
}

/// Deterministic random search for one star-shaped `n`-gon in `plane` per below-horizon
/// pattern (bit k set when vertex k has z < 0), every vertex at least 0.03 from z = 0.
fn patterns(plane: &Plane, n: usize, seed: u64) -> Vec<Star> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut found: Vec<Option<Star>> = (0..1 << n).map(|_| None).collect();
    // The horizon line of the plane is v = v_star.
    let v_star = -plane.origin.z / plane.e2.z;
    for _ in 0..1_000_000 {
        if found.iter().all(Option::is_some) {
            break;
        }
        let (cu, cv) = (rng.random_range(-0.6..0.6), v_star + rng.random_range(-1.0..1.0));
        let phase = rng.random_range(0.0..TAU);
        let vertices: Vec<DVec3> = (0..n)
            .map(|k| {
                let phi = phase + TAU * (k as f64 + rng.random_range(-0.35..0.35)) / n as f64;
                let r = rng.random_range(0.15..1.2);
                plane.at(cu + r * phi.cos(), cv + r * phi.sin())
            })
            .collect();
        if vertices.iter().any(|p| p.z.abs() < 0.03) {
            continue;
        }
        let bits = vertices.iter().enumerate().fold(0, |acc, (k, p)| acc | (usize::from(p.z < 0.0) << k));
        if found[bits].is_none() {
            found[bits] = Some(Star { vertices, kernel: plane.at(cu, cv) });
        }
    }
    found
        .into_iter()
        .enumerate()
        .map(|(bits, s)| s.unwrap_or_else(|| panic!("{}: no {n}-gon found for pattern {bits:0n$b}", plane.name)))
        .collect()
}

fn planes() -> [Plane; 2] {
    [
        Plane::new("tilted plane", DVec3::new(0.2, 1.5, 0.3), DVec3::new(-0.2, -1.0, 0.6)),
        Plane::new("vertical plane", DVec3::new(0.0, 1.2, 0.1), DVec3::new(0.0, -1.0, 0.0)),
    ]
}

/// For every subset of vertices below the horizon (2^4 quads and 2^5 pentagons, convex and
/// not, in a tilted and a vertical plane), the clipped form factor equals the area
/// quadrature of `cos_receiver cos_light / (pi d^2)` over the part above z = 0, to 1e-10
/// relative (the quadrature itself is good to about 1e-13). A light entirely below is exactly 0.
#[test]
fn every_clipping_sign_pattern_matches_area_quadrature() {
    let mut worst: f64 = 0.0;
    for plane in planes() {
        for n in [4, 5] {
            for (bits, star) in patterns(&plane, n, 40 + n as u64).into_iter().enumerate() {
                let p = polygon(&star.vertices);
                assert!(p.normal().abs_diff_eq(plane.n, 1e-12), "winding of the test polygon");
                let want = form_factor_by_area(&star.vertices, star.kernel);
                let what = format!("{}, {n}-gon, below-horizon pattern {bits:0n$b}", plane.name);
                let (one, two) = (form_factor(&p, Sides::One), form_factor(&p, Sides::Two));
                if bits == (1 << n) - 1 {
                    assert_eq!((one, two), (0.0, 0.0), "{what}: entirely below the horizon");
                    continue;
                }
                let err = (one - want).abs() / want;
                worst = worst.max(err);
                assert!(
                    err <= 1e-10,
                    "{what}: form factor {one:.15}, area quadrature {want:.15} (relative error {err:.1e})"
                );
                assert_eq!(one, two, "{what}: facing light, one- and two-sided differ");
                let back = polygon(&reversed(&star.vertices));
                assert_eq!(form_factor(&back, Sides::One), 0.0, "{what}: reversed one-sided light");
                // Reversal changes only the order of the edge sum and which end each crossing is
                // computed from: a few ulps of the edge terms (each at most 1/2).
                let back_two = form_factor(&back, Sides::Two);
                assert!((back_two - one).abs() <= 1e-15, "{what}: reversed two-sided {back_two:.17} vs {one:.17}");
            }
        }
    }
    println!("sign patterns: worst relative error against area quadrature {worst:.1e}");
}

/// Non-convex lights (an L and a five-pointed star) at several placements, including clipped
/// ones where the horizon cuts the polygon into several pieces.
#[test]
fn non_convex_lights_match_area_quadrature() {
    let l_shape = [(0.0, 0.0), (2.0, 0.0), (2.0, 0.8), (0.8, 0.8), (0.8, 2.0), (0.0, 2.0)];
    let l_kernel = (0.4, 0.4);
    let star: Vec<(f64, f64)> = (0..10)
        .map(|k| {
            let r = if k % 2 == 0 { 1.0 } else { 0.38 };
            let a = TAU * f64::from(k) / 10.0;
            (r * a.cos(), r * a.sin())
        })
        .collect();
    let mut worst: f64 = 0.0;
    for plane in planes() {
        let v_star = -plane.origin.z / plane.e2.z;
        for (shape_name, shape, kernel) in [("L", &l_shape[..], l_kernel), ("star", &star[..], (0.0, 0.0))] {
            // Placements: fully above, cut near the middle, mostly below, by offsets in v.
            for offset in [-1.6, -0.9, -0.5, -0.1, 0.3, 0.9, 1.5] {
                let at = |(u, v): (f64, f64)| plane.at(u - 0.5, v + v_star + offset);
                let vertices: Vec<DVec3> = shape.iter().copied().map(at).collect();
                let p = polygon(&vertices);
                let want = form_factor_by_area(&vertices, at(kernel));
                let got = form_factor(&p, Sides::One);
                let what = format!("{shape_name} in the {}, offset {offset}", plane.name);
                if vertices.iter().all(|q| q.z < 0.0) {
                    assert_eq!(got, 0.0, "{what}: below the horizon");
                    continue;
                }
                let err = (got - want).abs() / want;
                worst = worst.max(err);
                assert!(
                    err <= 1e-10,
                    "{what}: form factor {got:.15}, area quadrature {want:.15} (relative error {err:.1e})"
                );
                let back = form_factor(&polygon(&reversed(&vertices)), Sides::Two);
                assert!((back - got).abs() <= 2e-15, "{what}: reversed two-sided {back:.17} vs {got:.17}");
            }
        }
    }
    println!("non-convex lights: worst relative error against area quadrature {worst:.1e}");
}

#[test]
fn sidedness() {
    let front = overhead(-0.7, 0.9, -0.4, 1.1, 1.3);
    let (p, q) = (polygon(&front), polygon(&reversed(&front)));
    let facing = form_factor(&p, Sides::Two);
    assert!(facing > 0.1, "facing light: {facing}");
    assert_eq!(form_factor(&p, Sides::One), facing, "facing light: one-sided must equal two-sided");
    assert_eq!(form_factor(&q, Sides::One), 0.0, "reversed winding, one-sided: seen from behind");
    let back = form_factor(&q, Sides::Two);
    assert!((back - facing).abs() <= 1e-15, "reversed winding, two-sided: {back:.17} vs {facing:.17}");
    // The same through the LTC path, with a non-trivial matrix.
    let ltc =
        Ltc::from_m(DMat3::from_cols(DVec3::new(0.5, 0.0, 0.1), DVec3::Y, DVec3::new(0.3, 0.0, 1.0))).expect("ok");
    let i = ltc.integrate(&p, Sides::One);
    assert!(i > 0.0, "LTC integral of a facing light: {i}");
    assert_eq!(ltc.integrate(&q, Sides::One), 0.0);
    assert_eq!(ltc.integrate_above_horizon(&q, Sides::One), 0.0);
    let i_back = ltc.integrate(&q, Sides::Two);
    assert!((i_back - i).abs() <= 1e-15, "LTC, reversed two-sided: {i_back:.17} vs {i:.17}");
}

/// `origin_side` is documented as the signed distance of the shading point from the light's
/// plane, positive on the emitting side, for any scale of the input.
#[test]
fn origin_side_is_the_signed_distance() {
    for (h, scale) in [(1.3, 1.0), (0.3, 1.0), (2.0, 1.0), (1.3, 1e-3), (1.3, 1e6)] {
        let front = overhead(-0.7 * scale, 0.9 * scale, -0.4 * scale, 1.1 * scale, h * scale);
        let (p, q) = (polygon(&front), polygon(&reversed(&front)));
        let d = h * scale;
        assert!(
            (p.origin_side() - d).abs() <= 1e-15 * d,
            "light at height {d}: origin_side {}, want {d}",
            p.origin_side()
        );
        assert!(
            (q.origin_side() + d).abs() <= 1e-15 * d,
            "reversed light at height {d}: origin_side {}, want -{d}",
            q.origin_side()
        );
    }
}

#[test]
fn lights_below_the_horizon_give_exactly_zero() {
    let below = [
        vec![
            DVec3::new(-1.0, -1.0, -0.5),
            DVec3::new(1.0, -1.0, -0.5),
            DVec3::new(1.0, 1.0, -0.5),
            DVec3::new(-1.0, 1.0, -0.5),
        ],
        // Tilted, one vertex touching the horizon.
        vec![DVec3::new(0.0, 2.0, 0.0), DVec3::new(1.0, 2.0, -1.0), DVec3::new(-1.0, 2.0, -1.0)],
        // An edge lying on the horizon.
        vec![
            DVec3::new(-1.0, 2.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(-1.0, 1.0, -1.0),
        ],
    ];
    let ltc = Ltc::from_m(DMat3::from_cols(DVec3::X, DVec3::Y, DVec3::new(3.0, 0.0, 0.2))).expect("ok");
    for v in below {
        for w in [v.clone(), reversed(&v)] {
            let p = polygon(&w);
            for sides in [Sides::One, Sides::Two] {
                assert_eq!(form_factor(&p, sides), 0.0, "{w:?} {sides:?}: form factor");
                assert_eq!(ltc.integrate_above_horizon(&p, sides), 0.0, "{w:?} {sides:?}: LTC clipped to the horizon");
            }
        }
    }
}

/// A light whose plane contains the shading point gives 0, even when it surrounds it (where
/// the contour integral would otherwise be a great circle). The planes are chosen so that
/// the origin lies on them exactly in floating point.
#[test]
fn lights_whose_plane_contains_the_origin_give_zero() {
    let lights = [
        // The plane x = 0, surrounding the origin.
        vec![
            DVec3::new(0.0, -1.0, -1.0),
            DVec3::new(0.0, 1.0, -1.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(0.0, -1.0, 1.0),
        ],
        // x = 0, off to the side.
        vec![DVec3::new(0.0, 1.0, 0.2), DVec3::new(0.0, 2.0, 0.2), DVec3::new(0.0, 2.0, 1.0)],
        // The tilted plane x = z, surrounding the origin.
        vec![
            DVec3::new(-1.0, -1.0, -1.0),
            DVec3::new(1.0, -1.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(-1.0, 1.0, -1.0),
        ],
        // The horizon plane itself.
        vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
        ],
    ];
    let ltc =
        Ltc::from_m(DMat3::from_cols(DVec3::new(0.4, 0.0, 0.0), DVec3::Y, DVec3::new(0.5, 0.0, 1.0))).expect("ok");
    for v in lights {
        let p = polygon(&v);
        assert_eq!(p.origin_side(), 0.0, "{v:?}: the origin should be exactly on the plane");
        for sides in [Sides::One, Sides::Two] {
            assert_eq!(form_factor(&p, sides), 0.0, "{v:?} {sides:?}");
            assert_eq!(ltc.integrate(&p, sides), 0.0, "{v:?} {sides:?}: LTC");
            assert_eq!(ltc.integrate_above_horizon(&p, sides), 0.0, "{v:?} {sides:?}: LTC clipped");
        }
    }
}

// ------------------------------------------------------------------------------------------
// Validation
// ------------------------------------------------------------------------------------------

#[test]
fn polygon_new_reports_what_is_wrong() {
    let tri = [DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0)];
    let err = |v: &[DVec3]| Polygon::new(v).expect_err("invalid polygon accepted");

    assert_eq!(err(&tri[..2]), PolygonError::VertexCount(2));
    assert_eq!(err(&[]), PolygonError::VertexCount(0));
    let ring: Vec<DVec3> =
        (0..17).map(|k| DVec3::new((f64::from(k) * 0.3).cos(), (f64::from(k) * 0.3).sin(), 1.0)).collect();
    assert_eq!(err(&ring), PolygonError::VertexCount(17));
    assert!(err(&ring).to_string().contains("17"), "message: {}", err(&ring));
    assert!(Polygon::new(&ring[..MAX_VERTICES]).is_ok(), "16 vertices must be accepted");

    for (index, bad) in [(2, f64::NAN), (1, f64::INFINITY), (0, f64::NEG_INFINITY)] {
        let mut v = tri;
        v[index].y = bad;
        let e = err(&v);
        match &e {
            PolygonError::NotFinite { index: i, vertex } => {
                assert_eq!(*i, index, "non-finite vertex index");
                assert_eq!(vertex.map(f64::to_bits), v[index].to_array().map(f64::to_bits), "reported coordinates");
            }
            other => panic!("non-finite vertex {index}: {other:?}"),
        }
        assert!(e.to_string().contains(&format!("vertex {index}")), "message does not name vertex {index}: {e}");
    }

    let collinear =
        [DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 1.0, 1.0), DVec3::new(2.0, 2.0, 1.0), DVec3::new(3.0, 3.0, 1.0)];
    assert_eq!(err(&collinear), PolygonError::Degenerate);
    assert_eq!(err(&[DVec3::ONE; 4]), PolygonError::Degenerate, "coincident vertices");
    assert_eq!(err(&[tri[0], tri[1], tri[1]]), PolygonError::Degenerate, "two coincident of three");
    // Back and forth along a segment: no area.
    assert_eq!(err(&[tri[0], tri[1], tri[0], tri[1]]), PolygonError::Degenerate);

    // A hexagon with vertex 4 lifted out of the plane by 1% of its diameter.
    let mut hexagon: Vec<DVec3> =
        (0..6).map(|k| DVec3::new((f64::from(k) * TAU / 6.0).cos(), (f64::from(k) * TAU / 6.0).sin(), 1.0)).collect();
    hexagon[4].z += 0.02;
    match err(&hexagon) {
        PolygonError::NotPlanar { index, distance, tolerance } => {
            assert_eq!(index, 4, "the lifted vertex is 4");
            // The diameter is from vertex 1 to the lifted vertex 4: sqrt(4 + 0.02^2).
            let want_tolerance = PLANARITY_TOLERANCE * (4.0f64 + 0.02 * 0.02).sqrt();
            assert!((tolerance - want_tolerance).abs() <= 1e-15, "tolerance {tolerance}, want {want_tolerance}");
            assert!(distance > tolerance && distance < 0.02, "distance {distance} of the lifted vertex");
            let e = err(&hexagon);
            assert!(e.to_string().contains("vertex 4"), "message does not name vertex 4: {e}");
        }
        other => panic!("non-planar hexagon: {other:?}"),
    }
    // Within the tolerance it is accepted.
    hexagon[4].z = 1.0 + 0.5 * PLANARITY_TOLERANCE;
    assert!(Polygon::new(&hexagon).is_ok(), "a vertex within the planarity tolerance must be accepted");

    // A bow tie: edge 0 (vertices 0-1) crosses edge 2 (vertices 2-3).
    // (Asymmetric, so that its two lobes do not cancel to a zero Newell normal.)
    let bow_tie =
        [DVec3::new(0.0, 0.0, 1.0), DVec3::new(2.0, 2.0, 1.0), DVec3::new(3.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0)];
    let e = err(&bow_tie);
    assert_eq!(e, PolygonError::SelfIntersecting { first: 0, second: 2 });
    assert!(e.to_string().contains("edge 0") && e.to_string().contains("edge 2"), "message: {e}");
    // A symmetric bow tie: its lobes cancel to a zero Newell normal, and it is still called
    // self-intersecting, not degenerate.
    let symmetric =
        [DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 1.0, 1.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0)];
    assert_eq!(err(&symmetric), PolygonError::SelfIntersecting { first: 0, second: 2 });
    // A vertex touching a non-adjacent edge.
    let touching = [
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(2.0, 0.0, 1.0),
        DVec3::new(2.0, 2.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(0.0, 2.0, 1.0),
    ];
    assert!(
        matches!(err(&touching), PolygonError::SelfIntersecting { .. }),
        "vertex 3 touches edge 0: {:?}",
        err(&touching)
    );
}

/// Every integral is scale invariant, and `Polygon::new` rescales by a power of two, so a
/// light scaled by 2^k gives bit-identical results and one scaled by 1e+-200 agrees to
/// rounding, far beyond where squares of coordinates would overflow or underflow.
#[test]
fn results_are_scale_invariant_over_the_whole_range() {
    // A convex quad in a tilted plane, crossing the horizon.
    let (o, e1, e2) = (DVec3::new(0.1, 0.3, 0.2), DVec3::new(1.0, 0.0, 0.3), DVec3::new(0.0, 1.0, -0.4));
    let v = [(-0.5, -0.4), (0.8, -0.6), (0.9, 0.7), (-0.4, 0.9)].map(|(a, b)| o + a * e1 + b * e2);
    let ltc =
        Ltc::from_m(DMat3::from_cols(DVec3::new(0.4, 0.0, 0.1), DVec3::new(0.0, 0.7, 0.0), DVec3::new(0.5, 0.0, 1.0)))
            .expect("ok");
    let base = polygon(&v);
    let (f, i, j) = (
        form_factor(&base, Sides::Two),
        ltc.integrate(&base, Sides::Two),
        ltc.integrate_above_horizon(&base, Sides::Two),
    );
    assert!(f > 0.01 && i > 0.01 && j > 0.01, "{f} {i} {j}");
    for k in [2f64.powi(-1000), 2f64.powi(-60), 2f64.powi(40), 2f64.powi(1000)] {
        let p = polygon(&v.map(|x| x * k));
        assert_eq!(form_factor(&p, Sides::Two), f, "scale {k:e}: form factor");
        assert_eq!(ltc.integrate(&p, Sides::Two), i, "scale {k:e}: LTC");
        assert_eq!(ltc.integrate_above_horizon(&p, Sides::Two), j, "scale {k:e}: LTC above the horizon");
    }
    for k in [1e-300, 1e-200, 3.7e-5, 1e150, 1e300] {
        let p = polygon(&v.map(|x| x * k));
        for (what, got, want) in [
            ("form factor", form_factor(&p, Sides::Two), f),
            ("LTC", ltc.integrate(&p, Sides::Two), i),
            ("LTC above the horizon", ltc.integrate_above_horizon(&p, Sides::Two), j),
        ] {
            assert!((got - want).abs() <= 1e-14 * want, "scale {k:e}: {what} {got:.16} vs {want:.16}");
        }
    }
}

// ------------------------------------------------------------------------------------------
// Capacity
// ------------------------------------------------------------------------------------------

/// A 16-gon whose edges all cross the horizon (vertex 0 above, then 15 vertices alternating
/// below and above): the first clip leaves 8 + 16 = 24 points, the most possible. Clipping
/// that contour again for an LTC whose own horizon cuts it too stays within the capacity (the
/// contour's `debug_assert` would fire in this debug-asserted profile), and both integrals
/// still match the area quadrature.
#[test]
fn sixteen_gon_clipped_twice_stays_within_capacity() {
    let plane = Plane::new("vertical", DVec3::new(0.0, 1.5, 0.0), DVec3::new(0.0, -1.0, 0.0));
    // In plane coordinates (u, v) with z = -v here (e2 = -z): the centre is at z = 0.5.
    let centre = (0.0, -0.5);
    let mut uv = vec![(0.0, -1.5)]; // straight up: z = 1.5
    for k in 1..16 {
        let a = PI + f64::from(k) * PI / 16.0; // lower half-plane of z
        let r = if k % 2 == 1 { 3.0 } else { 0.3 };
        uv.push((centre.0 + r * a.cos(), centre.1 - r * a.sin()));
    }
    // Listed counter-clockwise in (u, z), i.e. clockwise in (u, v): reverse to face the origin.
    let vertices: Vec<DVec3> = uv.iter().rev().map(|&(u, v)| plane.at(u, v)).collect();
    let kernel = plane.at(centre.0, centre.1);
    let signs: Vec<bool> = vertices.iter().map(|p| p.z >= 0.0).collect();
    assert!(signs.windows(2).all(|w| w[0] != w[1]) && signs[0] != signs[15], "the 16-gon must alternate: {signs:?}");
    let p = polygon(&vertices);
    assert!(p.normal().abs_diff_eq(plane.n, 1e-12), "the 16-gon faces the origin: normal {}", p.normal());

    let mut once = Contour::new();
    clip_to_upper_hemisphere(p.vertices(), &mut once);
    assert_eq!(once.len(), 24, "first clip");
    assert!(once.points().iter().all(|q| q.z >= 0.0), "clipped points below the horizon: {:?}", once.points());

    // An LTC whose horizon (last row of M^-1: (-0.05, -1/15, 1)) meets the light's plane in
    // the line z = 0.1 - 0.05 u: it cuts every tooth of the once-clipped sawtooth contour.
    let m_inv = DMat3::from_cols(DVec3::new(1.0, 0.0, -0.05), DVec3::new(0.0, 1.0, -1.0 / 15.0), DVec3::Z);
    let ltc = Ltc::from_m_inv(m_inv).expect("positive determinant");
    let mut image = Contour::new();
    for q in once.points() {
        image.push(m_inv * *q);
    }
    let mut twice = Contour::new();
    clip_to_upper_hemisphere(image.points(), &mut twice);
    println!("16-gon: {} points after one clip, {} after two (capacity {CONTOUR_CAPACITY})", once.len(), twice.len());
    assert!(twice.len() >= 20 && twice.len() <= CONTOUR_CAPACITY, "second clip: {} points", twice.len());

    let ff = form_factor(&p, Sides::One);
    let want = form_factor_by_area(&vertices, kernel);
    assert!((ff - want).abs() <= 1e-10 * want, "16-gon form factor {ff:.15}, area quadrature {want:.15}");

    let got = ltc.integrate_above_horizon(&p, Sides::One);
    assert_eq!(got, transformed_form_factor(&p, Sides::One, m_inv, true));
    let n = newell_normal(&vertices).normalize();
    let pole = m_inv.row(2);
    let want = common::integrate_polygon_area(&vertices, kernel, &[DVec3::Z, pole], 8, 12, |q| {
        let d = q.length();
        ltc.eval(q / d) * n.dot(q).abs() / (d * d * d)
    });
    assert!((got - want).abs() <= 1e-10 * want, "16-gon LTC integral {got:.15}, area quadrature {want:.15}");
}

/// Moving a validated light to a shading point by `relative_to` gives the polygon that
/// validating the moved vertices gives: same vertices, normal and integrals.
#[test]
fn relative_to_matches_validating_the_moved_vertices() {
    let (centre, u, w) = (DVec3::new(0.0, 3.0, 2.0), DVec3::new(1.0, 0.1, 0.0), DVec3::new(0.0, 0.2, 1.0));
    let world = [(-1.0, -1.0), (1.5, -1.0), (1.0, 1.0), (-0.5, 1.2)].map(|(a, b)| centre + a * u + b * w);
    let light = Polygon::new(&world).expect("valid");
    let rotation = glam::DMat3::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0);
    for origin in [DVec3::ZERO, DVec3::new(0.2, -0.4, 1.0), DVec3::new(1e5, -3e4, 2e5)] {
        let moved = light.relative_to(origin, rotation);
        let local: Vec<DVec3> = world.iter().map(|v| rotation * (*v - origin)).collect();
        let validated = Polygon::new(&local).expect("a rigid motion keeps it valid");
        for sides in [Sides::One, Sides::Two] {
            let (a, b) = (form_factor(&moved, sides), form_factor(&validated, sides));
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-300), "origin {origin}: {a} vs {b}");
        }
        // Rounding of the moved coordinates: about eps * |origin| / size, 1e-11 at 2e5.
        let normal_error = (moved.normal() - validated.normal()).length();
        assert!(normal_error < 1e-9, "origin {origin}: normals differ by {normal_error:e}");
        assert!((moved.origin_side() - validated.origin_side()).abs() <= 1e-9 * validated.origin_side().abs());
    }
}
