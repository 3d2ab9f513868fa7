//! GGX: normalisation of D and of the sampling densities, Smith Lambda/G1/G2 against hand
//! values, reciprocity, the white furnace, and chi-square tests of `sample_l` against `pdf_l`.
//! Also the self-tests of the chi-square harness in `common` (it is used here first).

mod common;

use common::{
    Chi2Config, assert_chi2_accepts, assert_chi2_rejects, chi2_p_value, chi2_test, composite, gamma_q, gauss_legendre,
    graded_breaks, integrate_sphere, ln_gamma,
};
use glam::{DMat3, DVec2, DVec3};
use polylight::brdf::{Ggx, schlick_weight};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2, TAU};

fn view(theta_deg: f64) -> DVec3 {
    let t = theta_deg.to_radians();
    DVec3::new(t.sin(), 0.0, t.cos())
}

// ------------------------------------------------------------------------------------------
// The harness itself
// ------------------------------------------------------------------------------------------

#[test]
fn harness_ln_gamma_matches_factorials_and_sqrt_pi() {
    let mut factorial: f64 = 1.0;
    for n in 1..=30u32 {
        // Gamma(n) = (n - 1)!
        let got = ln_gamma(f64::from(n));
        assert!(
            (got - factorial.ln()).abs() <= 1e-13 * factorial.ln().abs().max(1.0),
            "ln Gamma({n}) = {got}, want {}",
            factorial.ln()
        );
        factorial *= f64::from(n);
    }
    let half = ln_gamma(0.5);
    assert!((half - PI.sqrt().ln()).abs() < 1e-14, "ln Gamma(1/2) = {half}, want {}", PI.sqrt().ln());
}

#[test]
fn harness_gamma_q_matches_closed_form_for_integer_a() {
    // Q(n, x) = exp(-x) sum_{k<n} x^k / k!, exercising both the series (x < a + 1) and the
    // continued fraction (x > a + 1).
    for n in [1u32, 2, 5, 30, 120] {
        for x in [0.01, 0.5, 1.0, f64::from(n) - 0.5, f64::from(n) + 2.0, 2.0 * f64::from(n) + 10.0] {
            if x <= 0.0 {
                continue;
            }
            let (mut term, mut sum) = (1.0, 1.0);
            for k in 1..n {
                term *= x / f64::from(k);
                sum += term;
            }
            let want = (-x).exp() * sum;
            let got = gamma_q(f64::from(n), x);
            assert!((got - want).abs() <= 1e-12 * want.max(1e-300) + 1e-15, "Q({n}, {x}) = {got:e}, want {want:e}");
        }
    }
    assert_eq!(gamma_q(3.0, 0.0), 1.0);
}

#[test]
fn harness_chi2_p_value_matches_published_critical_values() {
    // Upper 5% and 1% points of chi-square (Abramowitz and Stegun table 26.8, 6 digits).
    for (dof, x, p) in [
        (1, 3.841_459, 0.05),
        (1, 6.634_897, 0.01),
        (2, 5.991_465, 0.05),
        (10, 18.307_04, 0.05),
        (30, 50.892_18, 0.01),
        (100, 124.342_1, 0.05),
    ] {
        let got = chi2_p_value(x, dof);
        assert!((got - p).abs() < 2e-6, "P(chi2_{dof} > {x}) = {got}, want {p}");
    }
}

/// The harness has power: a sampler of alpha = 0.3 tested against the pdf of alpha = 0.33
/// (a 10% error) must be rejected, and so must a pdf with the lobe's azimuth mirrored.
#[test]
fn harness_detects_wrong_pdf() {
    let v = view(45.0);
    let (right, wrong) = (Ggx::new(0.3), Ggx::new(0.33));
    let out =
        chi2_test(&ggx_config(0.3, 45.0, 200_000, 99), |u| right.sample_l(v, u).normalize(), |l| wrong.pdf_l(v, l));
    println!(
        "negative control (alpha 0.33 pdf): statistic {:.0}, dof {}, p {:.2e}",
        out.statistic, out.dof, out.p_value
    );
    assert_chi2_rejects("alpha 0.3 sampler vs alpha 0.33 pdf", &out);
    let mirrored = chi2_test(
        &ggx_config(0.3, 45.0, 200_000, 98),
        |u| right.sample_l(v, u).normalize(),
        |l| right.pdf_l(v, DVec3::new(-l.x, l.y, l.z)),
    );
    assert_chi2_rejects("sampler vs mirrored pdf", &mirrored);
}

