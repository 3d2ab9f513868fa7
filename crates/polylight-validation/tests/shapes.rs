//! Tube, disk, ellipse and sphere lights: polylight's LTC shading (`polylight::shape`) against
//! the Monte Carlo ground truth of `polylight-reference`, by roughness x view bucket, and the
//! limit cases (thin tube vs the line integral times its diameter, sphere seen from close).
//!
//! The full tables: `cargo test --release -p polylight-validation --test shapes -- --ignored
//! --nocapture`. The fast default test asserts measured bounds on a smaller set.

use glam::DVec3;
use polylight::shape::line::line_integral;
use polylight::{Ellipse, LtcTable, Shape, Sides, SpecularLobe, Sphere, Tube, shade_shape};
use polylight_reference::{ReferenceShape, shape_reference};
use polylight_validation::accuracy::{ALPHA_BUCKET_NAMES, VIEW_BUCKET_NAMES, alpha_bucket, percentile, view_bucket};
use polylight_validation::configs::{ALPHA_BUCKETS, VIEW_BUCKETS_DEG};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write;

/// Configs with a reference below this are skipped (as in `accuracy.rs`).
const FLOOR: f64 = 1e-6;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    OpenTube,
    CappedTube,
    Disk,
    Ellipse,
    Sphere,
    /// Spheres seen from close: distance / radius in (1.02, 1.5).
    CloseSphere,
}

const KINDS: [Kind; 6] = [Kind::OpenTube, Kind::CappedTube, Kind::Disk, Kind::Ellipse, Kind::Sphere, Kind::CloseSphere];

struct Outcome {
    alpha: f64,
    theta_deg: f64,
    spec_err: Option<f64>,
    diff_err: Option<f64>,
    /// Tubes: the specular error had the ends been left out (`Tube::side` only).
    side_only_err: Option<f64>,
    straddles: bool,
    /// Disks, ellipses, spheres: the specular error of the same light as an area-matched
    /// 64-gon through the polygon path (exact clipping): the table's own error, for scale.
    polygon_err: Option<f64>,
}

/// The ellipse as an area-matched regular 64-gon, as triangles from its centre.
fn as_triangles(e: &Ellipse) -> Vec<polylight::Polygon> {
    let n = 64;
    let k = 1.0 / (n as f64 / (2.0 * PI) * (2.0 * PI / n as f64).sin()).sqrt();
    let at = |i: usize| {
        let t = 2.0 * PI * i as f64 / n as f64;
        e.center() + (e.axis_u() * t.cos() + e.axis_v() * t.sin()) * k
    };
    (0..n).filter_map(|i| polylight::Polygon::new(&[e.center(), at(i), at(i + 1)]).ok()).collect()
}

fn random_unit(rng: &mut Pcg64) -> DVec3 {
    let z: f64 = rng.random_range(-1.0..1.0);
    let phi = rng.random_range(0.0..2.0 * PI);
    let s = (1.0 - z * z).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), z)
}

