//! `polylight render`: render a scene to EXR or PNG.

use crate::shading_args::ShadingArgs;
use anyhow::{Context, Result};
use polylight::SpecularMode;
use polylight_gpu::{GpuError, GpuRenderer};
use polylight_render::{HdrImage, ImageFormat, Scene, render_cpu, write_image};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Which renderer to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// wgpu: rasterised visibility, LTC shading in WGSL (any Vulkan, Metal, DX12 or GL adapter,
    /// including the llvmpipe software rasteriser).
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
    /// Renderer [default: the GPU when wgpu finds an adapter, else the CPU].
    #[arg(long, value_enum)]
    backend: Option<Backend>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: u32,
    /// The table, horizon treatment and specular mode.
    #[command(flatten)]
    shading: ShadingArgs,
}

impl RenderArgs {
    /// The built-in default job (`polylight` with no arguments): the default scene at 1280x720
    /// to `polylight.png`, on the best available backend.
    pub fn default_job() -> Self {
        Self {
            scene: None,
            out: PathBuf::from("polylight.png"),
            backend: None,
            width: 1280,
            height: 720,
            shading: ShadingArgs::default(),
        }
    }
}

pub fn run(args: &RenderArgs) -> Result<ExitCode> {
    // Refuse a bad extension before spending time on the render.
    ImageFormat::from_path(&args.out)?;
    let shading = args.shading.options()?;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let gpu = match args.backend {
        Some(Backend::Cpu) => None,
        Some(Backend::Gpu) => Some(GpuRenderer::new().context("--backend gpu")?),
        None => match GpuRenderer::new() {
            Ok(gpu) => Some(gpu),
            Err(GpuError::NoAdapter(why)) => {
                eprintln!("polylight: no GPU adapter ({why}): rendering on the CPU");
                None
            }
            Err(e) => {
                eprintln!("polylight: {e}: rendering on the CPU");
                None
            }
        },
    };
    let start = Instant::now();
    let gpu = gpu.map(|g| g.with_shading(&shading));
    let (image, non_finite_pixels, device) = match &gpu {
        Some(gpu) => {
            eprintln!("polylight: rendering on the GPU ({}, {:?})", gpu.adapter_name(), gpu.backend());
            let render = gpu
                .render_detailed(&scene, args.width, args.height)
                .with_context(|| format!("rendering {} on the GPU", scene_name(args)))?;
            (render.image, render.non_finite_pixels, "the GPU")
        }
        None => {
            let render = render_cpu(&scene, args.width, args.height, &shading);
            let device =
                if shading.specular() == SpecularMode::TABLE { "the CPU" } else { "the CPU (f64, per-light specular)" };
            (render.image, render.non_finite_pixels, device)
        }
    };
    report(args, &scene, device, start.elapsed(), non_finite_pixels);
    write(args, &scene, &image)
}

fn report(args: &RenderArgs, scene: &Scene, device: &str, elapsed: std::time::Duration, non_finite_pixels: usize) {
    eprintln!(
        "rendered {}x{} on {device} in {:.1} ms ({} lights, {} objects)",
        args.width,
        args.height,
        elapsed.as_secs_f64() * 1e3,
        scene.lights.len() + scene.shape_lights.len(),
        scene.objects.len()
    );
    if non_finite_pixels > 0 {
        eprintln!("polylight: warning: {non_finite_pixels} non-finite pixels written as 0");
    }
}

fn write(args: &RenderArgs, scene: &Scene, image: &HdrImage) -> Result<ExitCode> {
    write_image(&args.out, image, scene.camera.exposure_ev)
        .with_context(|| format!("writing the render of {}", scene_name(args)))?;
    eprintln!("wrote {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

fn scene_name(args: &RenderArgs) -> String {
    args.scene.as_ref().map_or_else(|| "the default scene".to_owned(), |p| p.display().to_string())
}
