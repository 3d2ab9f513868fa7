//! LTC specular accuracy of the shipped table (`LtcTable::ggx()`) against the Monte Carlo ground
//! truth, bucket by bucket, compared with the authors' published table.
//!
//! What holds, measured on the thorough set (1440 configs, 2^21 samples per technique): overall
//! median and p90 relative error strictly below the published table's (5.02% vs 7.47%, 0.67x;
//! 59.6% vs 69.8%, 0.85x); every bucket's median strictly below (0.64x-0.97x); every bucket's
//! p90 below or equal except one, alpha 0.1-0.4 beyond 80 degrees (93.8% vs 91.2%, 1.03x, where
//! both tables miss most of the light of lights hugging the horizon). The thorough test asserts
//! exactly that, with the one p90 allowed up to `TIE_P90` as a regression guard.
//!
//! Per-bucket p90s of about 150 configs are noisy: on an independent set (seed 2, 1440 configs,
//! 2^20 samples; `examples/accuracy_cached.rs`) the same table's bucket ratios move by up to
//! 0.3 (alpha 0.1-0.4 at 60-80 degrees p90 0.90x on seed 1, 0.60x on seed 2), and its overall
//! median is 0.73x, p90 0.87x, with alpha < 0.1 below 60 degrees at 1.05x p90.
//!
//! Both sets are also scored per light (`polylight::SpecularMode`, same references, both
//! tables): with per-light Fresnel our table's own error must fall by a margin
//! ([`PER_LIGHT_MEDIAN_GAIN`], [`PER_LIGHT_P90_GAIN`]) and stay below the published table's
//! overall (seed 1 at 2^20 samples: 0.59x median, 0.70x p90; seed 2 0.64x, 0.75x); with the
//! lobe per light too it must fall again by [`LOBE_GAIN`], and on the thorough set meet the
//! bar the tables are held to: overall median and p90 at most [`MODE_RATIO`] the published
//! table's in the same mode, and no bucket's median or p90 above the published table's (seed
//! 1 at 2^21: 0.61x, 0.65x, worst buckets 0.95x median, 0.86x p90; seed 2 at 2^20: 0.64x,
//! 0.56x, 0.92x, 0.95x).
//!
//! The default suite (20 configs per cell) is too small for per-bucket medians to be stable, so
//! it asserts the overall comparison, the diffuse and noise checks, and prints the report.
//!
//! Default run: `cargo test -p polylight-validation --test accuracy -- --nocapture`.
//! Thorough run (about 6 minutes), printing the full report:
//! `cargo test -p polylight-validation --release --test accuracy -- --ignored --nocapture`.
//! The report also comes from `cargo run -p polylight-validation --release --example accuracy --
//! [CONFIGS] [SAMPLES] [SEED]` (`POLYLIGHT_TABLE=FILE` compares another table).
//!
//! Without the published table (a clone has no `../shared`; `POLYLIGHT_PUBLISHED_TABLE` can
//! point at it) the comparison is skipped with a message.

use polylight::{LtcTable, SpecularMode};
use polylight_validation::accuracy::DIFFUSE_SMALL;
use polylight_validation::{
    AccuracyReport, BucketRow, Status, generate_configs, load_published_table, published_table_path,
    reference_outcomes, run_accuracy, score_with,
};

/// Default suite: 20 configs per (alpha, view) cell.
const CONFIGS: usize = 180;
/// Reference samples per technique in the default suite: the references' median relative
/// standard error is then about 0.03%, against a smallest bucket median LTC error of about 0.11%
/// (measured; the test checks the ratio bucket by bucket).
const SAMPLES: u32 = 1 << 21;
/// Thorough suite: 160 configs per cell, twice the samples.
const THOROUGH_CONFIGS: usize = 1440;
const THOROUGH_SAMPLES: u32 = 1 << 21;
/// Config set and reference seed. The thorough set extends the default one.
const SEED: u64 = 1;

/// Reference noise must stay below this fraction of the LTC error it is judging, per bucket.
const MAX_NOISE_TO_ERROR: f64 = 1.0 / 3.0;
/// Thorough set: the most a bucket's p90 may exceed the published table's (measured worst
/// 1.03, alpha 0.1-0.4 beyond 80 degrees; every other bucket is at or below 1.0).
const TIE_P90: f64 = 1.05;

/// Which per-bucket claims a run can support.
#[derive(Clone, Copy, PartialEq)]
enum Claims {
    /// Overall only (small sets).
    Overall,
    /// Overall, every bucket's median strictly better, every p90 within `TIE_P90`.
    Buckets,
}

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