// ------------------------------------------------------------------------------------------
// Hand values
// ------------------------------------------------------------------------------------------

#[test]
fn d_hand_values() {
    // D(z) = 1 / (pi alpha^2); alpha = 1 is uniform, 1 / pi. (alpha = 0.5 keeps every step of
    // D exact; small alphas are the subject of `d_is_accurate_near_a_narrow_peak`.)
    for alpha in [0.5, 1.0] {
        let got = Ggx::new(alpha).d(DVec3::Z);
        let want = 1.0 / (PI * alpha * alpha);
        assert!((got - want).abs() <= 2.0 * f64::EPSILON * want, "alpha {alpha}: D(z) = {got}, want {want}");
    }
    for m in [DVec3::new(0.6, 0.0, 0.8), DVec3::new(0.0, 0.99f64.sqrt(), 0.1), DVec3::new(-0.48, 0.6, 0.64)] {
        let got = Ggx::new(1.0).d(m);
        assert!((got - 1.0 / PI).abs() <= 2.0 * f64::EPSILON / PI, "alpha 1: D({m:?}) = {got}, want 1/pi");
    }
    // alpha = 0.5 at theta = 60 deg: 0.25 / (pi (0.25 * (0.25 - 1) + 1)^2) = 0.25 / (pi 0.8125^2).
    let got = Ggx::new(0.5).d(DVec3::new(0.75f64.sqrt(), 0.0, 0.5));
    let want = 0.25 / (PI * 0.8125 * 0.8125);
    assert!((got - want).abs() <= 4.0 * f64::EPSILON * want, "D = {got}, want {want}");
    // Zero at and below the horizon.
    assert_eq!(Ggx::new(0.5).d(DVec3::X), 0.0);
    assert_eq!(Ggx::new(0.5).d(DVec3::new(0.0, 0.6, -0.8)), 0.0);
}

/// D near the peak of a narrow lobe, where `D = alpha^2 / (pi t^2)` with
/// `t = sin^2 theta + alpha^2 cos^2 theta`, computed here without cancellation from the
/// exact `sin theta` of the unit vector. Written as `1 + m.z^2 (alpha^2 - 1)`, `t` cancels
/// from 1 down to about alpha^2, which costs a relative error of about `eps / alpha^2` in `t`
/// (2e-8 at `ALPHA_MIN`): that is a defect of the formula, not of the input.
#[test]
fn d_is_accurate_near_a_narrow_peak() {
    let mut worst: f64 = 0.0;
    for alpha in [Ggx::ALPHA_MIN, 1e-3, 1e-2] {
        let g = Ggx::new(alpha);
        for k in 0..=20 {
            // theta from 0 to 3 alpha.
            let theta = 3.0 * alpha * f64::from(k) / 20.0;
            let (s, c) = theta.sin_cos();
            let m = DVec3::new(s, 0.0, c);
            let t = m.x * m.x + alpha * alpha * m.z * m.z;
            let want = alpha * alpha / (PI * t * t);
            let got = g.d(m);
            let err = (got - want).abs() / want;
            worst = worst.max(err);
            assert!(
                err <= 16.0 * f64::EPSILON,
                "alpha {alpha}, theta {theta:e}: D = {got:.17e}, want {want:.17e} (relative error {err:.1e})"
            );
        }
    }
    println!("D near the peak: worst relative error {worst:.1e}");
}

