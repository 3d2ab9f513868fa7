//! # polylight-viewer: `polylight view`, the interactive real-time viewer
//!
//! A winit window drawn with wgpu: the scene shaded by LTC with `polylight_gpu` every time
//! the view or the scene changes, an egui panel to edit lights and materials, and the truth
//! one key away.
//!
//! ## Example
//!
//! Open the built-in scene in a 960x540 window (`no_run`: it needs a display and an adapter):
//!
//! ```no_run
//! use polylight_render::Scene;
//! use polylight_viewer::{ViewerOptions, missing_display, run};
//!
//! if let Some(why) = missing_display() {
//!     eprintln!("no window: {why}; `polylight render` works headless");
//! }
//! let mut options = ViewerOptions::new(Scene::default_scene());
//! options.size = (960, 540);
//! run(options)?; // returns when the window is closed
//! # Ok::<(), polylight_viewer::ViewerError>(())
//! ```
//!
//! - **Camera** ([`orbit`]): left drag orbits about `look_at`, right (or shift) drag pans,
//!   the wheel zooms, `R` resets to the scene's camera.
//! - **Editing** ([`session`], [`light_edit`], [`controls`]): click a light (or an object) to
//!   select it; ctrl + drag moves a light, ctrl + right drag rotates it, ctrl + wheel scales it;
//!   the panel sets colour, intensity, vertex count (3..16, regular, or each vertex in the
//!   light's plane), one/two-sided, and the selected object's roughness, metallic and base
//!   colour. Every edited light is validated like a loaded one. Shape lights (tubes, disks,
//!   ellipses, spheres; [`shape_edit`]) are listed, picked and moved the same way, and the
//!   panel sets their radius, a tube's endpoints and caps, a disk's normal and sides; textured
//!   quads are polygon lights that stay convex quads (their texture is kept).
//! - **Modes** (`1`/`2`/`3`): LTC; the progressive Monte Carlo reference of the same view
//!   ([`reference_worker`], accumulating while the view is still); their difference as
//!   `polylight compare`'s heat map. Clipping: exact or the sphere approximation of polygon
//!   lights (`polylight_gpu::GpuFrame::set_horizon`). Specular: the table's or per light
//!   (`polylight::SpecularMode`, `GpuFrame::set_specular`; on the CPU path the f64 renderer).
//! - **Overlay**: ms per frame, the LTC render time and the GPU adapter.
//! - **Files**: `P` saves the view as a PNG (the same exposure, ACES fit and sRGB as
//!   `polylight render`), `Ctrl+S` the edited scene as TOML ([`scene_toml`]; shape lights and
//!   light textures included, texture paths made absolute when saving to another folder).
//! - **Scripts** ([`script`]): `--script FILE` drives the same input path for tests and demos.
//!
//! Without a display or an adapter, [`run`] returns a one-line [`ViewerError`] that says what
//! is missing and that `polylight render` works headless.

pub mod app;
pub mod controls;
pub mod error;
pub mod finished_frame;
pub mod light_edit;
pub mod orbit;
pub mod panel;
pub mod picking;
pub mod present;
pub mod present_shader;
pub mod readback;
pub mod reference_worker;
pub mod scene_toml;
pub mod script;
pub mod session;
pub mod shape_edit;

pub use error::ViewerError;
use polylight_render::Scene;
use std::path::PathBuf;

/// What to open and how.
#[derive(Clone, Debug)]
pub struct ViewerOptions {
    /// The scene to view.
    pub scene: Scene,
    /// Window size in physical pixels.
    pub size: (u32, u32),
    /// Scripted steps, if any.
    pub script: Option<Vec<script::Step>>,
    /// Close when the script has run out (else stay open for the user).
    pub quit_after_script: bool,
    /// Default path of "Save scene".
    pub save_path: PathBuf,
    /// The folder of the scene file (its texture paths are relative to it); `None` for the
    /// built-in scene or the working directory.
    pub scene_dir: Option<PathBuf>,
    /// Default path of "Screenshot".
    pub screenshot_path: PathBuf,
    /// Which processor shades the LTC view at start; `None` picks the CPU kernel when the
    /// window's adapter is a software one (lavapipe, WARP), the GPU otherwise.
    pub backend: Option<session::LtcBackend>,
    /// The LTC table both backends shade with, and the horizon treatment and specular mode the
    /// session starts in (the panel and the script change those two).
    pub shading: polylight::ShadingOptions,
}

impl ViewerOptions {
    /// `scene` at 1280x720, no script, saving to `scene_edited.toml` and `polylight_view.png`.
    #[must_use]
    pub fn new(scene: Scene) -> Self {
        Self {
            scene,
            size: (1280, 720),
            script: None,
            quit_after_script: false,
            save_path: PathBuf::from("scene_edited.toml"),
            scene_dir: None,
            screenshot_path: PathBuf::from("polylight_view.png"),
            backend: None,
            shading: polylight::ShadingOptions::default(),
        }
    }
}

/// Why there is no display to open a window on, if we can tell before trying: on Linux and the
/// BSDs, neither `DISPLAY` (X11) nor `WAYLAND_DISPLAY` is set.
#[must_use]
pub fn missing_display() -> Option<String> {
    let unix_desktop = cfg!(all(unix, not(target_os = "macos"), not(target_os = "ios"), not(target_os = "android")));
    let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
    (unix_desktop && !set("DISPLAY") && !set("WAYLAND_DISPLAY"))
        .then(|| "neither DISPLAY nor WAYLAND_DISPLAY is set".to_owned())
}

/// Opens the window and runs until it is closed (or the script quits).
pub fn run(options: ViewerOptions) -> Result<(), ViewerError> {
    if let Some(why) = missing_display() {
        return Err(ViewerError::NoDisplay(why));
    }
    let event_loop = winit::event_loop::EventLoop::new().map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    let mut app = app::App::new(options);
    event_loop.run_app(&mut app).map_err(|e| ViewerError::Start(e.to_string()))?;
    app.error.take().map_or(Ok(()), Err)
}
