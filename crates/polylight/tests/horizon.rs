//! The sphere approximation (`polylight::horizon`): the closed-form clipped cap against Monte
//! Carlo over the cap, the table against the closed form, and the approximation's error against
//! exact clipping for polygons (measured, printed with `--nocapture`).

use glam::{DMat3, DVec3};
use polylight::horizon::{SphereTable, clipped_cap_form_factor, sphere_form_factor, transformed_sphere_form_factor};
use polylight::polygon::{form_factor, vector_form_factor_of};
use polylight::{Polygon, Sides};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

/// Uniform cone sampling about `axis`: an estimator of `(1/pi) ∫_cap max(0, w.z) dw` that
/// shares nothing with the closed form. Returns (mean, standard error).
fn cap_monte_carlo(axis: DVec3, sin2_sigma: f64, samples: usize, rng: &mut Pcg64) -> (f64, f64) {
    let cos_sigma = (1.0 - sin2_sigma).sqrt();
    let solid_angle = 2.0 * PI * (1.0 - cos_sigma);
    let (t1, t2) = axis.any_orthonormal_pair();
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..samples {
        let cos_a = 1.0 - rng.random::<f64>() * (1.0 - cos_sigma);
        let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
        let phi = 2.0 * PI * rng.random::<f64>();
        let w = t1 * (sin_a * phi.cos()) + t2 * (sin_a * phi.sin()) + axis * cos_a;
        let x = solid_angle * w.z.max(0.0) / PI;
        sum += x;
        sum2 += x * x;
    }
    let n = samples as f64;
    let mean = sum / n;
    (mean, ((sum2 / n - mean * mean).max(0.0) / n).sqrt())
}

#[test]
fn closed_form_cap_matches_monte_carlo() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut worst_sigmas = 0.0f64;
    let mut straddling = 0;
    for &theta_deg in &[0.0, 20.0, 45.0, 70.0, 85.0, 90.0, 95.0, 110.0, 135.0, 170.0] {
        for &sigma_deg in &[1.0, 10.0, 30.0, 50.0, 70.0, 89.0] {
            let (theta, sigma) = (f64::to_radians(theta_deg), f64::to_radians(sigma_deg));
            let sin2_sigma = sigma.sin().powi(2);
            let axis = DVec3::new(theta.sin(), 0.0, theta.cos());
            let closed = clipped_cap_form_factor(theta.cos(), sin2_sigma);
            let (mc, stderr) = cap_monte_carlo(axis, sin2_sigma, 1 << 18, &mut rng);
            straddling += usize::from((theta - PI / 2.0).abs() < sigma);
            let sigmas = (closed - mc).abs() / stderr.max(1e-300);
            if mc == 0.0 {
                assert_eq!(closed, 0.0, "theta {theta_deg} sigma {sigma_deg}");
                continue;
            }
            // 60 cases: a 5-sigma deviation has probability 6e-7 each.
            assert!(sigmas < 5.0, "theta {theta_deg} sigma {sigma_deg}: closed {closed}, MC {mc} +- {stderr}");
            worst_sigmas = worst_sigmas.max(sigmas);
        }
    }
    assert!(straddling >= 15, "the cases must exercise the straddling branch ({straddling})");
    println!("clipped cap vs Monte Carlo: worst deviation {worst_sigmas:.2} standard errors");
}

#[test]
fn closed_form_limits() {
    // The hemisphere cap centred on the normal is the whole hemisphere: 1; on the horizon: 1/2.
    assert!((clipped_cap_form_factor(1.0, 1.0) - 1.0).abs() < 1e-15);
    assert!((clipped_cap_form_factor(0.0, 1.0) - 0.5).abs() < 1e-15);
    assert_eq!(clipped_cap_form_factor(-1.0, 1.0), 0.0);
    // Continuity at the branch boundary cos^2 theta = sin^2 sigma (the cap touching the horizon).
    let sigma = 0.4f64;
    let touching = std::f64::consts::FRAC_PI_2 - sigma;
    for eps in [1e-6, -1e-6] {
        let inside = clipped_cap_form_factor((touching + eps).cos(), sigma.sin().powi(2));
        let above = sigma.sin().powi(2) * touching.cos();
        assert!((inside - above).abs() < 1e-5, "{inside} vs {above}");
    }
    // Bad input is finite.
    for (z, len) in [(f64::NAN, 0.5), (0.3, f64::NAN), (2.0, 3.0), (-5.0, -1.0)] {
        let v = clipped_cap_form_factor(z, len);
        assert!(v.is_finite() && (0.0..=1.0).contains(&v), "{z} {len}: {v}");
    }
    assert_eq!(sphere_form_factor(DVec3::ZERO), 0.0);
    assert_eq!(sphere_form_factor(DVec3::splat(f64::NAN)), 0.0);
}

