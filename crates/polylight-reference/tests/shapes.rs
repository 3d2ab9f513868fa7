//! The shape lights' ground truth: chi-square tests of each light sampler against its density,
//! a power check, and the MIS estimators against closed forms they do not use.

mod common;

use common::{chi2_test, view_deg};
use glam::DVec3;
use polylight_reference::shapes::Prepared;
use polylight_reference::{ReferenceShape, shape_diffuse, shape_specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

/// Samples per chi-square test.
const SAMPLES: usize = 400_000;

/// Chi-square of `sample` against `pdf` on a (cos theta, phi) grid over the cone of half-angle
/// `theta_max` about `pole`, plus one cell for the hidden samples (`None`, expected
/// `1 - ∫ pdf`) and one for samples outside the cone (expected 0). The expected count of a cell
/// is the pdf integrated by a `sub x sub` midpoint rule in (cos theta, phi), the solid-angle
/// measure. Returns the p-value.
fn chi2_p(
    sample: impl Fn([f64; 3]) -> Option<(DVec3, f64)>,
    pdf: impl Fn(DVec3) -> Option<f64>,
    pole: DVec3,
    theta_max: f64,
    seed: u64,
) -> f64 {
    let (n_mu, n_phi, sub) = (24, 48, 24);
    let helper = if pole.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = pole.cross(helper).normalize();
    let t2 = pole.cross(t1);
    let mu_min = theta_max.cos();
    let cells = n_mu * n_phi;
    let mut observed = vec![0.0; cells + 2];
    let mut rng = Pcg64::seed_from_u64(seed);
    for _ in 0..SAMPLES {
        let u = [rng.random(), rng.random(), rng.random()];
        let Some((l, p)) = sample(u) else {
            observed[cells] += 1.0;
            continue;
        };
        // The returned density must be the pdf at the sample.
        let q = pdf(l).expect("a sample's direction hits the light");
        assert!((p - q).abs() <= 1e-9 * q, "sample density {p} vs pdf {q} at {l}");
        let mu = l.dot(pole);
        if mu < mu_min {
            observed[cells + 1] += 1.0;
            continue;
        }
        let i = (((mu - mu_min) / (1.0 - mu_min) * n_mu as f64) as usize).min(n_mu - 1);
        let phi = l.dot(t2).atan2(l.dot(t1)).rem_euclid(2.0 * PI);
        let j = ((phi / (2.0 * PI) * n_phi as f64) as usize).min(n_phi - 1);
        observed[i * n_phi + j] += 1.0;
    }
    // Expected counts: a `sub x sub` midpoint rule per cell, refined 4x in every cell on or
    // next to the light's silhouette (where the pdf jumps), so thin slivers are not missed.
    let cell_integral = |i: usize, j: usize, sub: usize| {
        let (d_mu, d_phi) = ((1.0 - mu_min) / (n_mu * sub) as f64, 2.0 * PI / (n_phi * sub) as f64);
        let (mut sum, mut zeros) = (0.0, 0usize);
        for a in 0..sub {
            let mu = mu_min + ((i * sub + a) as f64 + 0.5) * d_mu;
            let s = (1.0 - mu * mu).max(0.0).sqrt();
            for b in 0..sub {
                let phi = ((j * sub + b) as f64 + 0.5) * d_phi;
                match pdf(pole * mu + (t1 * phi.cos() + t2 * phi.sin()) * s) {
                    Some(p) => sum += p * d_mu * d_phi,
                    None => zeros += 1,
                }
            }
        }
        (sum * SAMPLES as f64, zeros)
    };
    let coarse: Vec<(f64, usize)> = (0..cells).map(|k| cell_integral(k / n_phi, k % n_phi, sub)).collect();
    // 0 empty, 2 full, 1 both: a cell is refined when it or a neighbour is mixed, or a
    // neighbour's class differs from its own (a silhouette can run just beside a cell edge).
    let class = |k: usize| match coarse[k].1 {
        0 => 2,
        z if z == sub * sub => 0,
        _ => 1,
    };
    let mut expected = vec![0.0; cells + 2];
    for k in 0..cells {
        let (i, j) = (k / n_phi, k % n_phi);
        let near_edge = (i.saturating_sub(1)..=(i + 1).min(n_mu - 1)).any(|a| {
            [(j + n_phi - 1) % n_phi, j, (j + 1) % n_phi].iter().any(|&b| {
                let c = class(a * n_phi + b);
                c == 1 || c != class(k)
            })
        });
        expected[k] = if near_edge { cell_integral(i, j, 8 * sub).0 } else { coarse[k].0 };
    }
    let visible: f64 = expected.iter().sum();
    expected[cells] = (SAMPLES as f64 - visible).max(0.0);
    let (stat, dof, p) = chi2_test(&observed, &expected).unwrap_or_else(|e| panic!("chi-square: {e}"));
    println!("chi2 {stat:.1} dof {dof} p {p:.4} (hidden {} of {SAMPLES})", observed[cells]);
    p
}

/// A cone about the bounding sphere `(center, radius)` seen from the origin.
fn cone(center: DVec3, radius: f64) -> (DVec3, f64) {
    (center.normalize(), (radius / center.length()).asin() * 1.02)
}

/// Each correct sampler must pass at this level; 6 tests below, so the family-wise false alarm
/// rate is about 6e-3 (Sidak).
const LEVEL: f64 = 1e-3;

fn check_sampler(shape: ReferenceShape, bound: (DVec3, f64), seed: u64) {
    let light = Prepared::new(&shape).unwrap().expect("lights the origin");
    let (pole, theta_max) = if bound.1 > 0.0 { cone(bound.0, bound.1) } else { (DVec3::Z, PI / 2.0) };
    let p = chi2_p(|u| light.sample(u), |l| light.pdf(l), pole, theta_max, seed);
    assert!(p > LEVEL, "{shape:?}: p = {p}");
}

#[test]
fn open_tube_sampler_chi_square() {
    let (p0, p1, r) = (DVec3::new(-0.6, 0.3, 0.8), DVec3::new(0.5, -0.1, 1.4), 0.25);
    check_sampler(
        ReferenceShape::Tube { p0, p1, radius: r, caps: false },
        ((p0 + p1) / 2.0, (p0.distance(p1) / 2.0).hypot(r)),
        1,
    );
}

#[test]
fn capped_tube_seen_near_its_axis_sampler_chi_square() {
    // Near the axis: the cap, and for the open variant the inner wall, dominate.
    let (p0, p1, r) = (DVec3::new(0.1, 0.0, 1.0), DVec3::new(0.3, 0.1, 2.5), 0.3);
    check_sampler(
        ReferenceShape::Tube { p0, p1, radius: r, caps: true },
        ((p0 + p1) / 2.0, (p0.distance(p1) / 2.0).hypot(r)),
        2,
    );
}

#[test]
fn open_tube_seen_through_its_end_sampler_chi_square() {
    let (p0, p1, r) = (DVec3::new(0.1, 0.0, 1.0), DVec3::new(0.3, 0.1, 2.5), 0.3);
    check_sampler(
        ReferenceShape::Tube { p0, p1, radius: r, caps: false },
        ((p0 + p1) / 2.0, (p0.distance(p1) / 2.0).hypot(r)),
        3,
    );
}

#[test]
fn ellipse_sampler_chi_square() {
    let (c, u, v) = (DVec3::new(0.4, -0.3, 1.2), DVec3::new(0.5, 0.1, 0.2), DVec3::new(-0.1, 0.3, 0.4));
    check_sampler(
        ReferenceShape::Ellipse { center: c, axis_u: u, axis_v: v, two_sided: true },
        (c, u.length().max(v.length())),
        4,
    );
}

#[test]
fn sphere_sampler_chi_square() {
    let c = DVec3::new(0.5, 0.2, 1.1);
    check_sampler(ReferenceShape::Sphere { center: c, radius: 0.6 }, (c, 0.6), 5);
}

#[test]
fn sphere_from_inside_sampler_chi_square() {
    check_sampler(ReferenceShape::Sphere { center: DVec3::new(0.1, 0.2, 0.3), radius: 1.0 }, (DVec3::Z, 0.0), 6);
}

#[test]
fn chi_square_rejects_a_wrong_density() {
    // The ellipse sampler judged against a density 10% too large on one half of the ellipse.
    let (c, u, v) = (DVec3::new(0.4, -0.3, 1.2), DVec3::new(0.5, 0.1, 0.2), DVec3::new(-0.1, 0.3, 0.4));
    let light =
        Prepared::new(&ReferenceShape::Ellipse { center: c, axis_u: u, axis_v: v, two_sided: true }).unwrap().unwrap();
    let wrong = |l: DVec3| light.pdf(l).map(|p| if l.x > c.normalize().x { p * 1.1 } else { p });
    let (pole, theta_max) = cone(c, u.length().max(v.length()));
    let p = chi2_p(|u| light.sample(u).map(|(l, _)| (l, wrong(l).unwrap())), wrong, pole, theta_max, 7);
    assert!(p < 1e-6, "a wrong density was not rejected: p = {p}");
}

fn close(what: &str, estimate: polylight_reference::Estimate, exact: f64) {
    // 4.5 standard errors: 7e-6 two-sided per check, a handful of checks.
    let z = (estimate.mean - exact) / estimate.stderr;
    println!("{what}: {} +- {} vs {exact} (z = {z:.2})", estimate.mean, estimate.stderr);
    assert!(z.abs() < 4.5, "{what}: {} +- {} vs exact {exact}", estimate.mean, estimate.stderr);
}

#[test]
fn estimators_match_closed_forms() {
    let n = 200_000;
    // Disk overhead facing down: r^2 / (r^2 + h^2).
    let disk = ReferenceShape::disk(DVec3::new(0.0, 0.0, 2.0), -DVec3::Z, 0.7, false).unwrap();
    close("disk diffuse", shape_diffuse(&disk, n, 1).unwrap(), 0.49 / (0.49 + 4.0));
    // Sphere above the horizon: sin^2 sigma cos theta.
    let c = DVec3::new(0.8, -0.4, 1.5);
    close(
        "sphere diffuse",
        shape_diffuse(&ReferenceShape::Sphere { center: c, radius: 0.5 }, n, 2).unwrap(),
        0.25 / c.length_squared() * c.z / c.length(),
    );
    // Inside a sphere: the diffuse form factor is 1.
    close(
        "inside a sphere",
        shape_diffuse(&ReferenceShape::Sphere { center: DVec3::new(0.0, 0.1, 0.2), radius: 1.0 }, n, 3).unwrap(),
        1.0,
    );
    // A long tube parallel to the surface: r / h (exact for an infinite cylinder; the ends 100
    // away change it by about 5e-5 relative).
    let tube = ReferenceShape::Tube {
        p0: DVec3::new(-100.0, 0.0, 1.0),
        p1: DVec3::new(100.0, 0.0, 1.0),
        radius: 0.1,
        caps: false,
    };
    close("long tube diffuse", shape_diffuse(&tube, n, 4).unwrap(), 0.1 * (1.0 - 5e-5));
    // Specular of the whole sky (the inside of a sphere) is the directional albedo.
    let view = view_deg(50.0);
    let sky =
        shape_specular(&ReferenceShape::Sphere { center: DVec3::ZERO, radius: 10.0 }, view, 0.3, 1.0, n, 5).unwrap();
    let albedo = polylight_reference::directional_albedo(0.3, view, 1.0, 1 << 21, 6).unwrap();
    let z = (sky.mean - albedo.mean) / sky.stderr.hypot(albedo.stderr);
    assert!(z.abs() < 4.5, "sky {sky:?} vs albedo {albedo:?}");
}

#[test]
fn open_and_capped_tubes_differ_only_through_the_ends() {
    // Seen from the side between the end planes the caps are invisible: same estimate
    // (identical samples apart from the area split, so compare within errors).
    let side = |caps| ReferenceShape::Tube {
        p0: DVec3::new(-0.5, 1.0, -0.5),
        p1: DVec3::new(-0.5, 1.0, 2.5),
        radius: 0.2,
        caps,
    };
    let (open, capped) =
        (shape_diffuse(&side(false), 100_000, 8).unwrap(), shape_diffuse(&side(true), 100_000, 8).unwrap());
    assert!((open.mean - capped.mean).abs() < 4.5 * open.stderr.hypot(capped.stderr), "{open:?} {capped:?}");
}

#[test]
fn bad_shapes_are_errors_naming_the_field() {
    let cases = [
        (ReferenceShape::Tube { p0: DVec3::Z, p1: DVec3::Z, radius: 0.1, caps: false }, "p1"),
        (ReferenceShape::Tube { p0: DVec3::Z, p1: DVec3::X, radius: 0.0, caps: false }, "radius"),
        (ReferenceShape::Sphere { center: DVec3::new(f64::NAN, 0.0, 1.0), radius: 1.0 }, "center"),
        (ReferenceShape::Ellipse { center: DVec3::Z, axis_u: DVec3::X, axis_v: DVec3::X, two_sided: false }, "axis_v"),
    ];
    for (shape, field) in cases {
        let error = shape_diffuse(&shape, 10, 1).unwrap_err();
        assert!(error.to_string().starts_with(field), "{error}");
    }
    assert!(ReferenceShape::disk(DVec3::Z, DVec3::ZERO, 1.0, false).unwrap_err().to_string().starts_with("normal"));
}
