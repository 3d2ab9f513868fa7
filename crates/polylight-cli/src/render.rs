//! `polylight render`: render a scene to EXR or PNG.

use anyhow::{Context, Result, bail};
use polylight_render::{ImageFormat, Scene, render_cpu, write_image};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Which renderer to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// wgpu (not built yet).
    Gpu,
    /// The CPU ray caster with LTC shading.
    Cpu,
}

/// Arguments of `polylight render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// Scene file (TOML) [default: the built-in default scene].
    scene: Option<PathBuf>,
    /// Output image; the extension picks the format: .exr (linear HDR, f32) or .png
    /// (exposure, ACES fitted tonemap, sRGB, 8-bit).
    #[arg(long, default_value = "polylight.png")]
    out: PathBuf,
    /// Renderer [default: the GPU where one is built, else the CPU; today the CPU].
    #[arg(long, value_enum)]
    backend: Option<Backend>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: u32,
}

impl RenderArgs {
    /// The built-in default job (`polylight` with no arguments): the default scene at 1280x720
    /// to `polylight.png`, on the best available backend.
    pub fn default_job() -> Self {
        Self { scene: None, out: PathBuf::from("polylight.png"), backend: None, width: 1280, height: 720 }
    }
}

pub fn run(args: &RenderArgs) -> Result<ExitCode> {
    match args.backend {
        Some(Backend::Gpu) => bail!("the GPU backend is not built yet; use --backend cpu"),
        Some(Backend::Cpu) => {}
        None => eprintln!("polylight: rendering on the CPU (GPU backend not built yet)"),
    }
    // Refuse a bad extension before spending time on the render.
    ImageFormat::from_path(&args.out)?;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let start = Instant::now();
    let render = render_cpu(&scene, args.width, args.height);
    let elapsed = start.elapsed();
    eprintln!(
        "rendered {}x{} on the CPU in {:.1} ms ({} lights, {} objects)",
        args.width,
        args.height,
        elapsed.as_secs_f64() * 1e3,
        scene.lights.len(),
        scene.objects.len()
    );
    if render.non_finite_pixels > 0 {
        eprintln!("polylight: warning: {} non-finite pixels written as 0", render.non_finite_pixels);
    }
    write_image(&args.out, &render.image, scene.camera.exposure_ev)
        .with_context(|| format!("writing the render of {}", scene_name(args)))?;
    eprintln!("wrote {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

fn scene_name(args: &RenderArgs) -> String {
    args.scene.as_ref().map_or_else(|| "the default scene".to_owned(), |p| p.display().to_string())
}