#[test]
fn lambda_g1_g2_hand_values() {
    let at = |deg: f64| view(deg);
    // alpha = 1, theta = 45 deg: tan = 1, Lambda = (sqrt 2 - 1) / 2, G1 = 2 (sqrt 2 - 1).
    let g = Ggx::new(1.0);
    let cases = [
        ("Lambda(alpha 1, 45 deg)", g.lambda(at(45.0)), (SQRT_2 - 1.0) / 2.0),
        ("G1(alpha 1, 45 deg)", g.g1(at(45.0)), 2.0 * (SQRT_2 - 1.0)),
        // tan^2 60 = 3: Lambda = (sqrt(1 + 3) - 1) / 2 = 1/2.
        ("Lambda(alpha 1, 60 deg)", g.lambda(at(60.0)), 0.5),
        // G2 = 1 / (1 + (sqrt 2 - 1)/2 + 1/2) = 2 - sqrt 2.
        ("G2(alpha 1, 45 deg, 60 deg)", g.g2(at(45.0), at(60.0)), 2.0 - SQRT_2),
        // alpha = 0.5 at 60 deg: alpha^2 tan^2 = 0.75, Lambda = (sqrt 1.75 - 1) / 2.
        ("Lambda(alpha 0.5, 60 deg)", Ggx::new(0.5).lambda(at(60.0)), (1.75f64.sqrt() - 1.0) / 2.0),
        ("Lambda at normal incidence", Ggx::new(0.7).lambda(DVec3::Z), 0.0),
        ("G1 at normal incidence", Ggx::new(0.7).g1(DVec3::Z), 1.0),
        ("G2 at normal incidence", Ggx::new(0.7).g2(DVec3::Z, DVec3::Z), 1.0),
        // Accuracy of the cancellation-free form: x = alpha^2 tan^2 = 1e-8 * 1e-6, Lambda = x/4 (1 - x/4 ...).
        (
            "Lambda(alpha 1e-4, 1 mrad)",
            Ggx::new(1e-4).lambda(DVec3::new(1e-3, 0.0, 1.0)),
            1e-14 / 4.0 * (1.0 - 1e-14 / 4.0),
        ),
    ];
    for (name, got, want) in cases {
        assert!((got - want).abs() <= 4.0 * f64::EPSILON * want.abs(), "{name}: got {got:.17e}, want {want:.17e}");
    }
    // At and below the horizon: Lambda infinite, G1 and G2 zero.
    for w in [DVec3::X, DVec3::new(0.6, 0.0, -0.8)] {
        assert_eq!(g.lambda(w), f64::INFINITY, "Lambda({w:?})");
        assert_eq!(g.g1(w), 0.0, "G1({w:?})");
        assert_eq!(g.g2(at(30.0), w), 0.0, "G2(V, {w:?})");
    }
    // Lambda depends on the azimuth only through tan theta.
    let a = Ggx::new(0.37).lambda(DVec3::new(0.6, 0.0, 0.8));
    let b = Ggx::new(0.37).lambda(DVec3::new(-0.36, 0.48, 0.8));
    assert!((a - b).abs() <= 1e-16, "Lambda not isotropic: {a} vs {b}");
}

#[test]
fn alpha_validation_and_clamping() {
    assert_eq!(Ggx::new(f64::NAN).alpha(), Ggx::ALPHA_MIN);
    assert_eq!(Ggx::new(0.0).alpha(), Ggx::ALPHA_MIN);
    assert_eq!(Ggx::new(3.0).alpha(), 1.0);
    assert_eq!(Ggx::from_roughness(0.5).alpha(), 0.25);
    assert_eq!(Ggx::try_new(0.25).map(Ggx::alpha), Ok(0.25));
    for bad in [0.0, 5e-5, 1.0 + 1e-12, f64::NAN, f64::INFINITY, -0.5] {
        let err = Ggx::try_new(bad).expect_err("out-of-range alpha accepted");
        assert!(err.to_string().contains(&format!("{bad}")), "message {err} does not name {bad}");
    }
}

