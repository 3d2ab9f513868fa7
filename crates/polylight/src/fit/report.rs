//! What a table fit reports: error statistics over the table and the worst cells, and
//! per-cell heat maps of them ([`heatmap`]).

pub mod font;
pub mod heatmap;

pub use heatmap::{CellMap, Layout, MapStats, Raster, Scale};

use crate::table::LtcTable;
use std::fmt;

/// One fitted cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellReport {
    /// Roughness index.
    pub a: usize,
    /// View index.
    pub t: usize,
    /// The lobe's parameter fitted (GGX alpha; for other BRDFs `FittableBrdf::parameter`).
    pub alpha: f64,
    /// `cos theta_V` fitted.
    pub cos_theta: f64,
    /// L1 distance between the normalised lobe and the LTC, in [0, 2].
    pub l1_distance: f64,
    /// L3 distance (the minimised metric).
    pub l3_distance: f64,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Directional albedo.
    pub norm: f64,
}

/// Summary of a whole-table fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// Cells per side.
    pub size: usize,
    /// Every cell, `a + t * size` order.
    pub cells: Vec<CellReport>,
    /// Worker threads used.
    pub threads: usize,
    /// Wall time in seconds.
    pub wall_seconds: f64,
}

impl FitReport {
    /// L1 distance quantile `q` in [0, 1] over all cells.
    #[must_use]
    pub fn l1_quantile(&self, q: f64) -> f64 {
        let mut v: Vec<f64> = self.cells.iter().map(|c| c.l1_distance).collect();
        v.sort_by(f64::total_cmp);
        let i = ((v.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
        v[i]
    }

    /// The `n` cells with the largest L1 distance, worst first.
    #[must_use]
    pub fn worst_cells(&self, n: usize) -> Vec<CellReport> {
        let mut v = self.cells.clone();
        v.sort_by(|a, b| b.l1_distance.total_cmp(&a.l1_distance));
        v.truncate(n);
        v
    }

    /// Mean objective evaluations per cell.
    #[must_use]
    pub fn mean_evaluations(&self) -> f64 {
        self.cells.iter().map(|c| c.evaluations as f64).sum::<f64>() / self.cells.len() as f64
    }
}

impl FitReport {
    /// Heat maps of the fit's own figures per cell: the L1 distance between lobe and LTC
    /// (log scale), the objective evaluations, and `table`'s `norm` and `fresnel` (the values
    /// shipped, f32). Cells `table` lacks (another size) are NaN.
    #[must_use]
    pub fn cell_maps(&self, table: &LtcTable) -> Vec<CellMap> {
        let n = self.size;
        let map = |name: &str, title: &str, scale, value: &dyn Fn(usize) -> f64| CellMap {
            name: name.into(),
            title: title.into(),
            size: n,
            values: (0..n * n).map(value).collect(),
            scale,
        };
        let entry = |i: usize| (table.size() == n).then(|| table.cell(i % n, i / n));
        let report_cell = |i: usize| self.cells.get(i);
        vec![
            map("l1_distance", "L1 DISTANCE LOBE VS LTC (0-2)", Scale::Log, &|i| {
                report_cell(i).map_or(f64::NAN, |c| c.l1_distance)
            }),
            map("evaluations", "OBJECTIVE EVALUATIONS", Scale::Linear, &|i| {
                report_cell(i).map_or(f64::NAN, |c| c.evaluations as f64)
            }),
            map("norm", "NORM (ALBEDO, F = 1)", Scale::Linear, &|i| entry(i).map_or(f64::NAN, |e| f64::from(e.norm))),
            map("fresnel", "FRESNEL TERM", Scale::Linear, &|i| entry(i).map_or(f64::NAN, |e| f64::from(e.fresnel))),
        ]
    }

    /// The text of a report's `summary.txt`: this report (wall time, threads, L1 quantiles,
    /// worst cells), then each map's median, p90 and extremes with their cells.
    #[must_use]
    pub fn summary(&self, maps: &[CellMap]) -> String {
        let mut text = self.to_string();
        text.push_str("\nper-cell maps (nearest-rank median and p90; cells as a = roughness index, t = view index):\n");
        for m in maps {
            let line = match m.stats() {
                None => format!("  {:<18} no values\n", m.name),
                Some(s) => format!(
                    "  {:<18} median {:<10.4e} p90 {:<10.4e} min {:.4e} at (a={}, t={})  max {:.4e} at (a={}, t={})  [{} cells]\n",
                    m.name, s.median, s.p90, s.min.0, s.min.1, s.min.2, s.max.0, s.max.1, s.max.2, s.count
                ),
            };
            text.push_str(&line);
        }
        text
    }
}

impl fmt::Display for FitReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "fitted {n}x{n} cells in {w:.2} s on {t} threads ({e:.0} evaluations per cell on average)",
            n = self.size,
            w = self.wall_seconds,
            t = self.threads,
            e = self.mean_evaluations()
        )?;
        writeln!(
            f,
            "L1 distance lobe vs LTC (0 = exact, 2 = disjoint): median {:.4}, p90 {:.4}, max {:.4}",
            self.l1_quantile(0.5),
            self.l1_quantile(0.9),
            self.l1_quantile(1.0)
        )?;
        writeln!(f, "worst cells:")?;
        for c in self.worst_cells(8) {
            writeln!(
                f,
                "  a={:3} t={:3} alpha={:.5} cos_theta={:.4}: L1 {:.4}, norm {:.4}, {} evaluations",
                c.a, c.t, c.alpha, c.cos_theta, c.l1_distance, c.norm, c.evaluations
            )?;
        }
        Ok(())
    }
}
