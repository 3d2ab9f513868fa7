//! The window: winit 0.30's [`ApplicationHandler`], the wgpu surface, egui, and the frame loop
//! that renders LTC through `polylight_gpu`, accumulates the reference and runs scripts.
//!
//! Keys (when egui does not have the keyboard): `R` reset the camera, `1`/`2`/`3` (or `Tab`)
//! the modes LTC / reference / difference, `H` hide (or show) the panel, overlay and outlines,
//! `P` screenshot, `Ctrl+S` save the scene, `Escape` clear the selection.

use crate::ViewerOptions;
use crate::controls::{Button, Modifiers, Mouse};
use crate::error::ViewerError;
use crate::finished_frame::FinishedFrame;
use crate::panel::{self, PanelState, Request, Stats};
use crate::present::{PresentParams, PresentUniform, Presenter};
use crate::readback::ChannelOrder;
use crate::reference_worker::ReferenceWorker;
use crate::scene_toml;
use crate::script::Step;
use crate::session::{Action, Clipping, LtcBackend, Mode, Session};
use glam::DVec3;
use polylight_gpu::{GpuFrame, GpuRenderer};
use polylight_render::{HdrImage, VisibilityCache};
use polylight_scene::compare::{mean_relative_error, reference_eps};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// Frames averaged by the overlay's frame time.
const FRAME_WINDOW: usize = 30;

/// The window, its surface and device, and egui.
struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    presenter: Presenter,
    /// CPU-shaded LTC views as the window's bytes, where the window takes them.
    finished: Option<FinishedFrame>,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
}

/// What is in the LTC texture: the session revision and size it was rendered for.
type LtcKey = (u64, u32, u32);

/// A running `bench`, `bench-drag` or `bench-orbit` step.
struct Bench {
    /// What moves before each frame (back and forth); `None` re-renders the same view.
    motion: Option<Motion>,
    left: u32,
    frames: u32,
    total: Duration,
    ltc: Duration,
}

/// A bench's move before each frame.
#[derive(Clone, Copy, Debug)]
enum Motion {
    /// `bench-drag`: the selected light moved by this much.
    Light(DVec3),
    /// `bench-orbit`: the camera orbited by this many pixels of mouse drag (every ray cast again).
    Orbit(f64),
}

impl Motion {
    fn action(self) -> Action {
        match self {
            Self::Light(step) => Action::MoveLight(step),
            Self::Orbit(pixels) => Action::Orbit(pixels, 0.0),
        }
    }

    /// The move that undoes this one.
    fn back(self) -> Self {
        match self {
            Self::Light(step) => Self::Light(-step),
            Self::Orbit(pixels) => Self::Orbit(-pixels),
        }
    }

    fn step_name(motion: Option<Self>) -> &'static str {
        match motion {
            None => "bench",
            Some(Self::Light(_)) => "bench-drag",
            Some(Self::Orbit(_)) => "bench-orbit",
        }
    }
}

impl Bench {
    /// `frames` frames to time, making `motion` (then its undoing, alternately) before each.
    fn new(frames: u32, motion: Option<Motion>) -> Self {
        Self { motion, left: frames, frames: 0, total: Duration::ZERO, ltc: Duration::ZERO }
    }
}

/// The viewer application.
pub struct App {
    options: ViewerOptions,
    session: Session,
    gpu: Option<GpuRenderer>,
    gfx: Option<Gfx>,
    mouse: Mouse,
    worker: ReferenceWorker,
    ltc_key: Option<LtcKey>,
    /// The LTC frame, drawn on the window's device and presented from its own target.
    ltc_frame: Option<GpuFrame>,
    /// The LTC image read back for the session revision it shows (difference statistics).
    ltc_image: Option<(u64, HdrImage)>,
    /// How many images `ltc_image` has held (a forced re-render keeps the revision).
    ltc_images: u64,
    /// A CPU-shaded `ltc_image` not yet uploaded to the presenter (only the reference and
    /// difference modes read it there).
    ltc_upload_pending: bool,
    /// The CPU-shaded view's primary visibility, reshaded while only lights and materials change.
    visibility: VisibilityCache,
    /// Where the next presented frame is saved as the window shows it (`window-shot`).
    window_shot: Option<PathBuf>,
    reference_eps: f32,
    panel: PanelState,
    stats: Stats,
    frame_times: VecDeque<Duration>,
    last_frame: Option<Instant>,
    script: VecDeque<Step>,
    wait_frames: u32,
    bench: Option<Bench>,
    /// Set when the viewer must stop with an error.
    pub error: Option<ViewerError>,
}

