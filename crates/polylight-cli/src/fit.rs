//! `polylight fit`: fit a GGX table and write it.

use crate::export::report_half_float;
use crate::table_out::{Ktx2Texels, check_extension, write_table};
use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use polylight::fit::{FitOptions, fit_table};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `polylight fit`.
#[derive(clap::Args)]
pub struct FitArgs {
    /// Cells per side of the table (8..=256).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u16).range(8..=256))]
    size: u16,
    /// Output file, repeatable; the extension picks the format: .pltc (polylight's own), .ktx2,
    /// .dds (writes NAME_1.dds, NAME_2.dds and NAME.provenance.txt), .json, .wgsl, .rs, .h/.c,
    /// .js/.mjs.
    #[arg(long, required = true)]
    out: Vec<PathBuf>,
    /// Texel format of KTX2 output.
    #[arg(long, value_enum, default_value_t)]
    ktx2: Ktx2Texels,
    /// Do not draw a progress bar.
    #[arg(long)]
    quiet: bool,
    /// VNDF directions per axis of the metric's quadrature.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u16).range(4..=256))]
    brdf_samples: u16,
    /// Uniform directions per axis of the metric's quadrature.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u16).range(4..=256))]
    uniform_samples: u16,
}

pub fn run(args: &FitArgs) -> Result<ExitCode> {
    for out in &args.out {
        check_extension(out)?;
    }
    let outs: Vec<String> = args
        .out
        .iter()
        .map(|p| format!("--out {}", p.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()))
        .collect();
    let mut options = FitOptions { size: usize::from(args.size), ..FitOptions::default() };
    options.cell.brdf_samples_per_axis = usize::from(args.brdf_samples);
    options.cell.uniform_samples_per_axis = usize::from(args.uniform_samples);
    let provenance = format!(
        "polylight {} fit: `polylight fit --size {} {}`; GGX, height-correlated Smith G2, L3 metric; settings {:?}",
        env!("CARGO_PKG_VERSION"),
        args.size,
        outs.join(" "),
        options.cell
    );
    let total = (options.size * options.size) as u64;
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(total) };
    bar.set_style(
        ProgressStyle::with_template("fitting {bar:40} {pos}/{len} cells, {elapsed} elapsed, eta {eta}")
            .expect("static template"),
    );
    let (table, report) = fit_table(&options, provenance, &|done, _| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    eprint!("{report}");
    report_half_float(&table);
    for out in &args.out {
        for written in write_table(&table, out, args.ktx2)? {
            eprintln!("wrote {}", written.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
