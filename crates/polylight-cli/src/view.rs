//! `polylight view`: the interactive real-time viewer (`polylight_viewer`).

use crate::shading_args::ShadingArgs;
use anyhow::{Context, Result};
use polylight_render::Scene;
use polylight_viewer::session::LtcBackend;
use polylight_viewer::{ViewerOptions, script};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `polylight view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// Scene file (TOML) [default: the built-in default scene].
    scene: Option<PathBuf>,
    /// Window width in pixels.
    #[arg(long, default_value_t = 1280, value_parser = clap::value_parser!(u32).range(1..=16384))]
    width: u32,
    /// Window height in pixels.
    #[arg(long, default_value_t = 720, value_parser = clap::value_parser!(u32).range(1..=16384))]
    height: u32,
    /// Run the commands of FILE, one per frame (see `polylight_viewer::script`), then close.
    #[arg(long)]
    script: Option<PathBuf>,
    /// With --script: stay open when the script ends.
    #[arg(long)]
    keep_open: bool,
    /// Where "Save scene" (Ctrl+S) writes [default: SCENE's name + `_edited.toml`].
    #[arg(long)]
    save_to: Option<PathBuf>,
    /// Where "Screenshot" (P) writes.
    #[arg(long, default_value = "polylight_view.png")]
    screenshot_to: PathBuf,
    /// What shades the LTC view: `auto` is the CPU kernel on a software adapter (lavapipe),
    /// the GPU otherwise; the panel switches it too.
    #[arg(long, value_enum, default_value_t = Shading::Auto)]
    shading: Shading,
    /// The table, and the horizon treatment and specular mode the viewer starts in.
    #[command(flatten)]
    shading_options: ShadingArgs,
}

/// `--shading`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Shading {
    Auto,
    Gpu,
    Cpu,
}

pub fn run(args: &ViewArgs) -> Result<ExitCode> {
    // Flags are checked before the scene is read or a window opens.
    let shading = args.shading_options.options()?;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let mut options = ViewerOptions::new(scene);
    options.size = (args.width, args.height);
    options.shading = shading;
    if let Some(path) = &args.script {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        options.script = Some(script::parse(&text, &path.display().to_string())?);
        options.quit_after_script = !args.keep_open;
    }
    options.save_path = args.save_to.clone().unwrap_or_else(|| match &args.scene {
        Some(p) => p.with_file_name(format!("{}_edited.toml", p.file_stem().unwrap_or_default().to_string_lossy())),
        None => PathBuf::from("default_edited.toml"),
    });
    options.screenshot_path = args.screenshot_to.clone();
    options.backend = match args.shading {
        Shading::Auto => None,
        Shading::Gpu => Some(LtcBackend::Gpu),
        Shading::Cpu => Some(LtcBackend::Cpu),
    };
    // Texture paths in the scene are relative to its folder: saving elsewhere rewrites them.
    options.scene_dir = args.scene.as_ref().map(|p| p.parent().unwrap_or(std::path::Path::new(".")).to_path_buf());
    polylight_viewer::run(options)?;
    Ok(ExitCode::SUCCESS)
}
