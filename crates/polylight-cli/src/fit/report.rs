//! `polylight fit --report DIR`: PNG heat maps of the fitted table, cell by cell, and
//! `summary.txt`.
//!
//! Maps: the L1 distance between lobe and LTC (the fitter's own error measure), the relative
//! error of a fixed set of polygon integrals against the Monte Carlo ground truth of
//! `polylight-reference` (GGX tables only: the reference is GGX), the objective evaluations,
//! and the `norm` and `fresnel` terms. The drawing (colours, colour bar, labels) is
//! `polylight::fit::report::heatmap`'s; this module only encodes PNGs.

use anyhow::{Context, Result};
use glam::DVec3;
use polylight::brdf::Ggx;
use polylight::fit::FitReport;
use polylight::fit::report::{CellMap, Raster, Scale};
use polylight::polygon::transformed_form_factor;
use polylight::table::cell_coords;
use polylight::{LtcTable, Polygon, Sides};
use polylight_reference::{Query, specular_mis};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A probe light counts toward a cell's error when its reference is at least this fraction of
/// the lobe's albedo (below, it sits in the far tail, where the relative error of any lobe
/// model is large and its absolute error invisible; `polylight-validation` skips such lights
/// the same way).
const COVERAGE_FLOOR: f64 = 1e-3;
/// ...and when the reference's relative standard error is at most this (a noisier reference
/// cannot judge errors of a few per cent).
const MAX_REL_STDERR: f64 = 0.02;

/// The probe lights of a cell, two-sided squares in the local frame (normal +z, view in the
/// xz-plane), placed relative to the lobe: `(name, vertices)`.
///
/// - `peak`: centred on the mirror direction, half-width `clamp(1.5 alpha, 0.02, 0.5)` rad;
/// - `side`: the same size, 2.5 half-widths off the mirror direction across the plane of
///   incidence (tests the lobe's width in y);
/// - `ceiling`: centred on the normal, half-width 1 rad (a large light);
/// - `horizon`: centred 2 degrees above the horizon on the mirror side, half-width 0.25 rad
///   (cut by the horizon).
#[must_use]
pub fn probe_lights(alpha: f64, view: DVec3) -> Vec<(&'static str, Vec<DVec3>)> {
    let mirror = DVec3::new(-view.x, 0.0, view.z);
    let w = (1.5 * alpha).clamp(0.02, 0.5);
    let side = mirror * (2.5 * w).cos() + DVec3::Y * (2.5 * w).sin();
    let elevation = 2f64.to_radians();
    let horizon = DVec3::new(-elevation.cos(), 0.0, elevation.sin());
    vec![
        ("peak", square(mirror, w)),
        ("side", square(side, w)),
        ("ceiling", square(DVec3::Z, 1.0)),
        ("horizon", square(horizon, 0.25)),
    ]
}

/// A square at distance 1 along the unit `centre`, facing it, of angular half-width
/// `half_width` (radians, measured to the middle of an edge).
fn square(centre: DVec3, half_width: f64) -> Vec<DVec3> {
    let u = centre.any_orthonormal_vector();
    let v = centre.cross(u);
    let s = half_width.tan();
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(a, b)| centre + s * (a * u + b * v)).to_vec()
}

/// One cell's comparison against the ground truth.
#[derive(Clone, Copy, Debug, Default)]
struct CellError {
    /// Mean relative error of the probes that count; NaN when none does.
    mean: f64,
    /// Probes that counted.
    counted: usize,
    /// Largest reference relative standard error among them.
    noise: f64,
}

