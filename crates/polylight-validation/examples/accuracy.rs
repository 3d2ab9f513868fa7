//! Prints the accuracy report of the shipped table (and the published one, when found).
//!
//! `cargo run -p polylight-validation --release --example accuracy -- [CONFIGS] [SAMPLES] [SEED]`
//! (defaults: 270 configs, 65536 samples per technique, seed 1).

use polylight::LtcTable;
use polylight_validation::{generate_configs, load_published_table, published_table_path, run_accuracy};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: u64| args.get(i).map_or(Ok(default), |s| s.parse::<u64>());
    let (count, samples, seed) = (arg(0, 270)? as usize, arg(1, 65536)? as u32, arg(2, 1)?);
    let published = match published_table_path() {
        Some(path) => Some(load_published_table(&path)?),
        None => {
            eprintln!("published table not found (set POLYLIGHT_PUBLISHED_TABLE): comparing ours only");
            None
        }
    };
    let configs = generate_configs(count, seed);
    // POLYLIGHT_TABLE=FILE compares another table instead of the shipped one.
    let table = match std::env::var_os("POLYLIGHT_TABLE") {
        Some(path) => LtcTable::read(std::path::Path::new(&path))?,
        None => LtcTable::ggx().clone(),
    };
    let report = run_accuracy(&table, published.as_ref(), &configs, samples, seed);
    println!("{report}");
    Ok(())
}
