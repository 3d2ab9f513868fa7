//! The horizon-leak report (`polylight_validation::horizon_leak`) of any tables, beside the
//! shipped and the published one: for comparing a table file with them (for instance the
//! table before a fitter change).
//!
//! `cargo run -p polylight-validation --release --example horizon_leak -- CONFIGS [TABLE.pltc ...]`
//! (the test `horizon_leak` uses 360 configs, its thorough run 3600; seed 1).

use polylight::LtcTable;
use polylight_validation::{generate_leak_configs, run_leak, shipped_and_published_tables};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((count, files)) = args.split_first() else {
        return Err("usage: horizon_leak CONFIGS [TABLE.pltc ...]".into());
    };
    let configs = generate_leak_configs(count.parse().map_err(|e| format!("CONFIGS {count:?}: {e}"))?, 1);
    let mut tables = shipped_and_published_tables()?;
    for file in files {
        tables.push((file.clone(), LtcTable::read(Path::new(file))?));
    }
    for (name, table) in &tables {
        println!("{}", run_leak(table, name, &configs));
    }
    Ok(())
}