fn check(report: &AccuracyReport, claims: Claims) {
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

    // The reference noise must be well below the LTC error, bucket by bucket. Except for the
    // default suite shaded fully per light, which makes only the overall claim: its smallest
    // bucket medians (about 0.07%) come within 3x of its 0.03% noise, so there the overall row
    // is judged (the thorough set, at lower noise, judges every bucket of that mode too).
    let overall_only = claims == Claims::Overall && report.mode == SpecularMode::PER_LIGHT;
    let judged_rows = if overall_only { std::slice::from_ref(report.overall()) } else { &report.rows[..] };
    for row in judged_rows {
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
    let p = overall.published.expect("a published table was given");
    let mut failures = Vec::new();
    if !(overall.ours.median < p.median && overall.ours.p90 < p.p90) {
        failures.push(format!("overall not strictly better: {}", describe(overall)));
    }
    if claims == Claims::Buckets {
        for row in &report.rows {
            let p = row.published.expect("a published table was given");
            if row.ours.median >= p.median {
                failures.push(format!("median not strictly better: {}", describe(row)));
            }
            if row.ours.p90 > TIE_P90 * p.p90 {
                failures.push(format!("p90 beyond {TIE_P90}x: {}", describe(row)));
            }
        }
    }
    assert!(failures.is_empty(), "accuracy against the published table:\n  {}", failures.join("\n  "));
}

/// Per-light Fresnel must beat the table's split on our table by a margin, overall median and
/// p90. Measured (seed 1, 2^20 samples, `examples/accuracy_cached.rs`): median 5.06% -> 3.70%
/// (0.73x), p90 59.6% -> 52.0% (0.87x); seed 2: 5.29% -> 3.89% (0.74x), 61.3% -> 56.6% (0.92x);
/// default suite: 4.27% -> 3.02% (0.71x), 62.2% -> 54.0% (0.87x).
const PER_LIGHT_MEDIAN_GAIN: f64 = 0.8;
const PER_LIGHT_P90_GAIN: f64 = 0.95;
/// The lobe per light as well must beat per-light Fresnel alone by this, median and p90.
/// Measured: seed 1 3.70% -> 1.11% (0.30x), 52.0% -> 14.3% (0.27x); seed 2 3.89% -> 1.28%
/// (0.33x), 56.6% -> 12.4% (0.22x).
const LOBE_GAIN: f64 = 0.5;
/// Thorough set, everything per light: overall at most this times the published table's, no
/// bucket above it.
const MODE_RATIO: f64 = 0.7;

/// `better` must beat `worse` on our table by `median_gain` and `p90_gain` overall.
fn check_gain(worse: &AccuracyReport, better: &AccuracyReport, median_gain: f64, p90_gain: f64) {
    let (w, b) = (&worse.overall().ours, &better.overall().ours);
    println!(
        "our table, {} vs {}: median {:.3}% vs {:.3}%, p90 {:.3}% vs {:.3}%",
        better.mode,
        worse.mode,
        100.0 * b.median,
        100.0 * w.median,
        100.0 * b.p90,
        100.0 * w.p90
    );
    assert!(
        b.median < median_gain * w.median && b.p90 < p90_gain * w.p90,
        "{} does not improve on {} by {median_gain}x median, {p90_gain}x p90",
        better.mode,
        worse.mode
    );
}

/// A row's median and p90 beside the published table's.
fn describe(row: &BucketRow) -> String {
    let p = row.published.expect("a published table was given");
    format!(
        "{}: median {:.3}% vs published {:.3}%, p90 {:.3}% vs {:.3}%",
        row.name,
        100.0 * row.ours.median,
        100.0 * p.median,
        100.0 * row.ours.p90,
        100.0 * p.p90
    )
}

/// Overall median and p90 at most `MODE_RATIO` the published table's, every bucket at most 1x.
fn check_issue_bar(report: &AccuracyReport) {
    let above = |row: &BucketRow, ratio: f64| {
        let p = row.published.expect("a published table was given");
        row.ours.median > ratio * p.median || row.ours.p90 > ratio * p.p90
    };
    let mut failures = Vec::new();
    if above(report.overall(), MODE_RATIO) {
        failures.push(format!("overall above {MODE_RATIO}x: {}", describe(report.overall())));
    }
    failures.extend(report.rows.iter().filter(|r| above(r, 1.0)).map(|r| format!("worse: {}", describe(r))));
    assert!(failures.is_empty(), "{} against the published table:\n  {}", report.mode, failures.join("\n  "));
}

#[test]
fn shipped_table_is_more_accurate_overall_than_the_published_one() {
    // The per-light check needs no published table, so it runs in a clone without it.
    let published = published();
    let configs = generate_configs(CONFIGS, SEED);
    let references = reference_outcomes(&configs, SAMPLES, SEED);
    let report = |mode| score_with(LtcTable::ggx(), published.as_ref(), &configs, &references, SAMPLES, SEED, mode);
    let [table, fresnel, per_light] =
        [SpecularMode::TABLE, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT].map(report);
    check(&table, Claims::Overall);
    // Shaded per light both tables do better; ours must still beat the published one.
    check(&fresnel, Claims::Overall);
    check(&per_light, Claims::Overall);
    check_gain(&table, &fresnel, PER_LIGHT_MEDIAN_GAIN, PER_LIGHT_P90_GAIN);
    check_gain(&fresnel, &per_light, LOBE_GAIN, LOBE_GAIN);
}

#[test]
#[ignore = "thorough: several minutes; run with --release -- --ignored --nocapture"]
fn thorough_shipped_table_accuracy_by_bucket() {
    let Some(published) = published() else { return };
    let configs = generate_configs(THOROUGH_CONFIGS, SEED);
    let split = run_accuracy(LtcTable::ggx(), Some(&published), &configs, THOROUGH_SAMPLES, SEED);
    let scored =
        |mode| score_with(LtcTable::ggx(), Some(&published), &configs, &split.outcomes, THOROUGH_SAMPLES, SEED, mode);
    let (fresnel, per_light) = (scored(SpecularMode::PER_LIGHT_FRESNEL), scored(SpecularMode::PER_LIGHT));
    check(&split, Claims::Buckets);
    check(&fresnel, Claims::Overall);
    check(&per_light, Claims::Buckets);
    check_gain(&split, &fresnel, PER_LIGHT_MEDIAN_GAIN, PER_LIGHT_P90_GAIN);
    check_gain(&fresnel, &per_light, LOBE_GAIN, LOBE_GAIN);
    check_issue_bar(&per_light);
}