impl App {
    /// A viewer for `options` (the window opens when the event loop resumes).
    #[must_use]
    pub fn new(options: ViewerOptions) -> Self {
        let mut session = Session::new(options.scene.clone());
        session.clipping = match options.shading.horizon() {
            polylight::Horizon::Clip => Clipping::Exact,
            polylight::Horizon::SphereApproximation => Clipping::Sphere,
        };
        session.specular = options.shading.specular();
        let panel = PanelState {
            screenshot_path: options.screenshot_path.display().to_string(),
            scene_path: options.save_path.display().to_string(),
            heat_max: 0.1,
            status: String::new(),
            hidden: false,
        };
        let script = options.script.clone().unwrap_or_default().into();
        Self {
            options,
            session,
            gpu: None,
            gfx: None,
            mouse: Mouse::default(),
            worker: ReferenceWorker::default(),
            ltc_key: None,
            ltc_frame: None,
            ltc_image: None,
            ltc_images: 0,
            ltc_upload_pending: false,
            visibility: VisibilityCache::new(),
            window_shot: None,
            reference_eps: 1e-12,
            panel,
            stats: Stats::default(),
            frame_times: VecDeque::new(),
            last_frame: None,
            script,
            wait_frames: 0,
            bench: None,
            error: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewerError) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title("polylight view")
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| ViewerError::NoDisplay(e.to_string()))?);
        let mut desc =
            wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(event_loop.owned_display_handle()));
        desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::Start(format!("no window surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: Some(&surface),
            force_fallback_adapter: false,
            apply_limit_buckets: false,
        }))
        .map_err(|e| ViewerError::NoAdapter(format!("none can draw to the window: {e}")))?;
        // One device for the window and the renderer, with what the renderer wants (f32 table
        // filtering where the adapter has it), so LTC frames are presented without a readback.
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("polylight view"),
            required_features: GpuRenderer::required_features(&adapter),
            ..Default::default()
        }))
        .map_err(|e| ViewerError::Start(format!("the adapter {} gave no device: {e}", adapter.get_info().name)))?;
        let caps = surface.get_capabilities(&adapter);
        // A linear (non-sRGB) target: the present shader writes the PNG's sRGB bytes itself,
        // and egui blends in that space.
        let format = caps.formats.iter().copied().find(|f| !f.is_srgb()).or(caps.formats.first().copied());
        let format = format.ok_or_else(|| ViewerError::Start("the window surface offers no format".into()))?;
        let size = window.inner_size();
        // No vsync where possible, so the overlay shows the true cost of a frame.
        let present_mode = [wgpu::PresentMode::Immediate, wgpu::PresentMode::Mailbox]
            .into_iter()
            .find(|m| caps.present_modes.contains(m))
            .unwrap_or(wgpu::PresentMode::Fifo);
        let finished = FinishedFrame::for_window(format, caps.usages);
        // COPY_SRC where offered, for `window-shot`.
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | if finished.is_some() { FinishedFrame::USAGE } else { wgpu::TextureUsages::empty() }
                | (caps.usages & wgpu::TextureUsages::COPY_SRC),
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        surface.configure(&device, &config);
        let gpu = GpuRenderer::from_device(&adapter, device.clone(), queue.clone())
            .map_err(|e| ViewerError::NoAdapter(e.to_string()))?
            .with_shading(&self.options.shading);
        let info = adapter.get_info();
        self.stats.adapter = format!("{} ({:?})", info.name, info.backend);
        // A software adapter runs our CPU kernel's work several times slower than the kernel
        // itself (1280x720 default scene: lavapipe about 220 ms, `render_cpu` about 30 ms).
        let software = info.device_type == wgpu::DeviceType::Cpu;
        self.session.backend = self.options.backend.unwrap_or(if software { LtcBackend::Cpu } else { LtcBackend::Gpu });
        let egui_ctx = egui::Context::default();
        if software {
            // Soft window shadows are large blended meshes: about 4 ms of a 1280x720 frame on
            // lavapipe.
            egui_ctx.all_styles_mut(|s| {
                s.visuals.window_shadow = egui::epaint::Shadow::NONE;
                s.visuals.popup_shadow = egui::epaint::Shadow::NONE;
            });
        }
        let max_side = device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
        let presenter = Presenter::new(&device);
        self.gpu = Some(gpu);
        self.gfx = Some(Gfx {
            window,
            surface,
            device,
            queue,
            config,
            presenter,
            finished,
            egui_ctx,
            egui_state,
            egui_renderer,
        });
        Ok(())
    }

    fn view_size(&self) -> (u32, u32) {
        self.gfx.as_ref().map_or((1, 1), |g| (g.config.width, g.config.height))
    }

    fn view_f64(&self) -> (f64, f64) {
        let (w, h) = self.view_size();
        (f64::from(w), f64::from(h))
    }

    fn act(&mut self, action: &Action) {
        if let Err(e) = self.session.apply(action) {
            self.panel.status = e.to_string();
        }
    }

    fn mouse_moved(&mut self, x: f64, y: f64) {
        let view = self.view_f64();
        for a in self.mouse.moved(x, y, &self.session, view) {
            self.act(&a);
        }
    }

    fn mouse_released(&mut self, button: Button) {
        let view = self.view_f64();
        let frame = self.ltc_frame.as_ref();
        let pick = |x: f64, y: f64| object_at(frame, x, y);
        let actions = self.mouse.release(button, &self.session, view, &pick);
        for a in actions {
            self.act(&a);
        }
    }

    fn key(&mut self, name: &str, event_loop: &ActiveEventLoop) {
        match name {
            "r" => self.act(&Action::ResetCamera),
            "1" => self.act(&Action::SetMode(Mode::Ltc)),
            "2" => self.act(&Action::SetMode(Mode::Reference)),
            "3" => self.act(&Action::SetMode(Mode::Difference)),
            "tab" => {
                let next = match self.session.mode {
                    Mode::Ltc => Mode::Reference,
                    Mode::Reference => Mode::Difference,
                    Mode::Difference => Mode::Ltc,
                };
                self.act(&Action::SetMode(next));
            }
            "h" => self.panel.hidden = !self.panel.hidden,
            "p" => self.request(Request::Screenshot, event_loop),
            "ctrl+s" => self.request(Request::SaveScene, event_loop),
            "escape" => self.act(&Action::Select(None)),
            _ => {}
        }
    }

    fn request(&mut self, request: Request, _event_loop: &ActiveEventLoop) {
        let result = match request {
            Request::Screenshot => {
                let path = self.panel.screenshot_path.clone();
                self.screenshot(Path::new(&path)).map(|()| format!("saved {path}"))
            }
            Request::SaveScene => {
                let path = self.panel.scene_path.clone();
                scene_toml::save_from(
                    &self.session.scene_for_render(),
                    Path::new(&path),
                    self.options.scene_dir.as_deref(),
                )
                .map(|()| format!("saved {path}"))
                .map_err(|e| e.to_string())
            }
        };
        self.panel.status = match result {
            Ok(s) => s,
            Err(e) => format!("error: {e}"),
        };
    }

    fn present_params(&self) -> PresentParams {
        PresentParams {
            mode: match self.session.mode {
                Mode::Ltc => 0,
                Mode::Reference => 1,
                Mode::Difference => 2,
            },
            uniform: PresentUniform {
                exposure: 2f64.powf(self.session.camera.camera.exposure_ev) as f32,
                heat_max: self.panel.heat_max as f32,
                eps: self.reference_eps,
                pad: 0.0,
            },
        }
    }

    /// The view as presented (without the egui layer), as a PNG.
    fn screenshot(&mut self, path: &Path) -> Result<(), String> {
        let params = self.present_params();
        let finished = self.finished_view();
        let gfx = self.gfx.as_mut().ok_or("no window")?;
        let shot = if finished { gfx.finished.as_ref().and_then(FinishedFrame::rgb) } else { None };
        let (w, h, rgb) = match shot {
            Some(shot) => shot,
            None => gfx.presenter.screenshot(&gfx.device, &gfx.queue, params)?,
        };
        polylight_scene::image_out::write_rgb8_png(path, &rgb, w, h).map_err(|e| e.to_string())
    }

    /// The options the LTC view is shaded with now: the viewer's table, the session's horizon
    /// treatment and specular mode. A per-light mode the table cannot take (another BRDF's
    /// table) is refused with a message and the table's specular shades instead.
    fn shading(&mut self) -> polylight::ShadingOptions {
        let horizon = match self.session.clipping {
            Clipping::Exact => polylight::Horizon::Clip,
            Clipping::Sphere => polylight::Horizon::SphereApproximation,
        };
        let base = self.options.shading.clone().with_horizon(horizon);
        match base.clone().with_specular(self.session.specular) {
            Ok(shading) => shading,
            Err(e) => {
                eprintln!("polylight view: {e}");
                self.session.specular = polylight::SpecularMode::TABLE;
                base
            }
        }
    }

    /// Re-renders LTC if the view changed (or a bench forces it); returns its time. The
    /// frame is prepared once per window size and scene shape; a camera, light or material
    /// change is a few buffer writes, and the image stays on the device.
    fn update_ltc(&mut self, force: bool) -> Result<Option<Duration>, ViewerError> {
        let (w, h) = self.view_size();
        let key = (self.session.revision, w, h);
        if !force && self.ltc_key == Some(key) {
            return Ok(None);
        }
        let start = Instant::now();
        let scene = self.session.scene_for_render();
        let shading = self.shading();
        if self.session.backend == LtcBackend::Cpu {
            let gfx = self.gfx.as_mut().ok_or_else(|| ViewerError::Start("no window".into()))?;
            if force {
                // A forced re-render (`bench`) measures the whole frame, rays included.
                self.visibility.forget();
            }
            // The new image is written into the old one's memory.
            if let Some((_, old)) = self.ltc_image.take() {
                self.visibility.recycle(old);
            }
            // Per light (exact clipping only) the f32 kernel has no such mode: the f64 renderer.
            let per_light = shading.polygon_specular() != polylight::SpecularMode::TABLE;
            let render = if per_light {
                self.visibility.clear();
                polylight_render::render_cpu_f64(&scene, w, h, &shading)
            } else {
                polylight_render::render_cpu_reusing(&scene, w, h, &shading, &mut self.visibility)
            };
            if gfx.finished.is_some() {
                self.ltc_upload_pending = true;
            } else {
                gfx.presenter.upload_ltc(&gfx.device, &gfx.queue, &render.image);
            }
            // The presenter shows its own texture now; a later GPU frame is prepared afresh.
            self.ltc_frame = None;
            self.ltc_image = Some((self.session.revision, render.image));
            self.ltc_images += 1;
            self.stats.ltc_on = if per_light {
                "the CPU (f64, per-light specular)"
            } else if self.visibility.reused() {
                "the CPU (rays reused)"
            } else {
                "the CPU"
            };
            return Ok(Some(self.ltc_done(key, start)));
        }
        self.stats.ltc_on = "the GPU";
        self.ltc_upload_pending = false;
        self.visibility.clear();
        let gpu = self.gpu.as_ref().ok_or_else(|| ViewerError::Start("no renderer".into()))?;
        let gfx = self.gfx.as_mut().ok_or_else(|| ViewerError::Start("no window".into()))?;
        let err = |e: polylight_gpu::GpuError| ViewerError::Start(e.to_string());
        let same_size = self.ltc_frame.as_ref().is_some_and(|f| (f.width(), f.height()) == (w, h));
        let updated = match &mut self.ltc_frame {
            Some(frame) if same_size => frame.update(&scene).is_ok(),
            _ => false,
        };
        if !updated {
            let frame = gpu.prepare(&scene, w, h).map_err(err)?;
            gfx.presenter.set_ltc_view(&gfx.device, frame.radiance_view(), w, h);
            self.ltc_frame = Some(frame);
        }
        let frame = self.ltc_frame.as_mut().ok_or_else(|| ViewerError::Start("no frame".into()))?;
        frame.set_horizon(shading.horizon());
        frame.set_specular(shading.specular());
        frame.draw().map_err(err)?;
        Ok(Some(self.ltc_done(key, start)))
    }

    /// Whether the window shows the CPU-shaded LTC view as finished bytes (brought up to date
    /// here) rather than through the present pass; otherwise the presenter gets any image it
    /// has not seen.
    fn finished_view(&mut self) -> bool {
        let (revision, exposure_ev) = (self.session.revision, self.session.camera.camera.exposure_ev);
        if self.session.mode == Mode::Ltc
            && self.ltc_frame.is_none()
            && let (Some(gfx), Some((shown, image))) = (self.gfx.as_mut(), &self.ltc_image)
            && *shown == revision
            && (image.width, image.height) == (gfx.config.width, gfx.config.height)
            && let Some(finished) = gfx.finished.as_mut()
        {
            finished.update(self.ltc_images, image, exposure_ev);
            return true;
        }
        self.upload_pending_ltc();
        false
    }

    /// Uploads a CPU-shaded LTC image the presenter has not seen yet.
    fn upload_pending_ltc(&mut self) {
        if !std::mem::take(&mut self.ltc_upload_pending) {
            return;
        }
        if let (Some(gfx), Some((_, image))) = (self.gfx.as_mut(), &self.ltc_image) {
            gfx.presenter.upload_ltc(&gfx.device, &gfx.queue, image);
        }
    }

    /// Records that the LTC texture holds `key` (stopping a reference of another size); the
    /// time since `start`.
    fn ltc_done(&mut self, key: LtcKey, start: Instant) -> Duration {
        if self.ltc_key.is_some_and(|k| (k.1, k.2) != (key.1, key.2)) {
            self.worker.stop();
        }
        self.ltc_key = Some(key);
        start.elapsed()
    }

    /// The LTC image of the current revision, read back once (for the difference statistics).
    fn ltc_image(&mut self) -> Option<&HdrImage> {
        let revision = self.ltc_key?.0;
        if self.ltc_image.as_ref().is_none_or(|(r, _)| *r != revision) {
            let render = self.ltc_frame.as_ref()?.read_back().ok()?;
            self.ltc_image = Some((revision, render.image));
            self.ltc_images += 1;
        }
        self.ltc_image.as_ref().map(|(_, image)| image)
    }

    fn update_reference(&mut self) {
        if self.session.mode == Mode::Ltc {
            self.worker.stop();
            return;
        }
        let (w, h) = self.view_size();
        self.worker.ensure(&self.session.scene_for_render(), self.session.revision, w, h);
        match self.worker.take() {
            Some(Ok(p)) => {
                // polylight compare's metric (polylight_scene::compare).
                let eps = reference_eps(&p.mean.pixels);
                self.reference_eps = eps as f32;
                self.stats.mean_relative_error =
                    self.ltc_image().map(|a| mean_relative_error(&a.pixels, &p.mean.pixels, eps));
                self.stats.reference_stderr = Some(p.relative_stderr);
                // The presenter drops a reference of another size than its LTC image.
                self.upload_pending_ltc();
                if let Some(gfx) = self.gfx.as_mut() {
                    gfx.presenter.upload_reference(&gfx.queue, &p.mean);
                }
            }
            Some(Err(e)) => self.panel.status = format!("reference: {e}"),
            None => {}
        }
        self.stats.reference_samples = self.worker.samples;
    }

    /// Runs script steps until one has to wait for a frame. Returns false to quit.
    fn run_script(&mut self, event_loop: &ActiveEventLoop) -> Result<bool, ViewerError> {
        if self.wait_frames > 0 {
            self.wait_frames -= 1;
            return Ok(true);
        }
        if self.bench.is_some() {
            return Ok(true);
        }
        while let Some(step) = self.script.pop_front() {
            match step {
                Step::Frames(n) => {
                    self.wait_frames = n.saturating_sub(1);
                    return Ok(true);
                }
                Step::Act(a) => {
                    self.session.apply(&a).map_err(|e| ViewerError::Script(format!("{a:?}: {e}")))?;
                }
                Step::MouseMove(x, y) => {
                    self.mouse_moved(x, y);
                    return Ok(true);
                }
                Step::MouseDown(b, m) => {
                    self.mouse.modifiers = m;
                    self.mouse.press(b);
                }
                Step::MouseUp(b) => {
                    self.mouse_released(b);
                    self.mouse.modifiers = Modifiers::default();
                    return Ok(true);
                }
                Step::Scroll(s, m) => {
                    self.mouse.modifiers = m;
                    for a in self.mouse.scroll(s, &self.session) {
                        self.act(&a);
                    }
                    self.mouse.modifiers = Modifiers::default();
                }
                Step::Key(k) => self.key(&k, event_loop),
                Step::WaitSamples(n) => {
                    if self.session.mode == Mode::Ltc {
                        return Err(ViewerError::Script("wait-samples needs mode reference or difference".into()));
                    }
                    if self.worker.samples < n {
                        self.script.push_front(Step::WaitSamples(n));
                        std::thread::sleep(Duration::from_millis(20));
                        return Ok(true);
                    }
                }
                Step::Screenshot(p) => {
                    // The LTC image must show the current view first.
                    self.update_ltc(false)?;
                    self.screenshot(&p).map_err(ViewerError::Script)?;
                    println!("polylight view: saved {}", p.display());
                }
                Step::WindowShot(p) => {
                    // Taken as this frame is presented.
                    self.window_shot = Some(p);
                    return Ok(true);
                }
                Step::SaveScene(p) => {
                    scene_toml::save_from(&self.session.scene_for_render(), &p, self.options.scene_dir.as_deref())
                        .map_err(|e| ViewerError::Script(e.to_string()))?;
                    println!("polylight view: saved {}", p.display());
                }
                Step::Bench(n) => {
                    self.bench = Some(Bench::new(n, None));
                    return Ok(true);
                }
                Step::BenchDrag(n) => {
                    self.bench = Some(Bench::new(n, Some(Motion::Light(DVec3::new(0.02, 0.0, 0.0)))));
                    return Ok(true);
                }
                Step::BenchOrbit(n) => {
                    self.bench = Some(Bench::new(n, Some(Motion::Orbit(4.0))));
                    return Ok(true);
                }
                Step::Quit => return Ok(false),
            }
        }
        if self.options.script.is_some() && self.options.quit_after_script {
            return Ok(false);
        }
        Ok(true)
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        let frame_start = Instant::now();
        if let Some(last) = self.last_frame.replace(frame_start) {
            self.frame_times.push_back(frame_start - last);
            if self.frame_times.len() > FRAME_WINDOW {
                self.frame_times.pop_front();
            }
            let total: Duration = self.frame_times.iter().sum();
            self.stats.frame_ms = total.as_secs_f64() * 1000.0 / self.frame_times.len() as f64;
        }
        if !self.run_script(event_loop)? {
            event_loop.exit();
            return Ok(());
        }
        // `bench` re-renders the same view; `bench-drag` and `bench-orbit` move the selected
        // light or the camera each frame.
        let forced = self.bench.as_ref().is_some_and(|b| b.motion.is_none());
        if let Some(motion) = self.bench.as_mut().and_then(|b| b.motion.as_mut()) {
            let (action, name) = (motion.action(), Motion::step_name(Some(*motion)));
            *motion = motion.back();
            self.session.apply(&action).map_err(|e| ViewerError::Script(format!("{name}: {e}")))?;
        }
        if let Some(t) = self.update_ltc(forced)? {
            self.stats.ltc_ms = t.as_secs_f64() * 1000.0;
        }
        self.update_reference();
        let view = self.view_f64();
        let params = self.present_params();
        let finished = self.finished_view();
        self.stats.presented_by = if finished { "host bytes" } else { "the present pass" };
        let Some(gfx) = self.gfx.as_mut() else { return Ok(()) };
        let raw = gfx.egui_state.take_egui_input(&gfx.window);
        let mut produced = (Vec::new(), Vec::new());
        let (session, panel_state, stats) = (&self.session, &mut self.panel, &self.stats);
        let mut output = gfx.egui_ctx.run_pass(raw, |ctx| {
            produced = panel::ui(ctx, session, panel_state, stats, view);
        });
        // Apply egui's texture changes now (a skipped frame must not lose them).
        for (id, deltas) in output.textures_delta.set.drain() {
            for delta in &deltas {
                gfx.egui_renderer.update_texture(&gfx.device, &gfx.queue, id, delta);
            }
        }
        let freed: Vec<egui::TextureId> = output.textures_delta.free.drain().collect();
        gfx.egui_state.handle_platform_output(&gfx.window, output.platform_output);
        let jobs = gfx.egui_ctx.tessellate(output.shapes, output.pixels_per_point);
        let frame = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            other => {
                // Outdated or lost: reconfigure and draw next time.
                let _ = other;
                gfx.surface.configure(&gfx.device, &gfx.config);
                gfx.window.request_redraw();
                for id in &freed {
                    gfx.egui_renderer.free_texture(id);
                }
                return Ok(());
            }
        };
        let target = frame.texture.create_view(&Default::default());
        let mut encoder = gfx.device.create_command_encoder(&Default::default());
        match gfx.finished.as_ref().filter(|_| finished) {
            Some(bytes) => bytes.write(&gfx.queue, &frame.texture),
            None => gfx.presenter.encode(&gfx.device, &gfx.queue, &mut encoder, &target, gfx.config.format, params),
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gfx.config.width, gfx.config.height],
            pixels_per_point: output.pixels_per_point,
        };
        let extra = gfx.egui_renderer.update_buffers(&gfx.device, &gfx.queue, &mut encoder, &jobs, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &target,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            gfx.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        for id in &freed {
            gfx.egui_renderer.free_texture(id);
        }
        gfx.queue.submit(extra.into_iter().chain([encoder.finish()]));
        if let Some(path) = self.window_shot.take() {
            save_window_shot(gfx, &frame.texture, &path).map_err(ViewerError::Script)?;
            println!("polylight view: saved {}", path.display());
        }
        gfx.window.pre_present_notify();
        gfx.queue.present(frame);
        let (actions, requests) = produced;
        for a in &actions {
            self.act(a);
        }
        for r in requests {
            self.request(r, event_loop);
        }
        let (w, h) = self.view_size();
        if let Some(b) = &mut self.bench {
            b.frames += 1;
            b.total += frame_start.elapsed();
            b.ltc += Duration::from_secs_f64(self.stats.ltc_ms / 1000.0);
            b.left -= 1;
            if b.left == 0 {
                // An odd count of moves leaves the light or camera one step away: take it back.
                if let Some(motion) = b.motion.filter(|_| b.frames % 2 == 1) {
                    let name = Motion::step_name(Some(motion));
                    self.session.apply(&motion.action()).map_err(|e| ViewerError::Script(format!("{name}: {e}")))?;
                }
                let n = f64::from(b.frames);
                println!(
                    "polylight view: {} {} frames at {w}x{h}: {:.2} ms/frame ({:.1} fps), LTC render {:.2} ms/frame on {}, shown by {}, adapter {}",
                    Motion::step_name(b.motion),
                    b.frames,
                    b.total.as_secs_f64() * 1000.0 / n,
                    n / b.total.as_secs_f64(),
                    b.ltc.as_secs_f64() * 1000.0 / n,
                    self.stats.ltc_on,
                    self.stats.presented_by,
                    self.stats.adapter
                );
                self.bench = None;
            }
        }
        // Keep drawing while something is in motion; otherwise wait for input.
        let busy = !self.script.is_empty()
            || self.wait_frames > 0
            || self.bench.is_some()
            || (self.session.mode != Mode::Ltc && self.worker.running())
            || !actions.is_empty()
            || output.viewport_output.values().any(|v| v.repaint_delay.is_zero());
        if busy {
            gfx_redraw(&self.gfx);
        }
        if self.session.mode != Mode::Ltc && self.worker.running() {
            event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + Duration::from_millis(50)));
        } else {
            event_loop.set_control_flow(ControlFlow::Wait);
        }
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.start(event_loop) {
            Ok(()) => {
                if let Some(g) = &self.gfx {
                    g.window.request_redraw();
                }
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else { return };
        let response = gfx.egui_state.on_window_event(&gfx.window, &event);
        if response.repaint {
            gfx.window.request_redraw();
        }
        let egui_mouse = gfx.egui_ctx.egui_wants_pointer_input() || gfx.egui_ctx.is_pointer_over_egui();
        let egui_keys = gfx.egui_ctx.egui_wants_keyboard_input();
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gfx.config.width = size.width.max(1);
                gfx.config.height = size.height.max(1);
                gfx.surface.configure(&gfx.device, &gfx.config);
                self.session.view_height = f64::from(gfx.config.height);
                gfx.window.request_redraw();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::ModifiersChanged(m) => {
                self.mouse.modifiers = Modifiers { shift: m.state().shift_key(), ctrl: m.state().control_key() };
            }
            WindowEvent::CursorMoved { position, .. } => {
                let before = self.session.revision;
                self.mouse_moved(position.x, position.y);
                if self.session.revision != before {
                    gfx_redraw(&self.gfx);
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let b = match button {
                    MouseButton::Left => Button::Left,
                    MouseButton::Right => Button::Right,
                    _ => return,
                };
                match state {
                    ElementState::Pressed if !response.consumed && !egui_mouse => self.mouse.press(b),
                    ElementState::Released => self.mouse_released(b),
                    ElementState::Pressed => {}
                }
                gfx_redraw(&self.gfx);
            }
            WindowEvent::MouseWheel { delta, .. } if !response.consumed && !egui_mouse => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(y),
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                for a in self.mouse.scroll(steps, &self.session) {
                    self.act(&a);
                }
                gfx_redraw(&self.gfx);
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed && !egui_keys => {
                let name = match &event.logical_key {
                    Key::Named(NamedKey::Tab) => "tab".to_owned(),
                    Key::Named(NamedKey::Escape) => "escape".to_owned(),
                    Key::Character(c) => c.to_lowercase(),
                    _ => return,
                };
                let name = if self.mouse.modifiers.ctrl { format!("ctrl+{name}") } else { name };
                self.key(&name, event_loop);
                gfx_redraw(&self.gfx);
            }
            _ => {}
        }
    }
}

