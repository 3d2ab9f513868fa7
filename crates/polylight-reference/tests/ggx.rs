//! GGX distribution, VNDF density and VNDF sampler checks.

mod common;

use common::{chi2_sf, chi2_test, gamma_q, integrate, view_deg};
use glam::DVec3;
use polylight_reference::ggx;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

fn dir(mu: f64, phi: f64) -> DVec3 {
    let s = (1.0 - mu * mu).max(0.0).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), mu)
}

#[test]
fn incomplete_gamma_known_values() {
    // Q(1, x) = exp(-x); chi-square with 2 dof: exp(-x/2).
    for &x in &[0.1, 1.0, 5.0, 30.0] {
        let q = gamma_q(1.0, x);
        assert!((q - (-x).exp()).abs() < 1e-14, "Q(1,{x}) = {q}");
    }
    // Tabulated chi-square critical values (upper tail).
    let table = [
        (3.841_458_820_694_124, 1.0, 0.05),
        (18.307_038_053_275_146, 10.0, 0.05),
        (6.634_896_601_021_214, 1.0, 0.01),
        (135.806_723_499_530_6, 100.0, 0.01),
        (1.610_307_986_962_473_5, 5.0, 0.9),
    ];
    for (x, dof, p) in table {
        let sf = chi2_sf(x, dof);
        assert!((sf - p).abs() < 1e-9, "chi2 sf({x}, {dof}) = {sf}, expected {p}");
    }
}

/// \int D(m) m.z dm = 1 over the hemisphere (projected-area normalisation).
#[test]
fn ndf_projected_area_is_one() {
    for &alpha in &[1e-4, 2e-3, 0.02, 0.05, 0.2, 0.5, 1.0] {
        // Isotropic: 2 pi \int_0^1 D(mu) mu dmu; the peak sits at mu = 1.
        let f = |mu: f64| ggx::ndf(alpha, dir(mu, 0.0)) * mu;
        let breaks: Vec<f64> = (1..12).map(|k| 1.0 - (alpha * alpha) * 4f64.powi(k - 6)).collect();
        let total = 2.0 * PI * integrate(f, 0.0, 1.0, 1e-12, &breaks);
        assert!((total - 1.0).abs() < 1e-9, "alpha {alpha}: \\int D cos = {total}");
    }
}

/// \int D_V(H) dH = 1 over the hemisphere and \int pdf(L) dL = 1 over the
/// sphere (the reflection Jacobian included), including grazing views.
#[test]
fn vndf_densities_integrate_to_one() {
    for &(alpha, deg) in &[(0.05, 80.0), (0.05, 0.0), (0.3, 45.0), (1.0, 80.0), (0.02, 60.0), (0.7, 89.0)] {
        let v = view_deg(deg);
        // Visible normals, in (mu_h, phi_h); max(0, V.H) has a kink at
        // cos(phi) = -mu v.z / (sin(theta_h) v.x), passed as break points.
        let h_total = integrate(
            |mu| integrate(|phi| ggx::vndf_pdf(alpha, v, dir(mu, phi)), 0.0, 2.0 * PI, 1e-12, &terminator(v, mu)),
            0.0,
            1.0,
            1e-11,
            &[1.0 - alpha * alpha, 1.0 - 0.1 * alpha * alpha],
        );
        assert!((h_total - 1.0).abs() < 1e-9, "alpha {alpha} view {deg}: \\int D_V = {h_total}");
        // Reflected directions, whole sphere; the mirror direction is at
        // mu = v.z, phi = pi, and D(H) jumps to 0 where H.z = 0, i.e. on
        // the circle mu = -v.z (a jump for alpha = 1).
        let l_total = integrate(
            |mu| {
                integrate(
                    |phi| ggx::reflected_pdf(alpha, v, dir(mu, phi)),
                    0.0,
                    2.0 * PI,
                    1e-12,
                    &[PI - 4.0 * alpha, PI, PI + 4.0 * alpha],
                )
            },
            -1.0,
            1.0,
            1e-11,
            &[v.z - 2.0 * alpha, v.z, v.z + 2.0 * alpha, 0.0, -v.z],
        );
        assert!((l_total - 1.0).abs() < 1e-9, "alpha {alpha} view {deg}: \\int pdf(L) = {l_total}");
    }
}

