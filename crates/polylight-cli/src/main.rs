//! `polylight`: fit LTC tables, evaluate area-light shading, render scenes (LTC, or the Monte
//! Carlo reference) and compare images from the command line.

mod compare;
mod eval;
mod export;
mod fit;
mod prefilter;
mod reference;
mod render;
mod shading_args;
mod table_out;
mod textured;
mod view;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Polygonal area lights with Linearly Transformed Cosines.
#[derive(Parser)]
#[command(name = "polylight", version, about)]
struct Cli {
    /// With no command, renders the built-in default scene to `polylight.png` (as `render`).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Fit an LTC table for GGX.
    Fit(fit::FitArgs),
    /// Prefilter a light's texture (PNG/EXR) into the blurred levels textured lights read (.pltex).
    Prefilter(prefilter::PrefilterArgs),
    /// Write a table (default: the shipped GGX table) as KTX2, DDS, JSON or source arrays.
    Export(export::ExportArgs),
    /// Evaluate shading queries read as JSON Lines on stdin.
    Eval(eval::EvalArgs),
    /// Compare image A with reference image B: relative error, RMSE, a heat map.
    Compare(compare::CompareArgs),
    /// Render a scene (TOML; default: the built-in scene) to EXR or PNG.
    Render(render::RenderArgs),
    /// Render a scene's Monte Carlo ground truth (direct light, MIS) to EXR with its variance.
    Reference(reference::ReferenceArgs),
    /// Open the interactive viewer: LTC in real time, the Monte Carlo reference one key away.
    View(view::ViewArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Fit(args)) => fit::run(&args),
        Some(Command::Prefilter(args)) => prefilter::run(&args),
        Some(Command::Eval(args)) => eval::run(&args),
        Some(Command::Export(args)) => export::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Reference(args)) => reference::run(&args),
        Some(Command::View(args)) => view::run(&args),
        None => render::run(&render::RenderArgs::default_job()),
    };
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("polylight: {error:#}");
            ExitCode::FAILURE
        }
    }
}
