//! Linearly transformed cosines: normalisation, sampling (chi-square and the zero-variance
//! identity), polygon integrals against Monte Carlo hit counting and area quadrature, the
//! hemisphere masses, and matrix validation.

mod common;

use common::{
    Chi2Config, assert_chi2_accepts, assert_chi2_rejects, chi2_test, frame_with_pole, graded_breaks,
    integrate_polygon_area, integrate_sphere, ray_hits_polygon, spherical,
};
use glam::{DMat3, DQuat, DVec2, DVec3};
use polylight::brdf::Lambert;
use polylight::{Ltc, LtcTable, Polygon, Sides};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn random_rotation(rng: &mut Pcg64) -> DMat3 {
    loop {
        let q = DQuat::from_xyzw(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if q.length_squared() > 0.01 && q.length_squared() <= 1.0 {
            return DMat3::from_quat(q.normalize());
        }
    }
}

/// `M = R1 diag(s) R2` with singular values in [0.4, 2.5] (condition number at most 6.25).
fn well_conditioned(rng: &mut Pcg64) -> DMat3 {
    let s = DVec3::new(rng.random_range(0.4..2.5), rng.random_range(0.4..2.5), rng.random_range(0.4..2.5));
    random_rotation(rng) * DMat3::from_diagonal(s) * random_rotation(rng)
}

/// The named test lobes, as `M`.
fn named_matrices() -> Vec<(&'static str, DMat3)> {
    let table = LtcTable::ggx().cell(24, 40).m_inv_matrix().inverse();
    // Rows [[1, 0, 4], [0, 1, 0], [0, 0, 1]]: z is sheared 76 degrees toward x.
    let sheared = DMat3::from_cols(DVec3::X, DVec3::Y, DVec3::new(4.0, 0.0, 1.0));
    // Thirty times narrower across x than along y, then tilted.
    let anisotropic = DMat3::from_rotation_y(0.6) * DMat3::from_diagonal(DVec3::new(0.03, 1.0, 1.0));
    let mut rng = Pcg64::seed_from_u64(31);
    vec![
        ("identity", DMat3::IDENTITY),
        ("table cell (24, 40)", table),
        ("sheared", sheared),
        ("anisotropic", anisotropic),
        ("random", well_conditioned(&mut rng)),
    ]
}

/// The pole of the LTC's support `{w : (M^-1 w).z > 0}`: its boundary is the great circle
/// orthogonal to the last row of `M^-1`.
fn support_pole(ltc: &Ltc) -> DVec3 {
    ltc.m_inv().row(2).normalize()
}

/// The direction of largest density, by a coarse search refined twice.
fn peak(ltc: &Ltc) -> DVec3 {
    let frame = frame_with_pole(support_pole(ltc));
    let mut best = (0.0, 0.0, -1.0);
    let (mut t0, mut t1, mut p0, mut p1) = (0.0, FRAC_PI_2, 0.0, TAU);
    for _ in 0..3 {
        for i in 0..=200 {
            for j in 0..=200 {
                let t = t0 + (t1 - t0) * f64::from(i) / 200.0;
                let p = p0 + (p1 - p0) * f64::from(j) / 200.0;
                let d = ltc.eval(common::direction(&frame, t, p));
                if d > best.2 {
                    best = (t, p, d);
                }
            }
        }
        let (dt, dp) = ((t1 - t0) / 20.0, (p1 - p0) / 20.0);
        (t0, t1, p0, p1) = ((best.0 - dt).max(0.0), (best.0 + dt).min(FRAC_PI_2), best.1 - dp, best.1 + dp);
    }
    common::direction(&frame, best.0, best.1)
}

/// A conservative lobe width: `1 / (4 cond(M))` with the Frobenius condition number.
fn lobe_width(ltc: &Ltc) -> f64 {
    let fro = |m: DMat3| m.to_cols_array().iter().map(|x| x * x).sum::<f64>().sqrt();
    3.0 / (4.0 * fro(ltc.m()) * fro(ltc.m_inv()))
}

/// `∫ D` over the support (the hemisphere about `support_pole`), graded at the peak, with
/// uniform panels a few lobe widths wide for the ridge of an anisotropic lobe.
fn total_mass(ltc: &Ltc) -> f64 {
    let frame = frame_with_pole(support_pole(ltc));
    let (t, p) = spherical(&frame, peak(ltc));
    let s = lobe_width(ltc) / 4.0;
    let uniform = ((1.0 / s) as usize).clamp(24, 200);
    let thetas = graded_breaks(0.0, FRAC_PI_2, uniform, &[(t, s)], &[]);
    let phis = graded_breaks(0.0, TAU, 2 * uniform, &[(p, s), (p + TAU, s), (p - TAU, s)], &[]);
    integrate_sphere(&frame, &thetas, &phis, 12, |w| ltc.eval(w))
}

#[test]
fn eval_integrates_to_one() {
    let mut rng = Pcg64::seed_from_u64(2);
    let mut cases = named_matrices();
    for _ in 0..8 {
        cases.push(("random well-conditioned", well_conditioned(&mut rng)));
    }
    for (name, m) in cases {
        let ltc = Ltc::from_m(m).expect("invertible");
        let mass = total_mass(&ltc);
        println!("{name:24}: ∫ D = 1 {:+.2e}", mass - 1.0);
        assert!((mass - 1.0).abs() <= 1e-10, "{name} (M = {m:?}): ∫ D = {mass:.14}, want 1");
        // Nothing outside the support.
        let pole = support_pole(&ltc);
        for k in 0..100 {
            let w = common::direction(
                &frame_with_pole(pole),
                FRAC_PI_2 + 1e-9 + 1.5 * f64::from(k) / 100.0,
                0.37 * f64::from(k),
            );
            assert_eq!(ltc.eval(w), 0.0, "{name}: D({w:?}) outside the support is not 0");
        }
    }
}

#[test]
fn identity_is_the_clamped_cosine_and_scale_does_not_matter() {
    let mut rng = Pcg64::seed_from_u64(3);
    let ltc = Ltc::from_m_inv(DMat3::IDENTITY).expect("identity");
    assert_eq!(ltc, Ltc::IDENTITY);
    let m = well_conditioned(&mut rng);
    let (a, b) = (Ltc::from_m(m).expect("ok"), Ltc::from_m(m * 3.7).expect("ok"));
    let c = Ltc::from_m_inv(m.inverse() * 0.02).expect("ok");
    for _ in 0..1000 {
        let w = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            .normalize();
        // Equal up to the rounding of |w| = 1 (eval divides by |w|^4).
        let (ltc_d, cosine) = (Ltc::IDENTITY.eval(w), Lambert.eval_cos(w));
        assert!(
            (ltc_d - cosine).abs() <= 8.0 * f64::EPSILON * cosine,
            "identity LTC at {w:?}: {ltc_d:e} vs cos/pi {cosine:e}"
        );
        let (da, db, dc) = (a.eval(w), b.eval(w), c.eval(w));
        assert!(
            (da - db).abs() <= 1e-13 * da && (da - dc).abs() <= 1e-13 * da,
            "scaled M changes D({w:?}): {da} {db} {dc}"
        );
    }
}

#[test]
fn from_m_inv_rejects_bad_matrices() {
    let rank2 = DMat3::from_cols(DVec3::new(1.0, 2.0, 0.0), DVec3::new(2.0, 4.0, 0.0), DVec3::Z);
    let mirror = DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0));
    let mut nan = DMat3::IDENTITY;
    nan.y_axis.z = f64::NAN;
    let mut inf = DMat3::IDENTITY;
    inf.z_axis.x = f64::INFINITY;
    for (name, m) in
        [("zero", DMat3::ZERO), ("rank 2", rank2), ("mirror", mirror), ("NaN entry", nan), ("inf entry", inf)]
    {
        let err = Ltc::from_m_inv(m).expect_err(name);
        let det = m.determinant();
        assert!(
            err.0 == det || (err.0.is_nan() && det.is_nan()),
            "{name}: error carries det {} instead of {det}",
            err.0
        );
        assert!(err.to_string().contains(&format!("{det}")), "{name}: message {err} does not name det {det}");
        // From M: a singular or mirroring M must fail the same way.
        assert!(Ltc::from_m(m).is_err(), "{name}: from_m accepted it");
    }
    let ok = Ltc::from_m_inv(DMat3::from_diagonal(DVec3::new(2.0, 0.5, 3.0))).expect("positive determinant");
    let product = ok.m() * ok.m_inv();
    assert!(product.abs_diff_eq(DMat3::IDENTITY, 1e-15), "M M^-1 = {product:?}");
}