#[test]
fn eval_cos_hand_value_and_zeroes() {
    // V = L = z: H = z, D = 1 / (pi alpha^2), G2 = 1, so f cos = 1 / (4 pi alpha^2).
    for alpha in [0.5, 1.0] {
        let got = Ggx::new(alpha).eval_cos(DVec3::Z, DVec3::Z);
        let want = 1.0 / (4.0 * PI * alpha * alpha);
        assert!((got - want).abs() <= 2.0 * f64::EPSILON * want, "alpha {alpha}: eval_cos(z, z) = {got}, want {want}");
    }
    // alpha = 1, V at 45 deg, L at 60 deg on the other side: D = 1/pi, G2 = 2 - sqrt 2.
    let (v, l) = (view(45.0), DVec3::new(-(60f64.to_radians().sin()), 0.0, 0.5));
    let got = Ggx::new(1.0).eval_cos(v, l);
    let want = (2.0 - SQRT_2) / (PI * 4.0 * v.z);
    assert!((got - want).abs() <= 8.0 * f64::EPSILON * want, "eval_cos = {got}, want {want}");
    let g = Ggx::new(0.3);
    assert_eq!(g.eval_cos(view(30.0), DVec3::new(0.0, 0.6, -0.8)), 0.0, "L below horizon");
    assert_eq!(g.eval_cos(DVec3::new(0.0, 0.6, -0.8), view(30.0)), 0.0, "V below horizon");
    assert_eq!(g.eval_cos(view(30.0), -view(30.0)), 0.0, "opposite directions");
}

/// `f = eval_cos(V, L) / L.z` is symmetric, so `eval_cos(V, L) V.z = eval_cos(L, V) L.z`.
#[test]
fn eval_cos_reciprocity() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut hemi = || loop {
        let w = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.0..1.0));
        if w.length_squared() <= 1.0 && w.z > 1e-3 {
            return w.normalize();
        }
    };
    let mut worst: f64 = 0.0;
    for k in 0..20_000 {
        let alpha = [1e-3, 0.05, 0.3, 1.0][k % 4];
        let g = Ggx::new(alpha);
        let (v, l) = (hemi(), hemi());
        let (a, b) = (g.eval_cos(v, l) * v.z, g.eval_cos(l, v) * l.z);
        let err = (a - b).abs() / a.abs().max(1e-300);
        worst = worst.max(err);
        assert!(err <= 1e-13, "alpha {alpha}, V {v:?}, L {l:?}: f(V,L) cos cos = {a:e} vs {b:e}");
    }
    println!("eval_cos reciprocity: worst relative asymmetry {worst:.1e}");
}

// ------------------------------------------------------------------------------------------
// Normalisation
// ------------------------------------------------------------------------------------------

/// `∫ D(m) m.z dm = 1`, with the substitution `tan theta = alpha tan beta` that spreads the
/// peak of width alpha over beta in [0, pi/2]. There the exact integrand is `sin 2 beta`,
/// smooth, so a 32-panel 16-point Gauss-Legendre rule is exact to rounding, and what is left
/// is the error of `D` itself.
#[test]
fn d_projected_area_is_one() {
    let rule = composite(&(0..=32).map(|k| FRAC_PI_2 * f64::from(k) / 32.0).collect::<Vec<_>>(), &gauss_legendre(16));
    for alpha in [Ggx::ALPHA_MIN, 1e-3, 0.01, 0.05, 0.3, 0.7, 1.0] {
        let g = Ggx::new(alpha);
        let mut sum = 0.0;
        for &(beta, w) in &rule {
            let (sb, cb) = beta.sin_cos();
            let theta = (alpha * sb).atan2(cb);
            let dtheta = alpha / (cb * cb + alpha * alpha * sb * sb);
            let m = DVec3::new(theta.sin(), 0.0, theta.cos());
            sum += w * TAU * g.d(m) * m.z * theta.sin() * dtheta;
        }
        // The rule is exact to rounding (the same rule on the exact D gives 1 within 1e-15), so
        // anything beyond ~1e-13 is an error of D (see `d_is_accurate_near_a_narrow_peak`).
        println!("alpha {alpha:7}: ∫ D cos = 1 {:+.2e}", sum - 1.0);
        assert!(
            (sum - 1.0).abs() <= 1e-13,
            "alpha {alpha}: ∫ D(m) m.z dm = {sum:.16}, want 1 (error {:.1e})",
            sum - 1.0
        );
    }
}

