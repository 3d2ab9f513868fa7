//! The fitter: shipped table reproducible, deterministic, albedo terms converged.

use glam::DVec3;
use polylight::LtcTable;
use polylight::brdf::Ggx;
use polylight::fit::{CellFitSettings, FitOptions, fit_row, fit_table, lobe_albedo, lobe_albedo_grid};
use polylight::table::cell_coords;

fn view(cos_theta: f64) -> DVec3 {
    DVec3::new((1.0 - cos_theta * cos_theta).sqrt(), 0.0, cos_theta)
}

/// Whole rows are refitted (each cell starts from its rougher neighbour, so a cell is only
/// reproducible with its row). Same code and settings: only libm differences across machines
/// can move the result, by far less than the tolerance.
#[test]
fn shipped_table_refits_to_its_values() {
    let table = LtcTable::ggx();
    let size = table.size();
    // Row 50 is one of the rows where narrow lobes get the tilt stage (TILT_NARROW_COS).
    for t in [0, 21, 42, 50, 63] {
        let row = fit_row(size, t, &CellFitSettings::default(), &|| {});
        for a in [0, 1, 7, 12, 20, 45, 63] {
            let shipped = table.cell(a, t);
            let refit = row[a].0.entry();
            for k in 0..4 {
                let (s, r) = (shipped.m_inv[k], refit.m_inv[k]);
                assert!((s - r).abs() <= 1e-4 * (1.0 + s.abs()), "cell a={a} t={t} m_inv[{k}]: shipped {s}, refit {r}");
            }
            assert!(
                (shipped.norm - refit.norm).abs() < 1e-6,
                "cell a={a} t={t} norm: {} vs {}",
                shipped.norm,
                refit.norm
            );
            assert!((shipped.fresnel - refit.fresnel).abs() < 1e-6, "cell a={a} t={t} fresnel");
        }
    }
}

#[test]
fn fit_is_identical_for_any_thread_count() {
    let options = FitOptions { size: 8, ..FitOptions::default() };
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| fit_table(&options, "test".into(), &|_, _| {}).expect("fit").0.to_bytes())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn fit_reports_progress_and_every_cell() {
    let options = FitOptions { size: 8, ..FitOptions::default() };
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let (table, report) = fit_table(&options, "test".into(), &|done, total| {
        assert!(done <= total && total == 64);
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .expect("fit");
    assert_eq!(calls.into_inner(), 64);
    assert_eq!(table.size(), 8);
    assert_eq!(report.cells.len(), 64);
    let worst = report.worst_cells(3);
    assert!(worst[0].l1_distance >= worst[1].l1_distance && worst[1].l1_distance >= worst[2].l1_distance);
    for c in &report.cells {
        assert!((0.0..=2.0).contains(&c.l1_distance), "{c:?}");
    }
    assert!(report.to_string().contains("worst cells"));
}

#[test]
fn fit_rejects_sizes_outside_the_range() {
    for size in [0, 7, 257] {
        let options = FitOptions { size, ..FitOptions::default() };
        assert!(fit_table(&options, String::new(), &|_, _| {}).is_err(), "size {size}");
    }
}

/// The albedo terms at the table's resolution agree with a 32x finer azimuth and 2x finer polar
/// rule (converged to 1e-6: the polar direction converges fastest): they are converged,
/// unlike the published 32x32 random estimate (up to 0.066 low at grazing views). Measured
/// worst difference 3e-5 over this grid; 6.7e-5 (alpha 1e-4, cos 1e-3) against the independent
/// quadrature of tests/table.rs; below the half-float step (4.9e-4 near 1).
#[test]
fn albedo_terms_are_converged() {
    for alpha in [1e-4, 0.01, 0.05, 0.2, 0.5, 1.0] {
        for cos_theta in [1.0, 0.7, 0.3, 0.1, 0.03, 0.01, 1e-3] {
            let ggx = Ggx::new(alpha);
            let coarse = lobe_albedo(ggx, view(cos_theta), CellFitSettings::default().albedo_samples_per_axis);
            let fine = lobe_albedo_grid(ggx, view(cos_theta), 4096, 256);
            let dn = (coarse.norm - fine.norm).abs();
            let df = (coarse.fresnel - fine.fresnel).abs();
            assert!(
                dn < 2.5e-4 && df < 2.5e-4,
                "alpha {alpha} cos {cos_theta}: norm {} vs {}, fresnel {} vs {}",
                coarse.norm,
                fine.norm,
                coarse.fresnel,
                fine.fresnel
            );
            assert!(coarse.norm <= 1.0 + 1e-9 && coarse.fresnel <= coarse.norm + 1e-12);
        }
    }
}

/// An independent check of the albedo: a plain stratified estimate of ∫ f cos over the
/// hemisphere in spherical coordinates of L (no VNDF), at rough cells where it converges.
#[test]
fn albedo_matches_a_direct_hemisphere_integral() {
    for (alpha, cos_theta) in [(1.0, 1.0), (0.5, 0.5), (0.7, 0.2)] {
        let ggx = Ggx::new(alpha);
        let v = view(cos_theta);
        let n = 1024;
        let mut sum = 0.0;
        for j in 0..n {
            let mu = (j as f64 + 0.5) / n as f64; // cos theta_L, uniform: dω = dmu dphi
            let s = (1.0 - mu * mu).sqrt();
            for i in 0..n {
                let phi = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                sum += ggx.eval_cos(v, DVec3::new(s * phi.cos(), s * phi.sin(), mu));
            }
        }
        let direct = sum * std::f64::consts::TAU / (n * n) as f64;
        let table = lobe_albedo(ggx, v, 128).norm;
        assert!((direct - table).abs() < 2e-5, "alpha {alpha} cos {cos_theta}: direct {direct}, table rule {table}");
    }
}

#[test]
fn shipped_table_is_the_default_layout() {
    let table = LtcTable::ggx();
    assert_eq!(table.size(), 64);
    assert!(table.provenance().contains("polylight fit --size 64"), "{}", table.provenance());
    let c = cell_coords(64, 63, 0);
    assert_eq!((c.roughness, c.cos_theta), (1.0, 1.0));
    // Normal incidence at alpha = 1: the lobe is nearly a cosine; M^-1 close to diagonal.
    let e = table.cell(63, 0);
    assert!(e.m_inv[1].abs() < 1e-3 && e.m_inv[2].abs() < 1e-3, "{e:?}");
}
