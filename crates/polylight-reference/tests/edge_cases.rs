//! Exact zeros, input validation and robustness (no panic, no NaN).

mod common;

use common::{l_hexagon, square_overhead, view_deg};
use glam::DVec3;
use polylight_reference::{
    Estimate, Query, ReferenceError, diffuse_cosine_sampling, diffuse_light_sampling, diffuse_mis, diffuse_quadrature,
    directional_albedo, reference, specular_brdf_sampling, specular_light_sampling, specular_mis,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

type Estimator = fn(&Query, u32, u64) -> Result<Estimate, ReferenceError>;

const ESTIMATORS: [(&str, Estimator); 6] = [
    ("specular_brdf_sampling", specular_brdf_sampling),
    ("specular_light_sampling", specular_light_sampling),
    ("specular_mis", specular_mis),
    ("diffuse_cosine_sampling", diffuse_cosine_sampling),
    ("diffuse_light_sampling", diffuse_light_sampling),
    ("diffuse_mis", diffuse_mis),
];

fn query(vertices: Vec<DVec3>, two_sided: bool) -> Query {
    Query { vertices, view: view_deg(45.0), alpha: 0.3, f0: 0.04, two_sided }
}

fn assert_exact_zero(q: &Query, what: &str) {
    for (name, f) in ESTIMATORS {
        let e = f(q, 1000, 1).unwrap();
        assert_eq!(e, Estimate::ZERO, "{what}: {name} gave {e:?}");
    }
    let r = reference(q, 1000, 1).unwrap();
    assert_eq!((r.specular, r.diffuse), (Estimate::ZERO, Estimate::ZERO), "{what}: reference {r:?}");
    let d = diffuse_quadrature(&q.vertices, q.two_sided).unwrap();
    assert_eq!(d, 0.0, "{what}: diffuse_quadrature gave {d}");
}

#[test]
fn one_sided_light_facing_away_is_exactly_zero() {
    let mut v = square_overhead(1.0, 2.0);
    v.reverse(); // now emits upwards, away from the shading point
    assert_exact_zero(&query(v.clone(), false), "facing away");
    // The same polygon two-sided does contribute.
    let q = query(v, true);
    assert!(specular_mis(&q, 1000, 1).unwrap().mean > 0.0);
    assert!(diffuse_quadrature(&q.vertices, true).unwrap() > 0.0);
}

#[test]
fn light_below_the_horizon_is_exactly_zero() {
    for two_sided in [false, true] {
        let below: Vec<DVec3> = square_overhead(1.0, 2.0).iter().map(|p| DVec3::new(p.x, p.y, -p.z)).collect();
        assert_exact_zero(&query(below, two_sided), "below horizon");
        // A vertical quad entirely under the horizon, touching it.
        let touching = vec![
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
        ];
        let mut t = touching.clone();
        if !two_sided {
            t.reverse();
        }
        assert_exact_zero(&query(t, two_sided), "touching the horizon from below");
    }
}

#[test]
fn edge_on_and_degenerate_lights_are_exactly_zero() {
    // Plane through the shading point.
    let edge_on = vec![
        DVec3::new(1.0, 0.0, 0.5),
        DVec3::new(2.0, 0.0, 0.5),
        DVec3::new(2.0, 0.0, 1.5),
        DVec3::new(1.0, 0.0, 1.5),
    ];
    assert_exact_zero(&query(edge_on, true), "edge-on");
    // Collinear vertices / repeated vertices.
    let collinear = vec![DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(2.0, 0.0, 1.0)];
    assert_exact_zero(&query(collinear, true), "collinear");
    let repeated = vec![DVec3::new(0.0, 0.0, 1.0); 4];
    assert_exact_zero(&query(repeated, true), "repeated vertex");
}

#[test]
fn bad_inputs_are_reported() {
    let good = query(l_hexagon(), false);
    let cases: Vec<(Query, u32, ReferenceError, &str)> = vec![
        (
            Query { vertices: good.vertices[..2].to_vec(), ..good.clone() },
            10,
            ReferenceError::TooFewVertices { count: 2 },
            "2 vertices",
        ),
        (
            Query {
                vertices: {
                    let mut v = good.vertices.clone();
                    v[3].y = f64::INFINITY;
                    v
                },
                ..good.clone()
            },
            10,
            ReferenceError::NonFiniteVertex {
                index: 3,
                vertex: DVec3::new(good.vertices[3].x, f64::INFINITY, good.vertices[3].z),
            },
            "vertex 3",
        ),
        (
            Query { view: DVec3::new(0.5, f64::INFINITY, 1.0), ..good.clone() },
            10,
            ReferenceError::NonFiniteView { view: DVec3::new(0.5, f64::INFINITY, 1.0) },
            "inf",
        ),
        (
            Query { view: DVec3::new(1.0, 0.0, 0.0), ..good.clone() },
            10,
            ReferenceError::ViewBelowHorizon { view: DVec3::X },
            "z = 0",
        ),
        (
            Query { view: DVec3::new(0.0, 0.6, -0.8), ..good.clone() },
            10,
            ReferenceError::ViewBelowHorizon { view: DVec3::new(0.0, 0.6, -0.8) },
            "-0.8",
        ),
        (Query { alpha: 0.0, ..good.clone() }, 10, ReferenceError::AlphaOutOfRange { alpha: 0.0 }, "alpha = 0"),
        (Query { alpha: 5e-5, ..good.clone() }, 10, ReferenceError::AlphaOutOfRange { alpha: 5e-5 }, "0.00005"),
        (Query { alpha: 1.5, ..good.clone() }, 10, ReferenceError::AlphaOutOfRange { alpha: 1.5 }, "1.5"),
        (Query { f0: -0.1, ..good.clone() }, 10, ReferenceError::F0OutOfRange { f0: -0.1 }, "-0.1"),
        (good.clone(), 0, ReferenceError::ZeroSamples, "samples = 0"),
    ];
    for (q, samples, expected, needle) in &cases {
        for (name, f) in ESTIMATORS {
            let err = f(q, *samples, 1).unwrap_err();
            assert_eq!(&err, expected, "{name}");
            let msg = err.to_string();
            assert!(msg.contains(needle), "{name}: message {msg:?} does not name {needle:?}");
        }
        assert_eq!(&reference(q, *samples, 1).unwrap_err(), expected);
    }
    // NaN alpha: NaN != NaN, so match the variant.
    let e = specular_mis(&Query { alpha: f64::NAN, ..good.clone() }, 10, 1).unwrap_err();
    assert!(matches!(e, ReferenceError::AlphaOutOfRange { alpha } if alpha.is_nan()), "{e}");
    assert!(e.to_string().contains("NaN"), "{e}");
    let mut nan_vertex = good.clone();
    nan_vertex.vertices[0].z = f64::NAN;
    let e = diffuse_mis(&nan_vertex, 10, 1).unwrap_err();
    assert!(matches!(e, ReferenceError::NonFiniteVertex { index: 0, .. }), "{e}");
    assert!(e.to_string().contains("NaN"), "{e}");
    // directional_albedo validates too.
    assert_eq!(
        directional_albedo(2.0, DVec3::Z, 1.0, 10, 1).unwrap_err(),
        ReferenceError::AlphaOutOfRange { alpha: 2.0 }
    );
    assert_eq!(directional_albedo(0.5, DVec3::Z, 1.0, 0, 1).unwrap_err(), ReferenceError::ZeroSamples);
    // diffuse_quadrature validates its vertices.
    assert_eq!(
        diffuse_quadrature(&good.vertices[..1], false).unwrap_err(),
        ReferenceError::TooFewVertices { count: 1 }
    );
    // Non-planar and self-intersecting polygons.
    let warped = vec![
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(1.0, 1.0, 1.2),
        DVec3::new(0.0, 1.0, 1.0),
    ];
    assert!(matches!(specular_mis(&query(warped, true), 10, 1), Err(ReferenceError::NonPlanar { .. })));
    let bow = vec![
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(2.0, 2.0, 1.0),
        DVec3::new(2.0, 0.0, 1.0),
        DVec3::new(0.0, 1.0, 1.0),
    ];
    assert!(matches!(diffuse_quadrature(&bow, true), Err(ReferenceError::SelfIntersecting { .. })));
}

/// Random valid queries, including extreme ones, never give NaN, negative
/// values or panics.
#[test]
fn random_queries_are_finite() {
    let mut rng = Pcg64::seed_from_u64(99);
    for i in 0..300 {
        let n = rng.random_range(3..=16);
        // Random star-shaped (hence simple) polygon in a random plane.
        let normal = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            .normalize();
        let u = normal.any_orthonormal_vector();
        let w = normal.cross(u);
        let scale = 10f64.powf(rng.random_range(-3.0..3.0));
        let center = DVec3::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-1.0..2.0));
        let vertices: Vec<DVec3> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let r = scale * rng.random_range(0.2..1.0);
                center + r * (t.cos() * u + t.sin() * w)
            })
            .collect();
        let vz: f64 = if i % 10 == 0 { 1e-6 } else { rng.random_range(0.01..1.0) };
        let view = DVec3::new((1.0 - vz * vz).sqrt(), 0.0, vz);
        let alpha = if i % 7 == 0 { 1e-4 } else { rng.random_range(1e-4..1.0) };
        let q = Query { vertices, view, alpha, f0: rng.random(), two_sided: i % 2 == 0 };
        for (name, f) in ESTIMATORS {
            let e = f(&q, 200, i).unwrap_or_else(|err| panic!("case {i}: {name}: {err}"));
            assert!(
                e.mean.is_finite() && e.mean >= 0.0 && e.stderr.is_finite() && e.stderr >= 0.0,
                "case {i}: {name}: {e:?} for {q:?}"
            );
        }
        let d = diffuse_quadrature(&q.vertices, q.two_sided).unwrap_or_else(|err| panic!("case {i}: {err}"));
        assert!(d.is_finite() && (0.0..=1.0 + 1e-12).contains(&d), "case {i}: quadrature {d} for {q:?}");
    }
}

#[test]
fn single_sample_has_infinite_stderr_unless_zero() {
    let q = query(square_overhead(100.0, 1.0), false);
    let e = diffuse_cosine_sampling(&q, 1, 3).unwrap();
    assert_eq!(e.mean, 1.0);
    assert_eq!(e.stderr, f64::INFINITY);
}

/// Vertices off the plane by far less than the tolerance (1e-6 of the
/// extent) are accepted and projected; the result moves accordingly little.
#[test]
fn nearly_planar_polygons_are_accepted() {
    let v = l_hexagon();
    let mut perturbed = v.clone();
    perturbed[2] += DVec3::new(0.0, 0.0, 1e-10);
    let a = diffuse_quadrature(&v, false).unwrap();
    let b = diffuse_quadrature(&perturbed, false).unwrap();
    assert!((a - b).abs() < 1e-8 * a, "{a} vs {b}");
    assert!(specular_mis(&query(perturbed, false), 100, 1).is_ok());
}