/// The range of `phi` where `V.m > 0` for `m` at polar angle `theta`: `[-phi_max, phi_max]`.
fn visible_phi_max(v: DVec3, theta: f64) -> f64 {
    let (st, ct) = theta.sin_cos();
    let sv = (v.x * v.x + v.y * v.y).sqrt();
    // V.m = sv st cos phi + v.z ct > 0.
    if sv * st <= v.z * ct { PI } else { (-(v.z * ct) / (sv * st)).clamp(-1.0, 1.0).acos() }
}

/// `∫ D_V(m) dm = 1` (`pdf_wm`). Integrated over the region `V.m > 0` exactly (the azimuth
/// limits follow the great circle `V.m = 0`), so the integrand is smooth and the rule
/// converges to rounding; this checks that Lambda is the Smith function of D.
#[test]
fn pdf_wm_integrates_to_one() {
    let phis = gauss_legendre(48);
    let rule = gauss_legendre(16);
    for alpha in [1e-3, 0.05, 0.3, 1.0] {
        let g = Ggx::new(alpha);
        for deg in [0.0, 30.0, 45.0, 80.0, 89.0] {
            let v = view(deg);
            // Panels graded toward the peak at theta = 0, and toward theta* = 90 deg - theta_v
            // where V.m = 0 starts to cut the azimuth range (phi_max has a square-root onset
            // there). With D computed without cancellation this rule gives 1 within 3e-15.
            let kink = FRAC_PI_2 - deg.to_radians();
            let thetas =
                composite(&graded_breaks(0.0, FRAC_PI_2, 32, &[(0.0, alpha / 8.0), (kink, 1e-7)], &[kink]), &rule);
            let mut sum = 0.0;
            for &(theta, wt) in &thetas {
                let phi_max = visible_phi_max(v, theta);
                let mut ring = 0.0;
                for &(x, wp) in &phis {
                    let phi = phi_max * x;
                    let m = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                    ring += wp * phi_max * g.pdf_wm(v, m);
                }
                sum += wt * theta.sin() * ring;
            }
            println!("alpha {alpha:5}, view {deg:2} deg: ∫ pdf_wm = 1 {:+.2e}", sum - 1.0);
            assert!((sum - 1.0).abs() <= 1e-12, "alpha {alpha}, view {deg} deg: ∫ pdf_wm = {sum:.16}, want 1");
        }
    }
}

/// Quadrature breakpoints in (theta, phi) of the global frame for the reflected lobe of view
/// `theta_v`. Both special points are at phi = pi: the specular peak at theta_v (width about
/// alpha in theta and alpha V.z in phi), and L = -V at theta = pi - theta_v, where H = V + L
/// vanishes and `pdf_l` depends on the direction of approach (refined down to 1e-6 rad). The
/// circle `L.z = -V.z` (theta = pi - theta_v too), where `D(H)` jumps to 0, is a panel edge.
fn lobe_breaks(alpha: f64, theta_v: f64, uniform: usize) -> (Vec<f64>, Vec<f64>) {
    let vz = theta_v.cos();
    let (s_theta, s_phi) = (alpha / 4.0, alpha * vz.max(0.05) / 4.0);
    let thetas = graded_breaks(0.0, PI, uniform, &[(theta_v, s_theta), (PI - theta_v, 1e-6)], &[(-vz).acos()]);
    let phis = graded_breaks(0.0, TAU, 2 * uniform, &[(PI, s_phi.min(1e-6))], &[]);
    (thetas, phis)
}

