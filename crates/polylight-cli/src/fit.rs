//! `polylight fit`: fit a GGX table and write it.

use anyhow::{Context, Result};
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
    /// Output table file (.pltc).
    #[arg(long)]
    out: PathBuf,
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
    let mut options = FitOptions { size: usize::from(args.size), ..FitOptions::default() };
    options.cell.brdf_samples_per_axis = usize::from(args.brdf_samples);
    options.cell.uniform_samples_per_axis = usize::from(args.uniform_samples);
    let provenance = format!(
        "polylight {} fit: `polylight fit --size {} --out {}`; GGX, height-correlated Smith G2, L3 metric; settings {:?}",
        env!("CARGO_PKG_VERSION"),
        args.size,
        args.out.file_name().map(|n| n.to_string_lossy()).unwrap_or_default(),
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
    table.write(&args.out).with_context(|| format!("writing {}", args.out.display()))?;
    eprint!("{report}");
    eprintln!("wrote {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}
