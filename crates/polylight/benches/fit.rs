//! Fitting one table cell with the default settings, for three representative cells, and the
//! three parts of a cell fit separately: the albedo integration (`lobe_albedo`), the metric's
//! sample set (`LobeSamples::new`) and one objective evaluation (`LobeSamples::distance`).
//!
//! Each cell starts, as in `fit_table`, from the fit of its rougher neighbour in a 64-wide
//! table (obtained by walking the row down from roughness 1 during setup, not timed).

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use glam::DVec3;
use polylight::brdf::Ggx;
use polylight::fit::lobe_samples::Power;
use polylight::fit::{CellFit, CellFitSettings, LobeParams, LobeSamples, fit_cell, lobe_albedo};
use std::hint::black_box;
use std::time::Duration;

/// A cell to fit.
struct Cell {
    name: &'static str,
    alpha: f64,
    cos_theta: f64,
}

const CELLS: [Cell; 3] = [
    Cell { name: "alpha0.5_normal", alpha: 0.5, cos_theta: 1.0 },
    Cell { name: "alpha0.05_60deg", alpha: 0.05, cos_theta: 0.5 },
    // cos(89 degrees)
    Cell { name: "alpha0.2_89deg", alpha: 0.2, cos_theta: 0.017_452_406_437_283_51 },
];

/// The start `fit_table` would use: the fit of the rougher neighbour in a 64-wide table.
fn warm_start(cell: &Cell, settings: &CellFitSettings) -> LobeParams {
    let target = cell.alpha.sqrt();
    let mut params = LobeParams::COSINE;
    for a in (0..64).rev() {
        let roughness = a as f64 / 63.0;
        if roughness <= target {
            break;
        }
        params = fit_cell(roughness * roughness, cell.cos_theta, params, settings).params;
    }
    params
}

fn view(cos_theta: f64) -> DVec3 {
    DVec3::new((1.0 - cos_theta * cos_theta).max(0.0).sqrt(), 0.0, cos_theta)
}

fn bench_fit_cell(c: &mut Criterion) {
    let settings = CellFitSettings::default();
    let mut group = c.benchmark_group("fit/cell");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for cell in &CELLS {
        let start = warm_start(cell, &settings);
        let fit: CellFit = fit_cell(cell.alpha, cell.cos_theta, start, &settings);
        eprintln!(
            "fit/cell/{}: {} evaluations, L1 {:.4}, norm {:.4}",
            cell.name, fit.evaluations, fit.l1_distance, fit.albedo.norm
        );
        group.bench_function(cell.name, |b| {
            b.iter(|| fit_cell(black_box(cell.alpha), black_box(cell.cos_theta), black_box(start), &settings));
        });
    }
    group.finish();
}

fn bench_fit_parts(c: &mut Criterion) {
    let settings = CellFitSettings::default();
    let mut group = c.benchmark_group("fit/parts");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for cell in &CELLS {
        let ggx = Ggx::new(cell.alpha);
        let v = view(cell.cos_theta);
        let albedo = lobe_albedo(ggx, v, settings.albedo_samples_per_axis);
        group.bench_function(BenchmarkId::new("lobe_albedo", cell.name), |b| {
            b.iter(|| lobe_albedo(black_box(ggx), black_box(v), settings.albedo_samples_per_axis));
        });
        let new_samples = || {
            LobeSamples::new(
                black_box(ggx),
                black_box(v),
                albedo.norm,
                settings.brdf_samples_per_axis,
                settings.uniform_samples_per_axis,
            )
        };
        group.bench_function(BenchmarkId::new("lobe_samples_new", cell.name), |b| b.iter(new_samples));
        let samples = new_samples();
        let m_inv = fit_cell(cell.alpha, cell.cos_theta, LobeParams::COSINE, &settings).m_inv;
        group.bench_function(BenchmarkId::new("distance_l3", cell.name), |b| {
            b.iter(|| samples.distance(black_box(m_inv), Power::Three));
        });
    }
    group.finish();
}

criterion_group!(benches, bench_fit_cell, bench_fit_parts);
criterion_main!(benches);
