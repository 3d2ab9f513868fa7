//! `polylight compare`: error statistics and a heat map of image A against image B (the
//! reference), with an optional pass/fail threshold.

mod heatmap;

use anyhow::{Result, bail};
use polylight_scene::compare::{self as metric, CompareStats, EPS_FRACTION};
use polylight_scene::image_in::read_linear_image;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const DEFINITIONS: &str = "\
Images: EXR (f16/f32 R, G, B channels; alpha ignored) or PNG (sRGB-encoded, decoded to linear),
told apart by content. B is the reference. If B's EXR has channels var.R, var.G, var.B (or
variance.*, or R, G, B in a layer named `var` or `variance`) they are the per-pixel variance of
B's mean.

Statistics:
  relative error of a pixel  mean over R, G, B of |a - b| / max(|b|, eps), where
                             eps = 1e-3 x B's mean luminance (Rec. 709 weights)
  mean, median, p90, p99     over all pixels; percentiles are nearest-rank
  RMSE                       sqrt of the mean of (a - b)^2 over all pixels and channels (linear)
  outside k                  fraction of pixels with |a - b| > k sqrt(var) in any channel
                             (only when B has a variance)
The heat map shows the relative error through viridis, from 0 (dark purple) to --heatmap-max
(yellow, and everything above it).
Exit status: 1 when --threshold is given and the mean relative error exceeds it, or on an error;
otherwise 0.";

/// Arguments of `polylight compare`.
#[derive(clap::Args)]
#[command(after_help = DEFINITIONS)]
pub struct CompareArgs {
    /// The image under test (EXR or PNG).
    a: PathBuf,
    /// The reference image (EXR or PNG), optionally with a variance.
    b: PathBuf,
    /// Fail (exit status 1) when the mean relative error exceeds this.
    #[arg(long, value_parser = non_negative)]
    threshold: Option<f64>,
    /// Standard errors for the outside-k fraction.
    #[arg(long, default_value_t = 3.0, value_parser = positive)]
    k: f64,
    /// Heat-map PNG to write [default: `<A stem>_vs_<B stem>_diff.png` next to A].
    #[arg(long)]
    heatmap: Option<PathBuf>,
    /// Relative error shown as the top colour of the heat map.
    #[arg(long, default_value_t = 0.1, value_parser = positive)]
    heatmap_max: f64,
    /// Print the statistics as one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

fn parse_finite(s: &str) -> Result<f64, String> {
    s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{s}` is not a finite number"))
}

fn positive(s: &str) -> Result<f64, String> {
    parse_finite(s).and_then(|v| if v > 0.0 { Ok(v) } else { Err(format!("{v} is not positive")) })
}

fn non_negative(s: &str) -> Result<f64, String> {
    parse_finite(s).and_then(|v| if v >= 0.0 { Ok(v) } else { Err(format!("{v} is negative")) })
}

/// The JSON report: the statistics, the threshold and the verdict.
#[derive(Serialize)]
struct Report<'a> {
    #[serde(flatten)]
    stats: &'a CompareStats,
    threshold: Option<f64>,
    passed: bool,
    heatmap: &'a Path,
}

/// `<A stem>_vs_<B stem>_diff.png` in A's folder.
fn default_heatmap(a: &Path, b: &Path) -> PathBuf {
    let stem = |p: &Path| p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    a.with_file_name(format!("{}_vs_{}_diff.png", stem(a), stem(b)))
}

pub fn run(args: &CompareArgs) -> Result<ExitCode> {
    let a = read_linear_image(&args.a)?;
    let b = read_linear_image(&args.b)?;
    if (a.width, a.height) != (b.width, b.height) {
        bail!(
            "the images differ in size: A ({}) is {}x{}, B ({}) is {}x{}",
            args.a.display(),
            a.width,
            a.height,
            args.b.display(),
            b.width,
            b.height
        );
    }
    let eps = metric::reference_eps(&b.rgb);
    if eps <= metric::EPS_MIN {
        eprintln!(
            "polylight compare: warning: B ({}) is black, so eps is its floor {:e}: every non-black pixel of A has a \
             relative error near |a| / {:e}; judge by the RMSE instead",
            args.b.display(),
            metric::EPS_MIN,
            metric::EPS_MIN
        );
    }
    let rel = metric::relative_errors(&a.rgb, &b.rgb, eps);
    let stats = metric::compare((a.width, a.height), &a.rgb, &b.rgb, b.variance.as_deref(), &rel, eps, args.k);
    let heatmap = args.heatmap.clone().unwrap_or_else(|| default_heatmap(&args.a, &args.b));
    heatmap::write(&heatmap, a.width, a.height, &rel, args.heatmap_max)?;
    let passed = args.threshold.is_none_or(|t| stats.mean_rel <= t);

    if args.json {
        let report = Report { stats: &stats, threshold: args.threshold, passed, heatmap: &heatmap };
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print_text(args, &stats, &heatmap);
    }
    match args.threshold {
        Some(t) if !passed => {
            eprintln!("polylight compare: FAILED: mean relative error {:.6} exceeds threshold {t}", stats.mean_rel);
            Ok(ExitCode::FAILURE)
        }
        _ => Ok(ExitCode::SUCCESS),
    }
}

fn print_text(args: &CompareArgs, s: &CompareStats, heatmap: &Path) {
    println!("A: {}\nB: {} (reference)\nsize: {}x{}", args.a.display(), args.b.display(), s.width, s.height);
    let why = if s.eps <= metric::EPS_MIN {
        "the floor: B is black".to_owned()
    } else {
        format!("{EPS_FRACTION} x B's mean luminance")
    };
    println!("relative error per pixel, mean over R, G, B of |a-b| / max(|b|, eps), eps = {:.3e} ({why}):", s.eps);
    println!(
        "  mean    {:.6}\n  median  {:.6}\n  p90     {:.6}\n  p99     {:.6}",
        s.mean_rel, s.median_rel, s.p90_rel, s.p99_rel
    );
    println!("RMSE (linear, all channels): {:.6e}", s.rmse);
    match s.outside_k {
        Some(f) => println!("outside {} standard errors of B: {:.4}% of pixels", s.k, 100.0 * f),
        None => println!("outside {} standard errors of B: - (B has no variance)", s.k),
    }
    println!("heat map: {} (viridis, 0 to {})", heatmap.display(), args.heatmap_max);
    if let Some(t) = args.threshold {
        let verdict = if s.mean_rel <= t { "passed" } else { "FAILED" };
        println!("threshold {t} on the mean relative error: {verdict}");
    }
}