/// `∫ pdf_l(V, L) dL = 1` over the whole sphere (samples below the horizon count: they are
/// returned by `sample_l` and carry no energy). Integrated in L directly, so the Jacobian
/// `1 / (4 V.H)` of the reflection is checked too.
#[test]
fn pdf_l_integrates_to_one_over_sphere() {
    for alpha in [1e-3, 0.05, 0.3, 1.0] {
        let g = Ggx::new(alpha);
        for deg in [0.0, 45.0, 80.0] {
            let v = view(deg);
            let (thetas, phis) = lobe_breaks(alpha, deg.to_radians(), 16);
            let sum = integrate_sphere(&DMat3::IDENTITY, &thetas, &phis, 12, |l| g.pdf_l(v, l));
            println!("alpha {alpha:5}, view {deg:2} deg: ∫ pdf_l = 1 {:+.2e}", sum - 1.0);
            // With D written without cancellation this rule gives 1 within 1e-13 at alpha = 1e-3.
            assert!(
                (sum - 1.0).abs() <= 1e-12,
                "alpha {alpha}, view {deg} deg: ∫ pdf_l dL = {sum:.16}, want 1 (error {:.1e})",
                sum - 1.0
            );
        }
    }
}

/// `∫ f cos dL <= 1` (energy conservation), `0 <= ∫ f cos (1 - V.H)^5 <= ∫ f cos`, and close
/// to 1 where masking is negligible. The quadrature is checked against importance sampling
/// by `sample_l` (a different route to the same integral) in the last block.
#[test]
fn white_furnace() {
    for alpha in [1e-3, 0.05, 0.3, 1.0] {
        let g = Ggx::new(alpha);
        for deg in [0.0, 45.0, 80.0, 89.0] {
            let v = view(deg);
            let (norm, fresnel) = albedo_by_quadrature(g, v);
            println!("alpha {alpha:5}, view {deg:2} deg: ∫ f cos = {norm:.9}, ∫ f cos (1 - V.H)^5 = {fresnel:.9}");
            assert!(norm <= 1.0 && norm > 0.0, "alpha {alpha}, view {deg}: ∫ f cos = {norm}");
            assert!(fresnel >= 0.0 && fresnel <= norm, "alpha {alpha}, view {deg}: fresnel {fresnel} vs norm {norm}");
        }
    }
    // Near-specular lobe at normal incidence: only masking (G2 / G1 = 1 - O(alpha^2)) is lost.
    let (norm, _) = albedo_by_quadrature(Ggx::new(1e-3), view(0.0));
    assert!(norm > 1.0 - 1e-5, "alpha 1e-3 at normal incidence: ∫ f cos = {norm}, want 1 - O(alpha^2)");
    // Importance sampling: E[eval_cos / pdf_l] = E[G2 / G1] over 4M samples of a grazing,
    // fairly sharp lobe (the hardest case for the quadrature); the weight is in [0, 1].
    let (g, v) = (Ggx::new(0.05), view(80.0));
    let (norm, _) = albedo_by_quadrature(g, v);
    let mut rng = Pcg64::seed_from_u64(5);
    let n = 4_000_000;
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..n {
        let l = g.sample_l(v, DVec2::new(rng.random(), rng.random()));
        let w = if l.z > 0.0 { g.eval_cos(v, l) / g.pdf_l(v, l) } else { 0.0 };
        sum += w;
        sum2 += w * w;
    }
    let mean = sum / f64::from(n);
    let sigma = ((sum2 / f64::from(n) - mean * mean) / f64::from(n)).sqrt();
    println!("alpha 0.05, view 80 deg: quadrature {norm:.6}, importance sampling {mean:.6} +- {sigma:.1e}");
    assert!((mean - norm).abs() <= 5.0 * sigma, "quadrature {norm} vs importance sampling {mean} +- {sigma} (5 sigma)");
}