/// Expected cell probabilities by nested adaptive quadrature over each
/// cell; `kinks(mu)` lists the azimuths where the pdf has a kink at cosine
/// `mu`, `mu_kinks(phi0, phi1)` the cosines where a kink crosses the
/// cell's azimuth edges (so that thin visible slivers are not missed).
fn cell_probabilities(
    mu_edges: &[f64],
    n_phi: usize,
    pdf: impl Fn(DVec3) -> f64,
    kinks: impl Fn(f64) -> Vec<f64>,
    mu_kinks: impl Fn(f64, f64) -> Vec<f64>,
) -> Vec<f64> {
    let mut probs = Vec::with_capacity((mu_edges.len() - 1) * n_phi);
    for m in mu_edges.windows(2) {
        for j in 0..n_phi {
            let p0 = 2.0 * PI * j as f64 / n_phi as f64;
            let p1 = 2.0 * PI * (j + 1) as f64 / n_phi as f64;
            let inner = |mu: f64| integrate(|phi| pdf(dir(mu, phi)), p0, p1, 1e-9, &kinks(mu));
            probs.push(integrate(inner, m[0], m[1], 1e-9, &mu_kinks(p0, p1)));
        }
    }
    probs
}

/// Cosines of the terminator V.H = 0 at the azimuths `phis`.
fn terminator_mu(v: DVec3, phis: &[f64]) -> Vec<f64> {
    phis.iter()
        .filter_map(|&phi| {
            let c = v.x * phi.cos();
            // s cos(phi) v.x + mu v.z = 0  =>  tan(theta) = -v.z / (v.x cos(phi)).
            (c < 0.0).then(|| (-v.z / c).atan().cos())
        })
        .collect()
}

/// Azimuths where max(0, V.H) has its kink, for H at cosine `mu`.
fn terminator(v: DVec3, mu: f64) -> Vec<f64> {
    let s = (1.0 - mu * mu).max(0.0).sqrt();
    let c = -mu * v.z / (s * v.x);
    if c.abs() < 1.0 { vec![c.acos(), 2.0 * PI - c.acos()] } else { vec![] }
}

