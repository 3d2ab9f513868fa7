//! [`ReferenceWorker`]: the progressive Monte Carlo reference of the current view, computed by
//! `polylight_render::reference_render` on a background thread.
//!
//! Why the CPU reference and not a shader: it is the project's ground truth (an independent
//! implementation, tested against quadrature), so the difference mode shows the LTC error
//! against the same numbers the validation reports. On its own thread it never holds up a
//! frame: the window keeps drawing at the LTC rate while passes of one sample per pixel
//! accumulate, and a changed view or scene simply starts a new job.

use polylight_render::HdrImage;
use polylight_render::Scene;
use polylight_render::reference_render::{ReferenceRenderer, ReferenceSettings};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Samples per pixel per pass: one, so the first image comes quickly and a cancelled job
/// wastes at most one pass.
const SAMPLES_PER_PASS: u32 = 1;
/// The job stops here (the relative noise is then about 1/64 of one sample's).
pub const MAX_SAMPLES: u32 = 4096;

/// The latest state of a reference job.
#[derive(Clone, Debug)]
pub struct Progress {
    /// Mean radiance so far.
    pub mean: HdrImage,
    /// Samples per pixel in `mean`.
    pub samples: u32,
    /// Mean relative standard error (`ReferenceRender::mean_relative_stderr`).
    pub relative_stderr: f64,
    /// Time since the job started.
    pub elapsed: Duration,
}

struct Job {
    key: (u64, u32, u32),
    cancel: Arc<AtomicBool>,
    latest: Arc<Mutex<Option<Result<Progress, String>>>>,
    handle: Option<std::thread::JoinHandle<()>>,
}

/// Runs at most one reference job at a time.
#[derive(Default)]
pub struct ReferenceWorker {
    job: Option<Job>,
    /// Samples of the last progress taken.
    pub samples: u32,
}

impl ReferenceWorker {
    /// Makes sure a job renders `scene` (whose content is identified by `revision`) at
    /// `width x height`; a job for anything else is cancelled and replaced.
    pub fn ensure(&mut self, scene: &Scene, revision: u64, width: u32, height: u32) {
        let key = (revision, width, height);
        if self.job.as_ref().is_some_and(|j| j.key == key) {
            return;
        }
        self.stop();
        let cancel = Arc::new(AtomicBool::new(false));
        let latest = Arc::new(Mutex::new(None));
        let (scene, c, l) = (scene.clone(), cancel.clone(), latest.clone());
        let handle = std::thread::Builder::new()
            .name("polylight reference".into())
            .spawn(move || run(&scene, width, height, &c, &l))
            .ok();
        self.job = Some(Job { key, cancel, latest, handle });
    }

    /// The newest progress since the last call, if any.
    pub fn take(&mut self) -> Option<Result<Progress, String>> {
        let update = self.job.as_ref()?.latest.lock().ok()?.take();
        if let Some(Ok(p)) = &update {
            self.samples = p.samples;
        }
        update
    }

    /// Whether a job is still adding samples.
    #[must_use]
    pub fn running(&self) -> bool {
        self.job.as_ref().and_then(|j| j.handle.as_ref()).is_some_and(|h| !h.is_finished())
    }

    /// Cancels the job (it ends after its current pass, on its own thread).
    pub fn stop(&mut self) {
        if let Some(job) = self.job.take() {
            job.cancel.store(true, Ordering::Relaxed);
        }
        self.samples = 0;
    }
}

impl Drop for ReferenceWorker {
    fn drop(&mut self) {
        if let Some(mut job) = self.job.take() {
            job.cancel.store(true, Ordering::Relaxed);
            if let Some(h) = job.handle.take() {
                // Its pass ends on its own; a panic there has nothing left to report to.
                let _ = h.join();
            }
        }
    }
}

fn run(scene: &Scene, width: u32, height: u32, cancel: &AtomicBool, latest: &Mutex<Option<Result<Progress, String>>>) {
    let start = Instant::now();
    let settings = ReferenceSettings { width, height, samples_per_pass: SAMPLES_PER_PASS, ..Default::default() };
    let publish = |p: Result<Progress, String>| {
        if let Ok(mut slot) = latest.lock() {
            *slot = Some(p);
        }
    };
    let mut renderer = match ReferenceRenderer::new(scene, &settings) {
        Ok(r) => r,
        Err(e) => return publish(Err(e.to_string())),
    };
    while !cancel.load(Ordering::Relaxed) && renderer.samples_per_pixel() < MAX_SAMPLES {
        renderer.pass(SAMPLES_PER_PASS);
        if cancel.load(Ordering::Relaxed) {
            return;
        }
        let result = renderer.result();
        publish(Ok(Progress {
            relative_stderr: result.mean_relative_stderr(),
            samples: result.samples_per_pixel,
            mean: result.mean,
            elapsed: start.elapsed(),
        }));
    }
}
