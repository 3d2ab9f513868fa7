//! The horizon-leak report (`polylight_validation::horizon_leak`) of any tables, beside the
//! shipped and the published one: for comparing a table file with them (for instance the
//! table before a fitter change).
//!
//! `cargo run -p polylight-validation --release --example horizon_leak -- CONFIGS [TABLE.pltc ...]`
//! (the test `horizon_leak` uses 360 configs, its thorough run 3600; seed 1).

use polylight::LtcTable;
use polylight_validation::{generate_leak_configs, load_published_table, published_table_path, run_leak};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((count, files)) = args.split_first() else {
        return Err("usage: horizon_leak CONFIGS [TABLE.pltc ...]".into());
    };
    let configs = generate_leak_configs(count.parse().map_err(|e| format!("CONFIGS {count:?}: {e}"))?, 1);
    let mut tables = vec![("shipped table".to_owned(), LtcTable::ggx().clone())];
    match published_table_path() {
        Some(path) => tables.push(("published table".to_owned(), load_published_table(&path)?)),
        None => eprintln!(
            "SKIPPED (published table): ../shared/reference is absent and POLYLIGHT_PUBLISHED_TABLE is not set"
        ),
    }
    for file in files {
        tables.push((file.clone(), LtcTable::read(Path::new(file))?));
    }
    for (name, table) in &tables {
        println!("{}", run_leak(table, name, &configs));
    }
    Ok(())
}
