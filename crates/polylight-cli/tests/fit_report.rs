//! `polylight fit --report DIR`: every heat map and the summary are written, each PNG has the
//! layout's size, and a known cell's colour reads back as its value.

mod common;

use common::TempDir;
use polylight::fit::report::{Layout, Scale};
use polylight::fit::{FitOptions, fit_table};
use polylight::viridis::viridis_inverse;
use std::process::Command;

const MAPS: [&str; 5] = ["l1_distance", "polygon_error", "evaluations", "norm", "fresnel"];

#[test]
fn fit_report_writes_maps_whose_colours_are_the_values() {
    let tmp = TempDir::new("fit-report");
    let dir = tmp.path("report");
    let output = Command::new(env!("CARGO_BIN_EXE_polylight"))
        .args(["fit", "--size", "8", "--quiet", "--threads", "2", "--report-samples", "256", "--out"])
        .arg(tmp.path("t.pltc"))
        .arg("--report")
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let layout = Layout::of(8);
    for name in MAPS {
        let png = image::open(dir.join(format!("{name}.png"))).unwrap_or_else(|e| panic!("{name}: {e}")).to_rgb8();
        assert_eq!((png.width() as usize, png.height() as usize), (layout.width, layout.height), "{name}");
    }
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    for needle in ["on 2 threads", "L1 distance", "polygon_error", "median", "p90", "worst cells"] {
        assert!(summary.contains(needle), "summary lacks {needle:?}:\n{summary}");
    }

    // The same fit in process (it is deterministic) gives the values the maps should show.
    let (table, report) = fit_table(&FitOptions { size: 8, ..FitOptions::default() }, "t".into(), &|_, _| {}).unwrap();
    for map in report.cell_maps(&table) {
        let png = image::open(dir.join(format!("{}.png", map.name))).unwrap().to_rgb8();
        for (a, t) in [(0, 0), (5, 3), (7, 7)] {
            // Values beyond the colour bar's range show as its nearest end.
            let (lo, hi) = map.range().unwrap();
            let value = map.values[a + t * map.size].clamp(lo, hi);
            let (x, y) = layout.cell_centre(a, t);
            let s = viridis_inverse(png.get_pixel(x as u32, y as u32).0);
            let back = map.value_at(s);
            // viridis_inverse recovers the colour-map position within 0.01 (its unit test).
            let tolerance = match map.scale {
                Scale::Linear => 0.01 * (hi - lo),
                Scale::Log => value * ((hi / lo).powf(0.01) - 1.0),
            };
            assert!((back - value).abs() <= tolerance, "{} cell ({a}, {t}): image says {back}, fit {value}", map.name);
        }
    }
}
