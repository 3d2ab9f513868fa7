//! The reference's MIS specular estimator against polylight's LTC specular where the lobe is
//! closest to a cosine (alpha = 1, normal incidence), against closed forms, and against the
//! reference's other two estimators.
//!
//! At alpha = 1 and `V = N`, GGX has `D = 1/pi` and the height-correlated `G2 = 2 cos / (1 + cos)`,
//! so the lobe is `f cos = D G2 / (4 V.z) = cos / (2 pi (1 + cos))`: flatter than a cosine, with
//! albedo `1 - ln 2` and value `1 / (4 pi)` at the zenith. An LTC is a stretched cosine, so it
//! cannot be exact here: at the zenith its density is `D_ltc(N)` and the ratio of LTC to truth
//! for a tiny light there is `4 pi norm D_ltc(N)`, a few per cent below 1 (checked exactly). For
//! larger lights the errors partly cancel; the bound [`NEAR_COSINE_BOUND`] is measured.

use glam::DVec3;
use polylight::shade::SpecularLobe;
use polylight::{Ltc, LtcTable, Polygon, Sides, shade};
use polylight_reference::{Query, specular_brdf_sampling, specular_light_sampling, specular_mis};
use polylight_validation::accuracy::REFERENCE_FLOOR;
use polylight_validation::generate_configs;
use rayon::prelude::*;
use std::f64::consts::{LN_2, PI, TAU};

/// Largest relative LTC error for the lights of `near_cosine_lights` at alpha = 1, normal
/// incidence, measured with the shipped table: 3.5% (the small overhead triangle; the zenith
/// limit is 3.7%), set to 4%.
const NEAR_COSINE_BOUND: f64 = 0.04;

fn near_cosine_lights() -> Vec<(&'static str, Vec<DVec3>)> {
    let ring = |r: f64, z: f64| {
        (0..16)
            .map(|k| {
                let phi = k as f64 * TAU / 16.0;
                DVec3::new(r * phi.cos(), r * phi.sin(), z)
            })
            .collect()
    };
    vec![
        ("overhead 16-gon, 27 deg radius", ring(0.5, 1.0)),
        (
            "quad around 48 deg",
            vec![
                DVec3::new(0.8, -0.3, 1.0),
                DVec3::new(1.4, -0.3, 1.0),
                DVec3::new(1.4, 0.3, 1.0),
                DVec3::new(0.8, 0.3, 1.0),
            ],
        ),
        (
            "wall crossing the horizon",
            vec![
                DVec3::new(1.0, -1.0, -0.5),
                DVec3::new(1.0, 1.0, -0.5),
                DVec3::new(1.0, 1.0, 1.0),
                DVec3::new(1.0, -1.0, 1.0),
            ],
        ),
        (
            "huge quad",
            vec![
                DVec3::new(-1e3, -1e3, 1.0),
                DVec3::new(1e3, -1e3, 1.0),
                DVec3::new(1e3, 1e3, 1.0),
                DVec3::new(-1e3, 1e3, 1.0),
            ],
        ),
        (
            "small triangle near the zenith",
            vec![DVec3::new(0.3, 0.1, 2.0), DVec3::new(0.1, 0.3, 2.0), DVec3::new(0.0, 0.0, 2.0)],
        ),
    ]
}

#[test]
fn mis_and_ltc_agree_for_the_near_cosine_lobe() {
    let table = LtcTable::ggx();
    let mut worst = 0.0f64;
    let results: Vec<_> = near_cosine_lights()
        .into_par_iter()
        .enumerate()
        .map(|(i, (name, vertices))| {
            // Two-sided, so the winding does not matter.
            let q = Query { vertices: vertices.clone(), view: DVec3::Z, alpha: 1.0, f0: 1.0, two_sided: true };
            let r = specular_mis(&q, 1 << 22, 50 + i as u64).unwrap();
            let s = shade(table, 1.0, 1.0, DVec3::Z, &Polygon::new(&vertices).unwrap(), Sides::Two).specular;
            (name, r, s)
        })
        .collect();
    for (name, r, s) in results {
        let rel = s / r.mean - 1.0;
        worst = worst.max(rel.abs());
        println!("{name}: MIS {:.6e} +- {:.1e}, LTC {s:.6e}: {:+.3}%", r.mean, r.stderr, 100.0 * rel);
        assert!(
            (s - r.mean).abs() <= 4.0 * r.stderr + NEAR_COSINE_BOUND * r.mean,
            "{name}: LTC {s:.6e} vs MIS {:.6e} +- {:.1e} ({:+.3}%, bound {}%)",
            r.mean,
            r.stderr,
            100.0 * rel,
            100.0 * NEAR_COSINE_BOUND
        );
        if name == "huge quad" {
            // The exact albedo of the lobe, 1 - ln 2, less what the finite quad misses (the lobe
            // within 1e-3 rad of the horizon: below 1e-6).
            let exact = 1.0 - LN_2;
            assert!(
                (r.mean - exact).abs() <= 4.0 * r.stderr + 1e-6,
                "MIS furnace {:.6} vs 1 - ln 2 = {exact:.6}",
                r.mean
            );
            // The table's norm at (roughness 1, normal incidence) is that albedo too.
            let norm = f64::from(table.lookup(1.0, 1.0).norm);
            assert!((norm - exact).abs() <= 1e-4, "table norm {norm:.6} vs 1 - ln 2 = {exact:.6}");
        }
    }
    println!("worst relative LTC error at alpha = 1, normal incidence: {:.3}%", 100.0 * worst);
}