/// The object under framebuffer pixel `(x, y)` in the last LTC render (one texel read back).
fn object_at(frame: Option<&GpuFrame>, x: f64, y: f64) -> Option<usize> {
    let frame = frame?;
    let (xi, yi) = (x.floor(), y.floor());
    if xi < 0.0 || yi < 0.0 || xi >= f64::from(frame.width()) || yi >= f64::from(frame.height()) {
        return None;
    }
    frame.object_at(xi as u32, yi as u32).ok().flatten()
}

fn gfx_redraw(gfx: &Option<Gfx>) {
    if let Some(g) = gfx {
        g.window.request_redraw();
    }
}

/// Saves `texture`, the window's frame about to be presented, as a PNG.
fn save_window_shot(gfx: &Gfx, texture: &wgpu::Texture, path: &Path) -> Result<(), String> {
    if !gfx.config.usage.contains(wgpu::TextureUsages::COPY_SRC) {
        return Err("window-shot: this window's surface cannot be read back (no COPY_SRC)".into());
    }
    let format = gfx.config.format;
    let order =
        ChannelOrder::of(format).ok_or_else(|| format!("window-shot reads 8-bit RGBA/BGRA windows, not {format:?}"))?;
    let encoder = gfx.device.create_command_encoder(&Default::default());
    let (w, h, rgb) = crate::readback::read_rgb8(&gfx.device, &gfx.queue, encoder, texture, order)?;
    polylight_scene::image_out::write_rgb8_png(path, &rgb, w, h).map_err(|e| e.to_string())
}