#[test]
fn table_matches_the_closed_form() {
    let table = SphereTable::new(64);
    // At the grid points the table is the closed form up to f32 storage.
    for j in 1..64 {
        for i in 0..64 {
            let (z, len) = (2.0 * i as f64 / 63.0 - 1.0, j as f64 / 63.0);
            let f = len * DVec3::new((1.0 - z * z).max(0.0).sqrt(), 0.0, z);
            let want = clipped_cap_form_factor(z, len);
            let got = table.form_factor(f);
            assert!((got - want).abs() <= 1e-7 * want.max(1e-3), "cell ({i}, {j}): {got} vs {want}");
        }
    }
    // Between grid points: bilinear interpolation error, measured over a fine grid.
    let (mut worst, mut at, mut worst_below_09) = (0.0f64, (0.0, 0.0), 0.0f64);
    let mut errors = Vec::new();
    for j in 0..=500 {
        for i in 0..=500 {
            let (z, len) = (2.0 * i as f64 / 500.0 - 1.0, j as f64 / 500.0);
            let f = len * DVec3::new((1.0 - z * z).max(0.0).sqrt(), 0.0, z);
            let error = (table.form_factor(f) - clipped_cap_form_factor(z, len)).abs();
            errors.push(error);
            if len <= 0.9 {
                worst_below_09 = worst_below_09.max(error);
            }
            if error > worst {
                (worst, at) = (error, (z, len));
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    println!(
        "64x64 sphere table: absolute interpolation error median {:.1e}, p99 {:.1e}, worst {worst:.2e} at z {:.3}, len {:.3}; worst for len <= 0.9: {worst_below_09:.2e}",
        errors[errors.len() / 2],
        errors[errors.len() * 99 / 100],
        at.0,
        at.1
    );
    // Near len = 1 (a cap of nearly a hemisphere) the form factor has a square-root term,
    // sqrt(1 - len) through x = sqrt(1/len - 1): linear interpolation over the last cell,
    // width h = 1/63, errs by up to sqrt(h)/4 = 0.031 times its coefficient. Elsewhere the
    // function is smooth and the error second order in h: measured 2.8e-4 for len <= 0.9,
    // guarded at 1e-3 (a table off by one cell, or a wrong uv mapping, errs by 1e-2 and more).
    assert!(worst < 0.031, "{worst}");
    assert!(worst_below_09 < 1e-3, "{worst_below_09}");
}

fn random_quad(rng: &mut Pcg64) -> Option<Polygon> {
    let centre = DVec3::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-1.0..2.0));
    let normal = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
        .try_normalize()?;
    let (t1, t2) = normal.any_orthonormal_pair();
    let (w, h) = (rng.random_range(0.1..1.5), rng.random_range(0.1..1.5));
    let corners = [(-w, -h), (w, -h), (w, h), (-w, h)].map(|(a, b)| centre + t1 * a + t2 * b);
    Polygon::new(&corners).ok()
}

#[test]
fn sphere_approximation_against_exact_clipping() {
    let mut rng = Pcg64::seed_from_u64(11);
    let (mut above_equal, mut straddling_errors, mut below_leaks, mut below) = (0, Vec::new(), Vec::new(), 0);
    for _ in 0..20_000 {
        let Some(quad) = random_quad(&mut rng) else { continue };
        let exact = form_factor(&quad, Sides::Two);
        let sphere = transformed_sphere_form_factor(&quad, Sides::Two, DMat3::IDENTITY);
        assert!(sphere.is_finite() && (0.0..=1.0).contains(&sphere));
        let Some(f) = vector_form_factor_of(&quad, Sides::Two, DMat3::IDENTITY) else { continue };
        let zs: Vec<f64> = quad.vertices().iter().map(|v| v.z).collect();
        let len = f.length();
        let cap_above = f.z > 0.0 && (f.z / len).powi(2) >= len;
        if zs.iter().all(|&z| z > 0.0) && cap_above {
            assert!((sphere - exact).abs() <= 1e-12 + 1e-9 * exact, "{sphere} vs {exact}");
            above_equal += 1;
        } else if zs.iter().all(|&z| z <= 0.0) {
            below += 1;
            below_leaks.push(sphere);
        } else if exact > 1e-3 {
            straddling_errors.push((sphere - exact).abs() / exact);
        }
    }
    let stats = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[v.len() * 9 / 10], v[v.len() - 1])
    };
    let (median, p90, max) = stats(&mut straddling_errors);
    let (leak_median, leak_p90, leak_max) = stats(&mut below_leaks);
    println!(
        "sphere approximation, quads: {above_equal} above (exact); {} straddling: relative error median {median:.3}, p90 {p90:.3}, max {max:.3}; {below} below the horizon: leaked form factor median {leak_median:.2e}, p90 {leak_p90:.2e}, max {leak_max:.3}",
        straddling_errors.len()
    );
    assert!(above_equal > 1000 && straddling_errors.len() > 1000 && below > 1000);
    // It is an approximation, not a different quantity: most straddling lights within 25%.
    assert!(median < 0.25, "median {median}");
}