/// Config `index` of `kind`: alpha and view stratified over the nine buckets (log-uniform alpha,
/// uniform angle within each), the light near the mirror direction for half of them, anywhere
/// from 15 degrees below the horizon up otherwise.
fn config(kind: Kind, index: usize, seed: u64) -> (f64, DVec3, Shape, ReferenceShape) {
    let mut rng = Pcg64::seed_from_u64(seed ^ (index as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ kind as u64);
    let (a_lo, a_hi) = ALPHA_BUCKETS[index % 3];
    let alpha = (a_lo.ln() + rng.random::<f64>() * (a_hi / a_lo).ln()).exp();
    let (v_lo, v_hi) = VIEW_BUCKETS_DEG[(index / 3) % 3];
    let theta = rng.random_range(v_lo..v_hi).to_radians();
    let view = DVec3::new(theta.sin(), 0.0, theta.cos());
    let dir = if index.is_multiple_of(2) {
        let mirror = DVec3::new(-view.x, 0.0, view.z);
        (mirror + random_unit(&mut rng) * rng.random_range(0.0..0.5)).normalize()
    } else {
        let elevation = rng.random_range(-15.0f64..85.0).to_radians();
        let phi = rng.random_range(0.0..2.0 * PI);
        DVec3::new(elevation.cos() * phi.cos(), elevation.cos() * phi.sin(), elevation.sin())
    };
    let distance = rng.random_range(1.5..4.0);
    let c = dir * distance;
    match kind {
        Kind::OpenTube | Kind::CappedTube => {
            let half = random_unit(&mut rng) * rng.random_range(0.25..1.5);
            let r = rng.random_range(0.02..0.2);
            let caps = kind == Kind::CappedTube;
            let (p0, p1) = (c - half, c + half);
            (
                alpha,
                view,
                Shape::Tube(Tube::new(p0, p1, r, caps).unwrap()),
                ReferenceShape::Tube { p0, p1, radius: r, caps },
            )
        }
        Kind::Disk => {
            let mut n = random_unit(&mut rng);
            let two_sided = rng.random::<bool>();
            if n.dot(c) > 0.0 {
                n = -n; // one-sided disks face the point
            }
            let r = rng.random_range(0.1..1.0);
            let shape =
                Shape::Ellipse(Ellipse::disk(c, n, r, if two_sided { Sides::Two } else { Sides::One }).unwrap());
            let Shape::Ellipse(e) = shape else { unreachable!() };
            // The same semi-axes in the reference (a disk's are any orthonormal pair).
            (
                alpha,
                view,
                shape,
                ReferenceShape::Ellipse { center: c, axis_u: e.axis_u(), axis_v: e.axis_v(), two_sided },
            )
        }
        Kind::Ellipse => {
            let u = random_unit(&mut rng) * rng.random_range(0.1..1.0);
            let mut v = random_unit(&mut rng).cross(u).normalize() * rng.random_range(0.05..1.0);
            v += u * rng.random_range(-0.5..0.5); // not orthogonal
            if u.cross(v).dot(c) > 0.0 {
                v = -v;
            }
            let two_sided = rng.random::<bool>();
            let e = Ellipse::new(c, u, v, if two_sided { Sides::Two } else { Sides::One }).unwrap();
            (alpha, view, Shape::Ellipse(e), ReferenceShape::Ellipse { center: c, axis_u: u, axis_v: v, two_sided })
        }
        Kind::Sphere | Kind::CloseSphere => {
            let r = if kind == Kind::Sphere {
                distance * rng.random_range(0.03..0.6)
            } else {
                distance / rng.random_range(1.02..1.5)
            };
            (alpha, view, Shape::Sphere(Sphere::new(c, r).unwrap()), ReferenceShape::Sphere { center: c, radius: r })
        }
    }
}

fn measure(kind: Kind, count: usize, samples: u32, max_rel_stderr: f64, seed: u64) -> Vec<Outcome> {
    let table = LtcTable::ggx();
    (0..count)
        .into_par_iter()
        .map(|i| {
            let (alpha, view, shape, reference) = config(kind, i, seed);
            let f0 = 1.0;
            let ours = shade_shape(table, alpha, f0, view, &shape);
            let r = shape_reference(&reference, view, alpha, f0, samples, seed.wrapping_add(i as u64)).unwrap();
            let judge = |ours: f64, mean: f64, stderr: f64| {
                (mean >= FLOOR && stderr <= max_rel_stderr * mean).then(|| (ours - mean).abs() / mean)
            };
            let lobe = SpecularLobe::new(table, alpha, f0, view);
            let side_only_err = match shape {
                Shape::Tube(t) => judge(lobe.albedo * t.side(lobe.m_inv), r.specular.mean, r.specular.stderr),
                _ => None,
            };
            let ellipse = match shape {
                Shape::Ellipse(e) => Some(e),
                Shape::Sphere(s) => s.facing_disk(),
                Shape::Tube(_) => None,
            };
            let polygon_err = ellipse.and_then(|e| {
                let spec: f64 = as_triangles(&e)
                    .iter()
                    .map(|t| polylight::shade(table, alpha, f0, view, t, e.sides()).specular)
                    .sum();
                judge(spec, r.specular.mean, r.specular.stderr)
            });
            let straddles = match reference {
                ReferenceShape::Tube { p0, p1, radius, .. } => p0.z.min(p1.z) - radius < 0.0,
                ReferenceShape::Ellipse { center, axis_u, axis_v, .. } => center.z - axis_u.z.hypot(axis_v.z) < 0.0,
                ReferenceShape::Sphere { center, radius } => center.z - radius < 0.0,
            };
            Outcome {
                alpha,
                theta_deg: view.z.acos().to_degrees(),
                spec_err: judge(ours.specular, r.specular.mean, r.specular.stderr),
                diff_err: judge(ours.diffuse, r.diffuse.mean, r.diffuse.stderr),
                side_only_err,
                straddles,
                polygon_err,
            }
        })
        .collect()
}

/// (median, p90, count) of some errors.
fn stats(mut v: Vec<f64>) -> (f64, f64, usize) {
    v.sort_by(f64::total_cmp);
    (percentile(&v, 0.5), percentile(&v, 0.9), v.len())
}

fn cell((m, p, n): (f64, f64, usize)) -> String {
    if n == 0 { format!("{:>19}", "-") } else { format!("{:>6.2}% {:>6.2}% {:>4}", 100.0 * m, 100.0 * p, n) }
}

/// The bucket table (median / p90 / count of the specular relative error), then the marginals.
fn report(kind: Kind, outcomes: &[Outcome]) -> String {
    let mut s = String::new();
    let spec =
        |f: &dyn Fn(&Outcome) -> bool| stats(outcomes.iter().filter(|o| f(o)).filter_map(|o| o.spec_err).collect());
    writeln!(s, "{kind:?}: specular relative error, median p90 count").unwrap();
    writeln!(
        s,
        "{:>14} {:>19} {:>19} {:>19} {:>19}",
        "", VIEW_BUCKET_NAMES[0], VIEW_BUCKET_NAMES[1], VIEW_BUCKET_NAMES[2], "all views"
    )
    .unwrap();
    for (a, name) in ALPHA_BUCKET_NAMES.iter().enumerate() {
        write!(s, "{name:>14}").unwrap();
        for v in 0..3 {
            write!(s, " {}", cell(spec(&|o| alpha_bucket(o.alpha) == a && view_bucket(o.theta_deg) == v))).unwrap();
        }
        writeln!(s, " {}", cell(spec(&|o| alpha_bucket(o.alpha) == a))).unwrap();
    }
    write!(s, "{:>14}", "all").unwrap();
    for v in 0..3 {
        write!(s, " {}", cell(spec(&|o| view_bucket(o.theta_deg) == v))).unwrap();
    }
    writeln!(s, " {}", cell(spec(&|_| true))).unwrap();
    writeln!(s, "  above the horizon {}   straddling {}", cell(spec(&|o| !o.straddles)), cell(spec(&|o| o.straddles)))
        .unwrap();
    writeln!(s, "  diffuse           {}", cell(stats(outcomes.iter().filter_map(|o| o.diff_err).collect()))).unwrap();
    if outcomes.iter().any(|o| o.polygon_err.is_some()) {
        writeln!(
            s,
            "  same light as a 64-gon, polygon path {}",
            cell(stats(outcomes.iter().filter_map(|o| o.polygon_err).collect()))
        )
        .unwrap();
    }
    if outcomes.iter().any(|o| o.side_only_err.is_some()) {
        writeln!(
            s,
            "  side only (ends left out) {}",
            cell(stats(outcomes.iter().filter_map(|o| o.side_only_err).collect()))
        )
        .unwrap();
    }
    let skipped = outcomes.iter().filter(|o| o.spec_err.is_none()).count();
    writeln!(s, "  skipped (reference < {FLOOR:e} or too noisy): {skipped} of {}", outcomes.len()).unwrap();
    s
}

#[test]
#[ignore]
fn shape_accuracy_tables() {
    for kind in KINDS {
        let outcomes = measure(kind, 900, 1 << 17, 0.01, 2026);
        println!("{}", report(kind, &outcomes));
    }
}

/// Measured bounds on a small set (90 configs per shape, 2^14 samples, seed 7): the overall
/// median and p90 of the specular relative error and the median of the diffuse one, each 1.5x
/// what was measured (in the comments), so a change that makes a shape clearly worse fails.
/// Disks, ellipses and spheres must also stay within 1.5x the error of the same light as a
/// 64-gon through the polygon path (measured ratio of medians 0.58 to 1.00): the shape methods
/// may not add much to the table's own error.
#[test]
fn shape_accuracy_within_measured_bounds() {
    let bounds = [
        // kind, spec median, spec p90, diffuse median (measured: 9.73%, 72.2%, 2.67% ...)
        (Kind::OpenTube, 0.146, 1.08, 0.040),
        (Kind::CappedTube, 0.206, 1.42, 0.030),   // 13.7%, 94.5%, 2.01%
        (Kind::Disk, 0.116, 1.40, 0.0030),        // 7.72%, 93.5%, 0.20%
        (Kind::Ellipse, 0.110, 1.46, 0.0023),     // 7.35%, 97.5%, 0.15%
        (Kind::Sphere, 0.153, 1.42, 0.0029),      // 10.2%, 94.7%, 0.19%
        (Kind::CloseSphere, 0.027, 0.37, 0.0036), // 1.77%, 25.0%, 0.24%
    ];
    let mut failures = Vec::new();
    for (kind, median, p90, diffuse) in bounds {
        let outcomes = measure(kind, 90, 1 << 14, 0.02, 7);
        let text = report(kind, &outcomes);
        println!("{text}");
        let (m, p, n) = stats(outcomes.iter().filter_map(|o| o.spec_err).collect());
        let (dm, _, _) = stats(outcomes.iter().filter_map(|o| o.diff_err).collect());
        assert!(n >= 45, "{kind:?}: only {n} configs compared");
        let (pm, _, pn) = stats(outcomes.iter().filter_map(|o| o.polygon_err).collect());
        if pn > 0 && m > 1.5 * pm {
            failures.push(format!("{kind:?}: median {m:.4} vs {pm:.4} for the same light as a polygon"));
        }
        if m > median || p > p90 || dm > diffuse {
            failures.push(format!("{kind:?}: median {m:.4} (bound {median}), p90 {p:.4} (bound {p90}), diffuse median {dm:.4} (bound {diffuse})"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn thin_tube_matches_the_line_integral_times_its_diameter() {
    // Ground truth of a thin tube (r = 1e-3, distance ~1.5) divided by 2 r against the line
    // integral: the thin-tube limit, with an O(r / h) ~ 1e-3 bias and the MC error.
    let table = LtcTable::ggx();
    let r = 1e-3;
    for (i, (p0, p1, alpha, theta)) in [
        (DVec3::new(-1.0, 0.3, 1.2), DVec3::new(0.8, -0.2, 1.6), 0.5, 30.0f64),
        (DVec3::new(-1.5, -0.5, 0.4), DVec3::new(-0.2, 0.6, 1.8), 0.15, 60.0),
        (DVec3::new(-1.0, 0.0, -0.3), DVec3::new(-0.5, 0.2, 1.5), 0.8, 75.0),
    ]
    .into_iter()
    .enumerate()
    {
        let view = DVec3::new(theta.to_radians().sin(), 0.0, theta.to_radians().cos());
        let lobe = SpecularLobe::new(table, alpha, 1.0, view);
        let tube = ReferenceShape::Tube { p0, p1, radius: r, caps: false };
        let truth = shape_reference(&tube, view, alpha, 1.0, 1 << 16, 40 + i as u64).unwrap();
        for (what, ours, est) in [
            ("diffuse", 2.0 * r * line_integral(p0, p1, glam::DMat3::IDENTITY), truth.diffuse),
            ("specular", 2.0 * r * lobe.albedo * line_integral(p0, p1, lobe.m_inv), truth.specular),
        ] {
            let specular_ltc_error = if what == "specular" { 0.1 } else { 0.0 };
            let bound = 4.5 * est.stderr + (2e-3 + specular_ltc_error) * est.mean;
            println!("{what} {i}: 2r x line {ours:.6e}, ground truth {:.6e} +- {:.1e}", est.mean, est.stderr);
            assert!((ours - est.mean).abs() < bound, "{what} {i}: {ours} vs {est:?}");
        }
    }
}