#[test]
fn tiny_light_at_the_zenith_has_the_predicted_ltc_deficit() {
    let table = LtcTable::ggx();
    let lobe = SpecularLobe::new(table, 1.0, 1.0, DVec3::Z);
    let d_zenith = Ltc::from_m_inv(lobe.m_inv).unwrap().eval(DVec3::Z);
    // LTC / truth for a light shrinking onto the zenith.
    let predicted = 4.0 * PI * lobe.albedo * d_zenith;
    // Square of half-side h at height 1: solid angle 4 asin(h^2 / (1 + h^2)); the lobe varies by
    // O(h^2) over it.
    let h: f64 = 1e-3;
    let omega = 4.0 * (h * h / (1.0 + h * h)).asin();
    let truth = omega / (4.0 * PI);
    let vertices = vec![DVec3::new(-h, -h, 1.0), DVec3::new(-h, h, 1.0), DVec3::new(h, h, 1.0), DVec3::new(h, -h, 1.0)];
    let q = Query { vertices: vertices.clone(), view: DVec3::Z, alpha: 1.0, f0: 1.0, two_sided: false };
    let r = specular_mis(&q, 1 << 16, 3).unwrap();
    let s = shade(table, 1.0, 1.0, DVec3::Z, &Polygon::new(&vertices).unwrap(), Sides::One).specular;
    println!(
        "zenith: truth {truth:.9e}, MIS {:.9e} +- {:.1e}, LTC {s:.9e}; LTC / truth {:.6} (predicted {predicted:.6})",
        r.mean,
        r.stderr,
        s / truth
    );
    assert!((r.mean - truth).abs() <= 4.0 * r.stderr + 1e-5 * truth, "MIS {:.9e} vs closed form {truth:.9e}", r.mean);
    assert!((s / truth - predicted).abs() <= 1e-5, "LTC / truth {:.6} vs predicted {predicted:.6}", s / truth);
    assert!((0.9..1.0).contains(&predicted), "zenith ratio {predicted}");
}

#[test]
fn reference_estimators_agree_within_their_standard_errors() {
    // BRDF sampling, light sampling and MIS estimate the same integral: their differences must
    // be consistent with their standard errors (this is what makes the MIS stderr, used to skip
    // noisy configs and to bound the noise in the accuracy test, meaningful).
    let configs: Vec<_> = generate_configs(60, 5).into_iter().filter(|c| !c.placement.is_dark()).take(40).collect();
    let worst = configs
        .par_iter()
        .map(|c| {
            let q = c.query();
            let n = 1 << 17;
            let m = specular_mis(&q, n, 1).unwrap();
            if m.mean < REFERENCE_FLOOR {
                // As in the accuracy test: too small to matter, and a single technique may then
                // see no hit at all (mean and stderr 0), which a z-test cannot judge.
                return 0.0;
            }
            let b = specular_brdf_sampling(&q, 4 * n, 2).unwrap();
            let l = specular_light_sampling(&q, 4 * n, 3).unwrap();
            let z = |a: polylight_reference::Estimate, b: polylight_reference::Estimate| {
                let s = (a.stderr * a.stderr + b.stderr * b.stderr).sqrt();
                if s == 0.0 { if a.mean == b.mean { 0.0 } else { f64::INFINITY } } else { (a.mean - b.mean).abs() / s }
            };
            let (zb, zl) = (z(m, b), z(m, l));
            assert!(zb <= 5.0 && zl <= 5.0, "{c}: MIS {m:?}, BRDF {b:?} (z {zb:.2}), light {l:?} (z {zl:.2})");
            zb.max(zl)
        })
        .reduce(|| 0.0, f64::max);
    println!("largest z between MIS and the single-technique estimators over {} configs: {worst:.2}", configs.len());
}