fn cell_of(mu_edges: &[f64], n_phi: usize, d: DVec3) -> Option<usize> {
    let mu = d.z.clamp(-1.0, 1.0);
    let i = mu_edges.partition_point(|&e| e <= mu).checked_sub(1)?;
    let i = i.min(mu_edges.len() - 2);
    let mut phi = d.y.atan2(d.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let j = ((phi / (2.0 * PI) * n_phi as f64) as usize).min(n_phi - 1);
    Some(i * n_phi + j)
}

/// Chi-square goodness-of-fit of the VNDF sampler (H) and of the reflected
/// direction (L) against their densities; Sidak-corrected 1% overall.
#[test]
fn vndf_sampler_chi_square() {
    const N: usize = 1_000_000;
    let configs = [(0.05, 80.0), (0.05, 0.0), (0.3, 45.0), (1.0, 80.0), (0.02, 60.0)];
    let tests = 2 * configs.len();
    let level = 1.0 - 0.99f64.powf(1.0 / tests as f64);
    let mut failures = Vec::new();
    for (k, &(alpha, deg)) in configs.iter().enumerate() {
        let v = view_deg(deg);
        // H: cos(theta_h) edges at equal quantiles of the NDF's projected
        // distribution, xi = tan^2 / (alpha^2 + tan^2) [Walter07 Eq. 35],
        // so the cells resolve the peak even for alpha = 0.02.
        let n_mu = 24;
        let h_edges: Vec<f64> = (0..=n_mu)
            .map(|i| {
                let xi = i as f64 / n_mu as f64;
                if i == n_mu { 1.0 } else { 1.0 / (1.0 + alpha * alpha * xi / (1.0 - xi)).sqrt() }
            })
            .rev()
            .collect();
        let mut h_edges = h_edges;
        h_edges[0] = 0.0;
        // L: uniform in cos(theta_l) over the whole sphere, plus an edge at
        // mu = -v.z where D(H) jumps (H.z = 0), so cell integrals stay accurate.
        let mut l_edges: Vec<f64> = (0..=40).map(|i| -1.0 + 2.0 * i as f64 / 40.0).collect();
        l_edges.push(-v.z);
        l_edges.sort_by(f64::total_cmp);
        l_edges.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
        let n_phi = 32;
        let ph = cell_probabilities(
            &h_edges,
            n_phi,
            |h| ggx::vndf_pdf(alpha, v, h),
            |mu| terminator(v, mu),
            |p0, p1| terminator_mu(v, &[p0, p1]),
        );
        let pl = cell_probabilities(&l_edges, n_phi, |l| ggx::reflected_pdf(alpha, v, l), |_| vec![], |_, _| vec![]);
        let mut oh = vec![0.0; ph.len()];
        let mut ol = vec![0.0; pl.len()];
        let mut rng = Pcg64::seed_from_u64(1000 + k as u64);
        for _ in 0..N {
            let h = ggx::sample_vndf(alpha, v, rng.random(), rng.random());
            if let Some(c) = cell_of(&h_edges, n_phi, h) {
                oh[c] += 1.0;
            }
            // Independent stream for L (fresh H).
            let h2 = ggx::sample_vndf(alpha, v, rng.random(), rng.random());
            if let Some(c) = cell_of(&l_edges, n_phi, ggx::reflect(v, h2)) {
                ol[c] += 1.0;
            }
        }
        for (what, obs, probs) in [("H", &oh, &ph), ("L", &ol, &pl)] {
            let total_p: f64 = probs.iter().sum();
            assert!(
                (total_p - 1.0).abs() < 1e-7,
                "{what} alpha {alpha} view {deg}: cell probabilities sum to {total_p}"
            );
            let expected: Vec<f64> = probs.iter().map(|p| p * N as f64).collect();
            match chi2_test(obs, &expected) {
                Ok((stat, dof, p)) => {
                    println!("{what} alpha {alpha} view {deg}: chi2 {stat:.1} dof {dof} p {p:.4}");
                    if p < level {
                        failures.push(format!(
                            "{what} alpha {alpha} view {deg}: chi2 {stat:.1}, dof {dof}, p {p:.3e} < {level:.3e}"
                        ));
                    }
                }
                Err(e) => failures.push(format!("{what} alpha {alpha} view {deg}: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "chi-square failures:\n{}", failures.join("\n"));
}

/// The chi-square test has power: a sampler with a slightly wrong alpha is
/// rejected.
#[test]
fn chi_square_rejects_a_wrong_sampler() {
    const N: usize = 200_000;
    let (alpha, v) = (0.3, view_deg(45.0));
    let edges: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
    let n_phi = 16;
    let probs = cell_probabilities(
        &edges,
        n_phi,
        |h| ggx::vndf_pdf(alpha, v, h),
        |mu| terminator(v, mu),
        |p0, p1| terminator_mu(v, &[p0, p1]),
    );
    let expected: Vec<f64> = probs.iter().map(|p| p * N as f64).collect();
    let mut obs = vec![0.0; probs.len()];
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..N {
        let h = ggx::sample_vndf(alpha * 1.05, v, rng.random(), rng.random());
        obs[cell_of(&edges, n_phi, h).unwrap()] += 1.0;
    }
    let (stat, dof, p) = chi2_test(&obs, &expected).unwrap();
    assert!(p < 1e-6, "wrong sampler not rejected: chi2 {stat} dof {dof} p {p}");
}

/// The lobe, masking and Fresnel agree with the textbook formulas written
/// out independently here (tan-based Lambda, unnormalised-H-free D).
#[test]
fn brdf_matches_textbook_formulas() {
    let textbook_d = |alpha: f64, m: DVec3| {
        let a2 = alpha * alpha;
        let k = m.z * m.z * (a2 - 1.0) + 1.0;
        a2 / (PI * k * k)
    };
    let textbook_lambda = |alpha: f64, w: DVec3| {
        let t = w.z.acos().tan();
        (-1.0 + (1.0 + alpha * alpha * t * t).sqrt()) / 2.0
    };
    let mut checked = 0;
    for &alpha in &[0.01, 0.1, 0.5, 1.0] {
        for &vdeg in &[0.0, 30.0, 70.0, 88.0] {
            let v = view_deg(vdeg);
            for &(ldeg, phi) in &[(10.0, 3.0), (45.0, 2.0), (60.0, PI), (85.0, 0.5)] {
                let lt: f64 = f64::to_radians(ldeg);
                let l = DVec3::new(lt.sin() * f64::cos(phi), lt.sin() * f64::sin(phi), lt.cos());
                let h = (v + l).normalize();
                let g2 = 1.0 / (1.0 + textbook_lambda(alpha, v) + textbook_lambda(alpha, l));
                let expected = textbook_d(alpha, h) * g2 / (4.0 * v.z);
                let got = ggx::lobe_cos(alpha, v, l);
                assert!(
                    (got - expected).abs() <= 1e-10 * expected,
                    "alpha {alpha} V {vdeg} L {ldeg}/{phi}: {got} vs {expected}"
                );
                let vh: f64 = v.dot(h);
                let f = 0.04 + 0.96 * (1.0 - vh).powi(5);
                assert!((ggx::fresnel_schlick(0.04, vh) - f).abs() < 1e-15);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 64);
    // Known values: F(V.H = 0.5) = 0.04 + 0.96 / 32 = 0.07; F(1) = f0; F(0) = 1.
    assert!((ggx::fresnel_schlick(0.04, 0.5) - 0.07).abs() < 1e-15);
    assert_eq!(ggx::fresnel_schlick(0.25, 1.0), 0.25);
    assert_eq!(ggx::fresnel_schlick(0.25, 0.0), 1.0);
    // Lobe is zero below the horizon.
    assert_eq!(ggx::lobe_cos(0.5, view_deg(30.0), DVec3::new(0.6, 0.0, -0.8)), 0.0);
}