/// The relative error `|LTC - ref| / ref` of the probe lights for cell `(a, t)` of a GGX
/// table, LTC from the cell's own entry (no filtering, light clipped to the horizon first,
/// as shading does), reference `specular_mis` with `samples` per technique, f0 = 1.
fn cell_error(table: &LtcTable, a: usize, t: usize, samples: u32) -> CellError {
    let coords = cell_coords(table.size(), a, t);
    let alpha = Ggx::from_roughness(coords.roughness).alpha();
    let cos = coords.cos_theta;
    let view = DVec3::new((1.0 - cos * cos).max(0.0).sqrt(), 0.0, cos);
    let entry = table.cell(a, t);
    let (mut sum, mut counted, mut noise) = (0.0, 0, 0.0f64);
    for (k, (_, vertices)) in probe_lights(alpha, view).into_iter().enumerate() {
        let Ok(polygon) = Polygon::new(&vertices) else { continue };
        let ours = f64::from(entry.norm) * transformed_form_factor(&polygon, Sides::Two, entry.m_inv_matrix(), true);
        let query = Query { vertices, view, alpha, f0: 1.0, two_sided: true };
        let seed = ((a + t * table.size()) * 8 + k) as u64;
        let Ok(reference) = specular_mis(&query, samples, seed) else { continue };
        if reference.mean >= COVERAGE_FLOOR * f64::from(entry.norm)
            && reference.stderr <= MAX_REL_STDERR * reference.mean
        {
            sum += (ours - reference.mean).abs() / reference.mean;
            counted += 1;
            noise = noise.max(reference.stderr / reference.mean);
        }
    }
    CellError { mean: if counted > 0 { sum / counted as f64 } else { f64::NAN }, counted, noise }
}

/// Writes `DIR/NAME.png` for every map and `DIR/summary.txt`; returns the files written.
/// `ggx` enables the polygon-error map (the reference is GGX), with `samples` reference
/// samples per technique per probe.
pub fn write_report(dir: &Path, report: &FitReport, table: &LtcTable, ggx: bool, samples: u32) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating the report folder {}", dir.display()))?;
    let mut maps = report.cell_maps(table);
    let mut notes = String::new();
    if ggx && table.size() == report.size {
        let n = table.size();
        let errors: Vec<CellError> =
            (0..n * n).into_par_iter().map(|i| cell_error(table, i % n, i / n, samples)).collect();
        maps.insert(
            1,
            CellMap {
                name: "polygon_error".into(),
                title: "POLYGON INTEGRALS: MEAN REL. ERROR VS MONTE CARLO".into(),
                size: n,
                values: errors.iter().map(|e| e.mean).collect(),
                scale: Scale::Log,
            },
        );
        let counted: usize = errors.iter().map(|e| e.counted).sum();
        let mut noise: Vec<f64> = errors.iter().filter(|e| e.counted > 0).map(|e| e.noise).collect();
        noise.sort_by(f64::total_cmp);
        let median_noise = noise.get(noise.len() / 2).copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            notes,
            "\npolygon_error: per cell, the mean of |LTC - ref| / ref over the probe lights (two-sided squares: \
             peak on the mirror direction, side 2.5 half-widths across it, a 1 rad ceiling, one 2 degrees above the \
             horizon; see `probe_lights`) whose reference is >= {COVERAGE_FLOOR} x norm with rel. stderr <= \
             {MAX_REL_STDERR}; f0 = 1, the cell's own entry, no filtering. Reference: polylight-reference \
             specular_mis, {samples} samples per technique. {counted} of {} probes counted; median of the cells' \
             worst reference rel. stderr {:.3}% (the noise floor of this map).",
            4 * n * n,
            100.0 * median_noise
        );
    } else {
        notes.push_str("\npolygon_error: not drawn (the Monte Carlo reference is GGX only).\n");
    }
    let mut written = Vec::new();
    for m in &maps {
        let path = dir.join(format!("{}.png", m.name));
        save_png(&m.render(), &path)?;
        written.push(path);
    }
    let summary = dir.join("summary.txt");
    std::fs::write(&summary, format!("{}{notes}", report.summary(&maps)))
        .with_context(|| format!("writing {}", summary.display()))?;
    written.push(summary);
    Ok(written)
}

fn save_png(raster: &Raster, path: &Path) -> Result<()> {
    Ok(polylight_scene::image_out::write_rgb8_png(path, &raster.rgb, raster.width as u32, raster.height as u32)?)
}
