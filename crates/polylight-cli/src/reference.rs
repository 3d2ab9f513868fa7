//! `polylight reference`: the Monte Carlo ground truth of a scene, as an EXR with the variance
//! of every pixel's mean (what `polylight compare` reads as B's standard error).

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use polylight_render::reference_render::VARIANCE_PREFIX;
use polylight_render::{ImageFormat, ReferenceSettings, Scene, render_reference, write_image, write_reference_exr};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `polylight reference`.
#[derive(clap::Args)]
pub struct ReferenceArgs {
    /// Scene file (TOML) [default: the built-in default scene].
    scene: Option<PathBuf>,
    /// Output: .exr (mean as R, G, B and its variance as var.R, var.G, var.B, linear f32) or
    /// .png (the mean only, exposed and tonemapped like `polylight render`'s PNG).
    #[arg(long)]
    out: PathBuf,
    /// Also write the tonemapped mean to this PNG (as `polylight render` tonemaps).
    #[arg(long)]
    preview: Option<PathBuf>,
    /// Samples per pixel (each one MIS iteration per light: a cosine, a visible-normal and a
    /// light sample).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    spp: u32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: u32,
    /// Cast shadow rays (default: no occlusion, which is what LTC computes).
    #[arg(long)]
    shadows: bool,
    /// Seed of the per-pixel generators.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: &ReferenceArgs) -> Result<ExitCode> {
    // Refuse a bad extension before spending time on the render.
    let format = ImageFormat::from_path(&args.out)?;
    if let Some(preview) = &args.preview
        && ImageFormat::from_path(preview)? != ImageFormat::Png
    {
        bail!("{}: the preview is a PNG; use .png", preview.display());
    }
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let settings = ReferenceSettings {
        width: args.width,
        height: args.height,
        samples_per_pixel: args.spp,
        shadows: args.shadows,
        seed: args.seed,
        ..ReferenceSettings::default()
    };
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(u64::from(args.spp)) };
    bar.set_style(
        ProgressStyle::with_template("reference {bar:40} {pos}/{len} spp, {elapsed} elapsed, eta {eta}")
            .expect("static template"),
    );
    let start = Instant::now();
    let render = render_reference(&scene, &settings, |p| bar.set_position(u64::from(p.samples_per_pixel)))
        .with_context(|| format!("rendering the reference of {}", scene_name(args)))?;
    let elapsed = start.elapsed();
    bar.finish_and_clear();
    eprintln!(
        "rendered the reference of {} at {}x{}, {} spp{}, in {:.2} s ({} lights, {} objects)",
        scene_name(args),
        args.width,
        args.height,
        args.spp,
        if args.shadows { " with shadows" } else { ", no shadows" },
        elapsed.as_secs_f64(),
        scene.lights.len() + scene.shape_lights.len(),
        scene.objects.len()
    );
    eprintln!(
        "mean relative standard error: {:.4}% (pixels above 1% of the mean luminance)",
        100.0 * render.mean_relative_stderr()
    );
    if render.non_finite_samples > 0 || render.light_failures > 0 {
        bail!(
            "{} non-finite samples and {} light failures: the reference is not trustworthy",
            render.non_finite_samples,
            render.light_failures
        );
    }
    match format {
        ImageFormat::Exr => write_reference_exr(&args.out, &render),
        ImageFormat::Png => write_image(&args.out, &render.mean, scene.camera.exposure_ev),
    }
    .with_context(|| format!("writing the reference of {}", scene_name(args)))?;
    match format {
        ImageFormat::Exr => eprintln!("wrote {} (variance of the mean in {VARIANCE_PREFIX}R/G/B)", args.out.display()),
        ImageFormat::Png => eprintln!("wrote {} (tonemapped mean, no variance)", args.out.display()),
    }
    if let Some(preview) = &args.preview {
        write_image(preview, &render.mean, scene.camera.exposure_ev)
            .with_context(|| format!("writing the preview of {}", scene_name(args)))?;
        eprintln!("wrote {} (tonemapped mean)", preview.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn scene_name(args: &ReferenceArgs) -> String {
    args.scene.as_ref().map_or_else(|| "the default scene".to_owned(), |p| p.display().to_string())
}
