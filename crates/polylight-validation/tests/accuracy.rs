//! LTC specular accuracy of the shipped table (`LtcTable::ggx()`) against the Monte Carlo ground
//! truth, bucket by bucket, compared with the authors' published table.
//!
//! The contract: in every bucket (the nine alpha x view cells, the three alpha rows, the three
//! view columns and the overall row) our median and 90th-percentile relative errors are no
//! larger than the published table's, and overall both are strictly smaller. The rules (what is
//! skipped, the buckets, the percentile) are in `polylight_validation::accuracy`.
//!
//! Default run (18 s on 2 cores, optimised test profile):
//! `cargo test -p polylight-validation --test accuracy -- --nocapture`.
//! Thorough run (about 5 minutes), printing the full report:
//! `cargo test -p polylight-validation --release --test accuracy -- --ignored --nocapture`.
//! The report also comes from `cargo run -p polylight-validation --release --example accuracy --
//! [CONFIGS] [SAMPLES] [SEED]`.
//!
//! Without the published table (a clone has no `../shared`; `POLYLIGHT_PUBLISHED_TABLE` can
//! point at it) the comparison is skipped with a message.

use polylight::LtcTable;
use polylight_validation::accuracy::DIFFUSE_SMALL;
use polylight_validation::{
    AccuracyReport, Status, generate_configs, load_published_table, published_table_path, run_accuracy,
};

/// Default suite: 20 configs per (alpha, view) cell.
const CONFIGS: usize = 180;
/// Reference samples per technique in the default suite: the references' median relative
/// standard error is then about 0.04%, against a smallest bucket median LTC error of about 0.14%
/// (measured; the test checks the ratio bucket by bucket).
const SAMPLES: u32 = 1 << 20;
/// Thorough suite: 160 configs per cell, twice the samples.
const THOROUGH_CONFIGS: usize = 1440;
const THOROUGH_SAMPLES: u32 = 1 << 21;
/// Config set and reference seed. The thorough set extends the default one.
const SEED: u64 = 1;

/// Reference noise must stay below this fraction of the LTC error it is judging, per bucket.
const MAX_NOISE_TO_ERROR: f64 = 1.0 / 3.0;

fn published() -> Option<LtcTable> {
    let Some(path) = published_table_path() else {
        eprintln!(
            "SKIPPED: the published LTC table is not available (no ../shared/reference/ltc_ggx_heitz2016.json \
             beside the workspace, and POLYLIGHT_PUBLISHED_TABLE is not set): nothing to compare with"
        );
        return None;
    };
    Some(load_published_table(&path).unwrap_or_else(|e| panic!("{e}")))
}

fn check(report: &AccuracyReport) {
    println!("{report}");
    let invalid: Vec<_> = report.outcomes.iter().filter(|o| matches!(o.status, Status::Invalid(_))).collect();
    assert!(invalid.is_empty(), "configs rejected by polylight or the reference: {invalid:#?}");
    // The dark placements give exactly 0 and are skipped; little else should be.
    let dark = report.outcomes.iter().filter(|o| o.placement.is_dark()).count();
    let skipped = report.outcomes.len() - report.count(&Status::Compared);
    assert!(skipped <= dark + report.outcomes.len() / 20, "{skipped} skipped ({dark} dark by construction)");
    assert!(
        report.diffuse.max_rel_error <= 1e-5 && report.diffuse.zero_mismatches.is_empty(),
        "diffuse: {:?}",
        report.diffuse
    );
    assert!(report.diffuse.max_abs_error_small <= 1e-5 * DIFFUSE_SMALL, "diffuse: {:?}", report.diffuse);

    for row in &report.rows {
        let pub_median = row.published.map_or(f64::INFINITY, |p| p.median);
        let judged = row.ours.median.min(pub_median);
        assert!(
            row.noise.median <= MAX_NOISE_TO_ERROR * judged,
            "{}: reference noise (median rel. stderr {:.4}%) is not well below the LTC error ({:.4}%): raise SAMPLES",
            row.name,
            100.0 * row.noise.median,
            100.0 * judged
        );
    }

    let Some(_) = &report.published else { return };
    let overall = report.overall();
    let mut failures: Vec<String> = report
        .losses()
        .iter()
        // The overall row has the stricter check below.
        .filter(|r| !std::ptr::eq(**r, overall))
        .map(|r| {
            let p = r.published.expect("a published table was given");
            format!(
                "{}: median {:.3}% vs published {:.3}%, p90 {:.3}% vs {:.3}%",
                r.name,
                100.0 * r.ours.median,
                100.0 * p.median,
                100.0 * r.ours.p90,
                100.0 * p.p90
            )
        })
        .collect();
    let p = overall.published.expect("a published table was given");
    if !(overall.ours.median < p.median && overall.ours.p90 < p.p90) {
        failures.push(format!(
            "overall not strictly better: median {:.3}% vs {:.3}%, p90 {:.3}% vs {:.3}%",
            100.0 * overall.ours.median,
            100.0 * p.median,
            100.0 * overall.ours.p90,
            100.0 * p.p90
        ));
    }
    assert!(
        failures.is_empty(),
        "the shipped table is less accurate than the published one in {} row(s):\n  {}",
        failures.len(),
        failures.join("\n  ")
    );
}

#[test]
fn shipped_table_is_at_least_as_accurate_as_the_published_one() {
    let Some(published) = published() else { return };
    let configs = generate_configs(CONFIGS, SEED);
    check(&run_accuracy(LtcTable::ggx(), Some(&published), &configs, SAMPLES, SEED));
}

#[test]
#[ignore = "thorough: several minutes; run with --release -- --ignored --nocapture"]
fn thorough_shipped_table_is_at_least_as_accurate_as_the_published_one() {
    let Some(published) = published() else { return };
    let configs = generate_configs(THOROUGH_CONFIGS, SEED);
    check(&run_accuracy(LtcTable::ggx(), Some(&published), &configs, THOROUGH_SAMPLES, SEED));
}
