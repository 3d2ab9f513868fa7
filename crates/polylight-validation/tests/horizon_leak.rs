//! Horizon leak (see `polylight_validation::horizon_leak` for the measure): light from the
//! part of a light below the surface, whose truth is exactly 0, as a fraction of the lobe's
//! albedo, by alpha and view bucket, for the shipped table and the published one.
//!
//! Default run (fast): `cargo test -p polylight-validation --test horizon_leak -- --nocapture`.
//! Thorough run, printing the full report:
//! `cargo test -p polylight-validation --release --test horizon_leak -- --ignored --nocapture`.
//!
//! Without the published table (no `../shared`) its half is skipped with a message.

use polylight::LtcTable;
use polylight_validation::horizon_leak::LeakReport;
use polylight_validation::{generate_leak_configs, run_leak, shipped_and_published_tables};

/// Default set: 40 configs per (alpha, view) bucket, half entirely below, half straddling.
const CONFIGS: usize = 360;
/// Thorough set: 400 per bucket.
const THOROUGH_CONFIGS: usize = 3600;
const SEED: u64 = 1;

fn tables() -> Vec<(String, LtcTable)> {
    shipped_and_published_tables().unwrap_or_else(|e| panic!("{e}"))
}

fn check(report: &LeakReport) {
    println!("{report}");
    let overall = report.overall();
    assert!(report.skipped * 20 <= report.measured, "too many skipped: {report}");
    // Shading clips the light to the true horizon first, so the part below never reaches the
    // LTC: exactly 0, not merely small.
    assert_eq!(overall.nonzero[0], 0, "Horizon::Clip leaked: {report}");
    assert_eq!(overall.stats[0].max, 0.0, "Horizon::Clip leaked: {report}");
    // The measure sees leaks where there are some: without the first clip the LTC lobe's mass
    // below the horizon picks up light from below for most lights.
    assert!(overall.nonzero[1] * 2 > overall.stats[1].count, "transform-then-clip should leak: {report}");
    assert!(overall.stats[1].max > 0.0 && overall.stats[2].max > 0.0, "{report}");
}

#[test]
fn exact_clipping_leaks_nothing_and_the_others_are_measured() {
    let configs = generate_leak_configs(CONFIGS, SEED);
    for (name, table) in tables() {
        check(&run_leak(&table, &name, &configs));
    }
}

#[test]
#[ignore = "thorough: run with --release -- --ignored --nocapture"]
fn thorough_horizon_leak_by_bucket() {
    let configs = generate_leak_configs(THOROUGH_CONFIGS, SEED);
    for (name, table) in tables() {
        check(&run_leak(&table, &name, &configs));
    }
}
