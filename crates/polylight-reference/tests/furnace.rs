//! White-furnace style checks: directional albedo, and a huge two-sided
//! light that covers (almost) the whole hemisphere.

mod common;

use common::{agree, integrate, square_overhead, view_deg};
use glam::DVec3;
use polylight_reference::{Query, diffuse_mis, diffuse_quadrature, directional_albedo, ggx, specular_mis};
use std::f64::consts::PI;

#[test]
fn directional_albedo_is_in_unit_interval() {
    for &alpha in &[1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0] {
        for &deg in &[0.0, 45.0, 85.0, 89.9] {
            let e = directional_albedo(alpha, view_deg(deg), 1.0, 20_000, 3).unwrap();
            assert!(e.mean > 0.0 && e.mean <= 1.0, "alpha {alpha} view {deg}: albedo {:?}", e);
            assert!(e.stderr.is_finite());
        }
    }
    // A near-mirror at normal incidence reflects (almost) everything.
    let e = directional_albedo(1e-4, DVec3::Z, 1.0, 1000, 1).unwrap();
    assert!(e.mean > 1.0 - 1e-7, "albedo {e:?}");
}

/// The VNDF albedo estimator agrees with a deterministic quadrature of
/// `\int f cos F dL` over the hemisphere.
#[test]
fn directional_albedo_matches_quadrature() {
    for &(alpha, deg, f0) in &[(0.5, 30.0, 1.0), (1.0, 75.0, 0.04), (0.2, 60.0, 0.5)] {
        let v = view_deg(deg);
        let integrand = |l: DVec3| {
            let h = (v + l).normalize();
            ggx::lobe_cos(alpha, v, l) * ggx::fresnel_schlick(f0, v.dot(h))
        };
        let mirror_phi = PI;
        let exact = integrate(
            |mu| {
                let s = (1.0 - mu * mu).max(0.0).sqrt();
                integrate(
                    |phi| integrand(DVec3::new(s * phi.cos(), s * phi.sin(), mu)),
                    0.0,
                    2.0 * PI,
                    1e-11,
                    &[mirror_phi],
                )
            },
            0.0,
            1.0,
            1e-10,
            &[v.z],
        );
        let e = directional_albedo(alpha, v, f0, 200_000, 17).unwrap();
        assert!(
            (e.mean - exact).abs() < 4.0 * e.stderr,
            "alpha {alpha} view {deg} f0 {f0}: MC {:?} vs quadrature {exact:.9}",
            e
        );
    }
}

/// A huge two-sided quad (half size 1e4 at height 1) is a white furnace:
/// diffuse ~ 1 and specular ~ directional albedo.
#[test]
fn huge_two_sided_quad_is_a_furnace() {
    let mut v = square_overhead(1e4, 1.0);
    v.reverse(); // back side towards the shading point: only two-sided lights it
    let exact_diffuse = diffuse_quadrature(&v, true).unwrap();
    // Deficit from the finite size: the form factor is 1 - O(1/a^2).
    assert!((exact_diffuse - 1.0).abs() < 1e-7, "quadrature {exact_diffuse}");
    for &alpha in &[0.02, 0.2, 1.0] {
        for &deg in &[0.0, 60.0, 85.0] {
            let q = Query { vertices: v.clone(), view: view_deg(deg), alpha, f0: 1.0, two_sided: true };
            let d = diffuse_mis(&q, 50_000, 1).unwrap();
            assert!(
                (d.mean - exact_diffuse).abs() <= 4.0 * d.stderr + 1e-12,
                "alpha {alpha} view {deg}: diffuse {d:?} vs {exact_diffuse}"
            );
            let s = specular_mis(&q, 50_000, 2).unwrap();
            let a = directional_albedo(alpha, view_deg(deg), 1.0, 50_000, 3).unwrap();
            assert!(agree(s, a, 4.0), "alpha {alpha} view {deg}: specular {s:?} vs albedo {a:?}");
        }
    }
}