// ------------------------------------------------------------------------------------------
// Sampling
// ------------------------------------------------------------------------------------------

fn ltc_config(ltc: &Ltc, samples: usize, seed: u64) -> Chi2Config {
    let frame = frame_with_pole(support_pole(ltc));
    let (t, p) = spherical(&frame, peak(ltc));
    let s = lobe_width(ltc) / 4.0;
    Chi2Config {
        frame,
        theta_foci: vec![(t, s)],
        phi_foci: vec![(p, s), (p + TAU, s), (p - TAU, s)],
        // The clamped cosine vanishes on the support's boundary with a kink.
        theta_breaks: vec![FRAC_PI_2],
        theta_bins: 16,
        phi_bins: 16,
        samples,
        seed,
    }
}

#[test]
fn sample_matches_pdf_chi_square() {
    let mut failures = Vec::new();
    for (k, (name, m)) in named_matrices().into_iter().enumerate() {
        let ltc = Ltc::from_m(m).expect("invertible");
        let out = chi2_test(&ltc_config(&ltc, 1_000_000, 500 + k as u64), |u| ltc.sample(u), |w| ltc.pdf(w));
        println!(
            "LTC {name:20}: chi2 {:8.1}, dof {:3}, p {:.3}, pooled {}, mass 1{:+.1e}, quadrature discrepancy {:.1e} samples",
            out.statistic,
            out.dof,
            out.p_value,
            out.pooled_cells,
            out.pdf_mass - 1.0,
            out.quadrature_discrepancy
        );
        let name = format!("LTC sample, {name}");
        if let Err(e) = std::panic::catch_unwind(|| assert_chi2_accepts(&name, &out)) {
            failures.push(e.downcast_ref::<String>().cloned().unwrap_or(name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Power: samples of `M` against the pdf of `M diag(1.05, 1, 1)` are rejected.
#[test]
fn chi_square_detects_a_slightly_different_matrix() {
    let (_, m) = named_matrices()[2];
    let (ltc, wrong) =
        (Ltc::from_m(m).expect("ok"), Ltc::from_m(m * DMat3::from_diagonal(DVec3::new(1.05, 1.0, 1.0))).expect("ok"));
    let out = chi2_test(&ltc_config(&ltc, 200_000, 77), |u| ltc.sample(u), |w| wrong.pdf(w));
    println!("negative control: chi2 {:.0}, dof {}, p {:.1e}", out.statistic, out.dof, out.p_value);
    assert_chi2_rejects("LTC sampled with M, pdf of M diag(1.05, 1, 1)", &out);
}

/// Importance sampling D by itself has zero variance: every sample lies in the support and
/// weighs `eval / pdf = 1` exactly. The density at the sample also equals the change of
/// variables computed from the *forward* map of the cosine sample `w_o`:
/// `D(w) = (w_o.z / pi) det(M^-1) |M w_o|^3`, a route that shares nothing with `eval`.
#[test]
fn sampling_d_has_zero_variance() {
    let mut rng = Pcg64::seed_from_u64(4);
    for (name, m) in named_matrices() {
        let ltc = Ltc::from_m(m).expect("invertible");
        let det_m_inv = 1.0 / m.determinant();
        for _ in 0..100_000 {
            let u = DVec2::new(rng.random(), rng.random());
            let w = ltc.sample(u);
            let (d, p) = (ltc.eval(w), ltc.pdf(w));
            assert!(d > 0.0 && d.is_finite(), "{name}: D = {d} at sample {w:?} (u = {u:?})");
            assert_eq!(d / p, 1.0, "{name}: eval / pdf = {} at {w:?}", d / p);
            let wo = Lambert.sample(u);
            let want = wo.z / PI * det_m_inv * (m * wo).length().powi(3);
            assert!(
                (d - want).abs() <= 1e-12 * want,
                "{name}: D(sample) = {d:e}, change of variables gives {want:e} (u = {u:?})"
            );
        }
    }
}

// ------------------------------------------------------------------------------------------
// Polygon integrals
// ------------------------------------------------------------------------------------------

struct Light {
    name: &'static str,
    vertices: Vec<DVec3>,
    /// A point of the polygon's plane from which it is star-shaped (for the fan quadrature).
    kernel: DVec3,
}

fn lights() -> Vec<Light> {
    vec![
        Light {
            name: "quad overhead",
            vertices: vec![
                DVec3::new(-0.5, -0.8, 1.0),
                DVec3::new(-0.5, 0.7, 1.0),
                DVec3::new(1.2, 0.7, 1.0),
                DVec3::new(1.2, -0.8, 1.0),
            ],
            kernel: DVec3::new(0.3, 0.0, 1.0),
        },
        Light {
            // In the plane x = 1, wound so that its normal is -x, toward the origin.
            name: "triangle across the horizon",
            vertices: vec![DVec3::new(1.0, -1.0, -0.6), DVec3::new(1.0, 0.2, 1.3), DVec3::new(1.0, 1.1, -0.2)],
            kernel: DVec3::new(1.0, 0.1, 0.2),
        },
        Light {
            name: "L-shape, tilted, clipped",
            vertices: [(0.0, 0.0), (2.0, 0.0), (2.0, 0.8), (0.8, 0.8), (0.8, 2.0), (0.0, 2.0)]
                .iter()
                .map(|&(a, b)| {
                    DVec3::new(-1.0, -0.6, -0.4) + a * DVec3::new(0.0, 1.0, 0.0) + b * DVec3::new(0.3, 0.0, 0.9)
                })
                .collect(),
            kernel: DVec3::new(-1.0, -0.6, -0.4) + 0.4 * DVec3::new(0.0, 1.0, 0.0) + 0.4 * DVec3::new(0.3, 0.0, 0.9),
        },
        Light {
            name: "quad below the horizon",
            vertices: vec![
                DVec3::new(-1.0, -1.0, -0.5),
                DVec3::new(1.0, -1.0, -0.5),
                DVec3::new(1.0, 1.0, -0.5),
                DVec3::new(-1.0, 1.0, -0.5),
            ],
            kernel: DVec3::new(0.0, 0.0, -0.5),
        },
    ]
}

/// `∫_P D` by area quadrature: `D(q/|q|) |n.q| / |q|^3 dA`, clipped to the support (and to
/// z >= 0 with `above_horizon`).
fn ltc_area_integral(ltc: &Ltc, light: &Light, above_horizon: bool) -> f64 {
    let n = polylight::polygon::newell_normal(&light.vertices).normalize();
    let mut clips = vec![support_pole(ltc)];
    if above_horizon {
        clips.push(DVec3::Z);
    }
    integrate_polygon_area(&light.vertices, light.kernel, &clips, 16, 12, |q| {
        let d = q.length();
        ltc.eval(q / d) * n.dot(q).abs() / (d * d * d)
    })
}

/// `integrate` and `integrate_above_horizon` against the fraction of LTC samples whose ray
/// hits the light (respectively hits it above the horizon): a binomial proportion, compared
/// within 5 standard deviations of the binomial whose p is the claimed integral. Also
/// against the area quadrature (1e-9 relative, floor 1e-12).
#[test]
fn integrate_matches_hit_counting_and_area_quadrature() {
    let lights = lights();
    let n_samples = 2_000_000;
    let mut rng = Pcg64::seed_from_u64(6);
    for (name, m) in named_matrices().into_iter().skip(1) {
        let ltc = Ltc::from_m(m).expect("invertible");
        let polygons: Vec<Polygon> = lights.iter().map(|l| Polygon::new(&l.vertices).expect("valid light")).collect();
        let mut hits = vec![[0usize; 2]; lights.len()];
        for _ in 0..n_samples {
            let w = ltc.sample(DVec2::new(rng.random(), rng.random()));
            for (k, p) in polygons.iter().enumerate() {
                if ray_hits_polygon(p.vertices(), p.normal(), w) {
                    hits[k][0] += 1;
                    if w.z >= 0.0 {
                        hits[k][1] += 1;
                    }
                }
            }
        }
        for (k, (light, polygon)) in lights.iter().zip(&polygons).enumerate() {
            let facing = polygon.origin_side() > 0.0;
            for (j, above) in [false, true].into_iter().enumerate() {
                let mc = hits[k][j] as f64 / f64::from(n_samples);
                let quadrature = ltc_area_integral(&ltc, light, above);
                for sides in [Sides::One, Sides::Two] {
                    let got =
                        if above { ltc.integrate_above_horizon(polygon, sides) } else { ltc.integrate(polygon, sides) };
                    let what = format!("{name}, {}, {sides:?}-sided, above horizon only: {above}", light.name);
                    if sides == Sides::One && !facing {
                        assert_eq!(got, 0.0, "{what}: a light seen from behind must give 0");
                        continue;
                    }
                    let sigma = (got * (1.0 - got) / f64::from(n_samples)).sqrt();
                    assert!(
                        (got - mc).abs() <= 5.0 * sigma,
                        "{what}: integral {got:.7}, hit fraction {mc:.7} (5 sigma = {:.1e})",
                        5.0 * sigma
                    );
                    assert!(
                        (got - quadrature).abs() <= 1e-9 * quadrature + 1e-12,
                        "{what}: integral {got:.12}, area quadrature {quadrature:.12}"
                    );
                }
            }
        }
    }
}

/// A light covering the whole upper hemisphere receives the LTC's upper-hemisphere mass,
/// which has a closed form: `∫_{z>0} D = (1/pi) ∫_{w.z>0, (M w).z>0} w.z dw = (1 + a.z) / 2`
/// with `a` the unit last row of `M` (the clamped cosine over a lune). A light covering the
/// lower hemisphere gets the rest with `integrate`, and exactly 0 above the horizon.
#[test]
fn hemisphere_masses_have_the_closed_form() {
    let h = 1e12;
    let square = |z: f64| [DVec3::new(-h, -h, z), DVec3::new(h, -h, z), DVec3::new(h, h, z), DVec3::new(-h, h, z)];
    // At z = 1, wound clockwise from below: its normal is -z, toward the origin.
    let mut top = square(1.0);
    top.reverse();
    let mut away = square(-1.0);
    away.reverse();
    let (top, bottom) = (Polygon::new(&top).expect("valid"), Polygon::new(&square(-1.0)).expect("valid"));
    let away = Polygon::new(&away).expect("valid");
    let mut rng = Pcg64::seed_from_u64(8);
    let mut cases = named_matrices();
    for _ in 0..6 {
        cases.push(("random", well_conditioned(&mut rng)));
    }
    for (name, m) in cases {
        let ltc = Ltc::from_m(m).expect("invertible");
        let a = m.row(2).normalize();
        let (upper, lower) = ((1.0 + a.z) / 2.0, (1.0 - a.z) / 2.0);
        let got_upper = ltc.integrate(&top, Sides::One);
        let got_upper_clipped = ltc.integrate_above_horizon(&top, Sides::One);
        let got_lower = ltc.integrate(&bottom, Sides::Two);
        println!("{name:20}: upper mass {upper:.9}, integral 1{:+.1e} (relative)", got_upper / upper - 1.0);
        // The finite square misses elevations below about 1/h = 1e-12 rad: the deficit was
        // measured to scale exactly as 1/h (0.88 / h for one random lobe, h = 1e2 to 1e12).
        for (what, got, want) in [
            ("upper", got_upper, upper),
            ("upper, clipped first", got_upper_clipped, upper),
            ("lower", got_lower, lower),
        ] {
            assert!((got - want).abs() <= 1e-10, "{name}: {what} mass {got:.15}, closed form {want:.15}");
        }
        assert_eq!(ltc.integrate_above_horizon(&bottom, Sides::Two), 0.0, "{name}: lower light above the horizon");
        assert_eq!(ltc.integrate(&away, Sides::One), 0.0, "{name}: one-sided lower light facing away");
        let two = ltc.integrate(&away, Sides::Two);
        assert!((two - got_lower).abs() <= 1e-14, "{name}: two-sided light reversed: {two} vs {got_lower}");
    }
}
