//! `polylight export`: write a table (the shipped GGX table, or a `.pltc` file) in the formats
//! engines read.

use crate::table_out::{Ktx2Texels, check_extension, write_table};
use anyhow::{Context, Result};
use polylight::LtcTable;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `polylight export`.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// Table to export (.pltc) [default: the shipped 64x64 GGX table].
    #[arg(long)]
    table: Option<PathBuf>,
    /// Output file, repeatable; the extension picks the format: .pltc, .ktx2, .dds (writes
    /// NAME_1.dds, NAME_2.dds and NAME.provenance.txt), .json, .wgsl, .rs, .h/.c, .js/.mjs.
    #[arg(long, required = true)]
    out: Vec<PathBuf>,
    /// Texel format of KTX2 output.
    #[arg(long, value_enum, default_value_t)]
    ktx2: Ktx2Texels,
}

pub fn run(args: &ExportArgs) -> Result<ExitCode> {
    for out in &args.out {
        check_extension(out)?;
    }
    let owned;
    let table = match &args.table {
        Some(path) => {
            owned = LtcTable::read(path).with_context(|| format!("reading {}", path.display()))?;
            &owned
        }
        None => LtcTable::ggx(),
    };
    report_half_float(table);
    for out in &args.out {
        for written in write_table(table, out, args.ktx2)? {
            eprintln!("wrote {}", written.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// What f16 storage (KTX2 RGBA16F, DDS) costs this table.
pub fn report_half_float(table: &LtcTable) {
    let error = table.half_float_error();
    eprintln!(
        "half-float storage error: max abs {:.2e}, max rel {:.2e} (f16 normal range)",
        error.max_abs, error.max_rel
    );
}