/// `(∫ f cos, ∫ f cos (1 - V.H)^5)` over the upper hemisphere, by graded Gauss-Legendre.
fn albedo_by_quadrature(g: Ggx, v: DVec3) -> (f64, f64) {
    let (thetas, phis) = lobe_breaks(g.alpha(), v.z.acos(), 16);
    let upper: Vec<f64> = thetas.iter().copied().filter(|&t| t < FRAC_PI_2).chain([FRAC_PI_2]).collect();
    let norm = integrate_sphere(&DMat3::IDENTITY, &upper, &phis, 12, |l| g.eval_cos(v, l));
    let fresnel = integrate_sphere(&DMat3::IDENTITY, &upper, &phis, 12, |l| {
        g.eval_cos(v, l) * schlick_weight(v.dot((v + l).normalize()))
    });
    (norm, fresnel)
}

#[test]
fn sample_wm_returns_visible_unit_normals() {
    let mut rng = Pcg64::seed_from_u64(11);
    for alpha in [1e-4, 0.05, 0.3, 1.0] {
        let g = Ggx::new(alpha);
        for deg in [0.0, 45.0, 80.0, 89.9] {
            let v = view(deg);
            for _ in 0..2000 {
                let u = DVec2::new(rng.random(), rng.random());
                let m = g.sample_wm(v, u);
                assert!((m.length() - 1.0).abs() < 1e-12 && m.z >= 0.0, "alpha {alpha}, view {deg}: m = {m:?}");
                assert!(v.dot(m) >= -1e-12, "alpha {alpha}, view {deg}: back-facing m = {m:?}, V.m = {}", v.dot(m));
                let l = g.sample_l(v, u);
                assert!((l.length() - 1.0).abs() < 1e-12, "sample_l not unit: {l:?}");
            }
        }
    }
}

// ------------------------------------------------------------------------------------------
// Chi-square tests of sample_l against pdf_l
// ------------------------------------------------------------------------------------------

fn ggx_config(alpha: f64, theta_deg: f64, samples: usize, seed: u64) -> Chi2Config {
    let theta_v = theta_deg.to_radians();
    let vz = theta_v.cos();
    let (s_theta, s_phi) = (alpha / 4.0, alpha * vz.max(0.05) / 4.0);
    Chi2Config {
        frame: DMat3::IDENTITY,
        theta_foci: vec![(theta_v, s_theta), (PI - theta_v, 1e-4)],
        phi_foci: vec![(PI, s_phi.min(1e-4))],
        theta_breaks: vec![(-vz).acos()],
        theta_bins: 16,
        phi_bins: 16,
        samples,
        seed,
    }
}

#[test]
fn sample_l_matches_pdf_l_chi_square() {
    let mut failures = Vec::new();
    let mut seed = 1000;
    for alpha in [0.05, 0.3, 1.0] {
        for deg in [0.0, 45.0, 80.0] {
            seed += 1;
            let g = Ggx::new(alpha);
            let v = view(deg);
            let out = chi2_test(
                &ggx_config(alpha, deg, 1_000_000, seed),
                |u| g.sample_l(v, u).normalize(),
                |l| g.pdf_l(v, l),
            );
            println!(
                "sample_l alpha {alpha:4}, view {deg:2} deg: chi2 {:8.1}, dof {:3}, p {:.3}, pooled {}, mass 1{:+.1e}, quadrature discrepancy {:.2e} samples",
                out.statistic,
                out.dof,
                out.p_value,
                out.pooled_cells,
                out.pdf_mass - 1.0,
                out.quadrature_discrepancy
            );
            let name = format!("GGX sample_l alpha {alpha}, view {deg} deg");
            if let Err(e) = std::panic::catch_unwind(|| assert_chi2_accepts(&name, &out)) {
                failures.push(e.downcast_ref::<String>().cloned().unwrap_or(name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
