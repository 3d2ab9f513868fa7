//! The BRDF-sampling, light-sampling and MIS estimators agree with each
//! other (specular) and with the independent quadrature (diffuse).

mod common;

use common::{
    agree, huge, l_hexagon, partly_below, square_overhead, tilted_triangle, tiny_in_highlight, view_deg, z_score,
};
use glam::DVec3;
use polylight_reference::{
    Estimate, Query, diffuse_cosine_sampling, diffuse_light_sampling, diffuse_mis, diffuse_quadrature, reference,
    specular_brdf_sampling, specular_light_sampling, specular_mis,
};

const K: f64 = 4.0;

fn lights(view: DVec3) -> Vec<(&'static str, Vec<DVec3>)> {
    vec![
        ("quad overhead", square_overhead(1.0, 2.0)),
        ("tilted triangle", tilted_triangle()),
        ("L hexagon", l_hexagon()),
        ("partly below horizon", partly_below()),
        ("tiny in highlight", tiny_in_highlight(view)),
        ("huge", huge()),
    ]
}

fn fmt(e: Estimate) -> String {
    format!("{:.6e} +- {:.2e}", e.mean, e.stderr)
}

/// For every light and alpha at one view: BRDF vs MIS, light vs MIS and
/// BRDF vs light agree within 4 combined standard errors, and MIS is
/// precise (relative stderr below 2%) so the agreement means something.
fn specular_agreement(view_degrees: f64) {
    const N: u32 = 150_000;
    let view = view_deg(view_degrees);
    let mut failures = Vec::new();
    for (name, vertices) in lights(view) {
        for (k, &alpha) in [0.02, 0.2, 1.0].iter().enumerate() {
            let q = Query { vertices: vertices.clone(), view, alpha, f0: 0.04, two_sided: false };
            let seed = 100 * k as u64;
            let b = specular_brdf_sampling(&q, N, seed + 1).unwrap();
            let l = specular_light_sampling(&q, N, seed + 2).unwrap();
            let m = specular_mis(&q, N, seed + 3).unwrap();
            let case = format!("{name}, alpha {alpha}, view {view_degrees} deg");
            println!("{case}: brdf {} light {} mis {}", fmt(b), fmt(l), fmt(m));
            for (what, x, y) in [("brdf vs mis", b, m), ("light vs mis", l, m), ("brdf vs light", b, l)] {
                if !agree(x, y, K) {
                    failures.push(format!("{case}: {what}: {} vs {} (z = {:.2})", fmt(x), fmt(y), z_score(x, y)));
                }
            }
            if !(m.mean > 0.0 && m.stderr < 0.02 * m.mean) {
                failures.push(format!("{case}: MIS not precise: {}", fmt(m)));
            }
        }
    }
    assert!(failures.is_empty(), "disagreements:\n{}", failures.join("\n"));
}

#[test]
fn specular_estimators_agree_view_0() {
    specular_agreement(0.0);
}

#[test]
fn specular_estimators_agree_view_60() {
    specular_agreement(60.0);
}

#[test]
fn specular_estimators_agree_view_85() {
    specular_agreement(85.0);
}

/// Cosine, light and MIS diffuse estimators agree with the deterministic
/// quadrature within 4 standard errors; two-sided lights seen from the back
/// included.
#[test]
fn diffuse_estimators_match_quadrature() {
    const N: u32 = 200_000;
    let mut failures = Vec::new();
    let mut cases = lights(view_deg(0.0));
    cases.push(("tiny, grazing", tiny_in_highlight(view_deg(85.0))));
    for (name, vertices) in cases {
        for two_sided in [false, true] {
            // Two-sided: use the reversed winding (back side faces us).
            let mut v = vertices.clone();
            if two_sided {
                v.reverse();
            }
            let exact = diffuse_quadrature(&v, two_sided).unwrap();
            let q = Query { vertices: v, view: view_deg(30.0), alpha: 0.5, f0: 0.04, two_sided };
            let exact_e = Estimate { mean: exact, stderr: 0.0 };
            for (what, e) in [
                ("cosine", diffuse_cosine_sampling(&q, N, 11).unwrap()),
                ("light", diffuse_light_sampling(&q, N, 12).unwrap()),
                ("mis", diffuse_mis(&q, N, 13).unwrap()),
            ] {
                println!("{name} two_sided {two_sided}: {what} {} vs quadrature {exact:.9e}", fmt(e));
                if !agree(e, exact_e, K) {
                    failures.push(format!(
                        "{name}, two_sided {two_sided}: {what} {} vs quadrature {exact:.9e} (z = {:.2})",
                        fmt(e),
                        z_score(e, exact_e)
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "disagreements:\n{}", failures.join("\n"));
}

/// `reference` is MIS for both terms and deterministic in the seed.
#[test]
fn reference_is_deterministic_mis() {
    let q = Query { vertices: l_hexagon(), view: view_deg(60.0), alpha: 0.2, f0: 0.04, two_sided: false };
    let r = reference(&q, 5_000, 42).unwrap();
    assert_eq!(r, reference(&q, 5_000, 42).unwrap());
    assert_eq!(r.specular, specular_mis(&q, 5_000, 42).unwrap());
    assert_eq!(r.diffuse, diffuse_mis(&q, 5_000, 42).unwrap());
    let other = reference(&q, 5_000, 43).unwrap();
    assert_ne!(r.specular.mean, other.specular.mean);
    assert!(agree(r.specular, other.specular, K), "{:?} vs {:?}", r.specular, other.specular);
}

/// Rotating the whole configuration about the normal changes nothing
/// (any view azimuth is accepted).
#[test]
fn azimuthal_rotation_invariance() {
    let rot = |p: DVec3| {
        let (s, c) = 1.1f64.sin_cos();
        DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z)
    };
    let base = Query { vertices: l_hexagon(), view: view_deg(60.0), alpha: 0.2, f0: 0.5, two_sided: false };
    let rotated =
        Query { vertices: base.vertices.iter().map(|&p| rot(p)).collect(), view: rot(base.view), ..base.clone() };
    let a = specular_mis(&base, 100_000, 1).unwrap();
    let b = specular_mis(&rotated, 100_000, 2).unwrap();
    assert!(agree(a, b, K), "specular {} vs rotated {}", fmt(a), fmt(b));
    let da = diffuse_quadrature(&base.vertices, false).unwrap();
    let db = diffuse_quadrature(&rotated.vertices, false).unwrap();
    assert!((da - db).abs() < 1e-12 * da, "diffuse {da} vs rotated {db}");
}

/// Near-mirror GGX (alpha = 1e-4): BRDF sampling and MIS agree and stay
/// finite; with a light around the mirror direction the lobe is almost
/// entirely captured.
#[test]
fn near_mirror_alpha() {
    for deg in [0.0, 60.0, 85.0] {
        let view = view_deg(deg);
        let q = Query { vertices: tiny_in_highlight(view), view, alpha: 1e-4, f0: 1.0, two_sided: false };
        let b = specular_brdf_sampling(&q, 50_000, 5).unwrap();
        let m = specular_mis(&q, 50_000, 6).unwrap();
        assert!(b.mean.is_finite() && m.mean.is_finite() && m.stderr.is_finite());
        assert!(agree(b, m, K), "view {deg}: brdf {} vs mis {}", fmt(b), fmt(m));
        // f0 = 1: value = G2 / G1 ~ 1 for a mirror.
        assert!(m.mean > 0.99 && m.mean <= 1.0 + 4.0 * m.stderr, "view {deg}: mis {}", fmt(m));
    }
}
