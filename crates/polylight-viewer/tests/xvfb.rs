//! The viewer under Xvfb on whatever adapter wgpu finds (lavapipe on CI): a script drives a
//! click, drags and panel edits, takes a screenshot with the viewer's own command, switches the
//! LTC shading to the CPU, takes a second one, a shot of the window, a third screenshot with the
//! sphere approximation and saves the scene. The first screenshot must match `polylight_gpu`'s
//! headless render of the saved scene, the second and the window `render_cpu`'s, the third
//! `render_cpu(.., SphereApproximation)`'s, all tonemapped by `polylight_render::image_out`,
//! to one 8-bit step.
//!
//! Skips (with a message) without Xvfb or an adapter; with `POLYLIGHT_REQUIRE_GPU=1` those
//! are failures.

use glam::DVec3;
use polylight::{Horizon, SpecularMode};
use polylight_gpu::GpuRenderer;
use polylight_render::image_out::tonemap_to_srgb8;
use polylight_render::{Scene, ShapeLight, render_cpu};
use polylight_viewer::light_edit::centroid;
use polylight_viewer::orbit::OrbitCamera;
use polylight_viewer::session::LtcBackend;
use polylight_viewer::{ViewerOptions, script};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

const CHILD: &str = "POLYLIGHT_VIEWER_TEST_SCRIPT";
/// Small enough to keep the test to a few seconds on lavapipe.
const SIZE: (u32, u32) = (640, 360);

fn main() -> ExitCode {
    if let Some(script) = std::env::var_os(CHILD) {
        return child(Path::new(&script));
    }
    match parent() {
        Ok(()) => {
            println!("test viewer_under_xvfb ... ok");
            ExitCode::SUCCESS
        }
        Err(Outcome::Skip(why)) if std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1") => {
            println!("test viewer_under_xvfb ... skipped: {why} (set POLYLIGHT_REQUIRE_GPU=1 to fail instead)");
            ExitCode::SUCCESS
        }
        Err(Outcome::Skip(why) | Outcome::Fail(why)) => {
            eprintln!("test viewer_under_xvfb ... FAILED: {why}");
            ExitCode::FAILURE
        }
    }
}

/// The default scene plus a sphere light (so the script can select and move a shape light).
fn test_scene() -> Scene {
    let mut scene = Scene::default_scene();
    scene.shape_lights.push(ShapeLight {
        shape: polylight::Shape::Sphere(
            polylight::Sphere::new(DVec3::new(-1.2, 1.2, 0.8), 0.1).expect("a valid sphere"),
        ),
        color: DVec3::new(0.4, 0.8, 1.0),
        intensity: 6.0,
    });
    scene
}

/// The viewer process: runs the script on [`test_scene`], then exits.
fn child(script_path: &Path) -> ExitCode {
    let text = std::fs::read_to_string(script_path).expect("the parent wrote the script");
    let mut options = ViewerOptions::new(test_scene());
    options.size = SIZE;
    // The GPU first whatever the adapter (`None` would pick the CPU on lavapipe).
    options.backend = Some(LtcBackend::Gpu);
    options.script = Some(script::parse(&text, "test script").expect("the test script parses"));
    options.quit_after_script = true;
    match polylight_viewer::run(options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("viewer: {e}");
            ExitCode::FAILURE
        }
    }
}

enum Outcome {
    Skip(String),
    Fail(String),
}

/// Kills the Xvfb it started when dropped.
struct Xvfb(Child);

impl Drop for Xvfb {
    fn drop(&mut self) {
        // Ours, by its own handle; it may already be gone.
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start_xvfb() -> Result<(Xvfb, String), Outcome> {
    let exe = ["/usr/bin/Xvfb", "/usr/local/bin/Xvfb"].into_iter().find(|p| Path::new(p).exists());
    let exe = exe.ok_or_else(|| Outcome::Skip("Xvfb is not installed".into()))?;
    for n in 90..190 {
        if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() || Path::new(&format!("/tmp/.X{n}-lock")).exists() {
            continue;
        }
        let child = Command::new(exe)
            .args([format!(":{n}").as_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| Outcome::Skip(format!("cannot start Xvfb: {e}")))?;
        let mut x = Xvfb(child);
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                return Ok((x, format!(":{n}")));
            }
            if let Ok(Some(_)) = x.0.try_wait() {
                break; // lost a race for the display number: try the next
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
    Err(Outcome::Fail("Xvfb did not come up on any display :90..:189".into()))
}

fn fail(msg: impl Into<String>) -> Outcome {
    Outcome::Fail(msg.into())
}

fn parent() -> Result<(), Outcome> {
    let gpu = GpuRenderer::new().map_err(|e| Outcome::Skip(format!("no GPU adapter: {e}")))?;
    let (_xvfb, display) = start_xvfb()?;
    let dir = tempfile::tempdir().map_err(|e| fail(e.to_string()))?;
    let (shot, saved) = (dir.path().join("shot.png"), dir.path().join("edited.toml"));
    let shot_cpu = dir.path().join("shot_cpu.png");
    let window = dir.path().join("window.png");
    let shot_sphere = dir.path().join("shot_sphere.png");
    let shot_per_light = dir.path().join("shot_per_light.png");
    // Light 0's centroid on screen in the initial view: the click must select it (checked
    // below through the intensity the script then sets).
    let default = test_scene();
    let (w, h) = (f64::from(SIZE.0), f64::from(SIZE.1));
    let (cx, cy) = OrbitCamera::new(default.camera)
        .project(centroid(&default.lights[0]), w, h)
        .ok_or(fail("light 0 behind the camera"))?;
    if !(0.0..w).contains(&cx) || !(0.0..h).contains(&cy) {
        return Err(fail(format!("light 0's centroid ({cx}, {cy}) is off screen")));
    }
    let script = format!(
        "frames 2\nclick {cx} {cy}\nlight-intensity 7\ndrag left 300 200 340 190 ctrl\n\
         drag left 200 250 260 240\nscroll 1\nselect-light 2\nlight-sides 5\nselect-object 1\nroughness 0.6\n\
         select-shape-light 0\nmove-light 0.5 -0.2 0.1\nlight-radius 0.15\nframes 1\n\
         mode reference\nframes 2\nmode ltc\nframes 1\nscreenshot {}\nshading cpu\nbench-orbit 3\nframes 1\nscreenshot {}\n\
         key h\nwindow-shot {}\nclipping sphere\nframes 1\nscreenshot {}\n\
         clipping exact\nshading gpu\nspecular per-light\nframes 1\nscreenshot {}\nsave-scene {}\nquit\n",
        shot.display(),
        shot_cpu.display(),
        window.display(),
        shot_sphere.display(),
        shot_per_light.display(),
        saved.display()
    );
    let script_path = dir.path().join("script.txt");
    std::fs::write(&script_path, script).map_err(|e| fail(e.to_string()))?;
    let runtime = dir.path().join("xdg");
    std::fs::create_dir(&runtime).map_err(|e| fail(e.to_string()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700)).map_err(|e| fail(e.to_string()))?;
    }
    let exe = std::env::current_exe().map_err(|e| fail(e.to_string()))?;
    let mut viewer = Command::new(exe)
        .env(CHILD, &script_path)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", &runtime)
        .spawn()
        .map_err(|e| fail(e.to_string()))?;
    let start = Instant::now();
    let status = loop {
        if let Some(s) = viewer.try_wait().map_err(|e| fail(e.to_string()))? {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = viewer.kill();
            return Err(fail("the viewer did not finish its script within 120 s"));
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    if !status.success() {
        return Err(fail(format!("the viewer exited with {status}")));
    }
    check(&gpu, (&shot, &shot_cpu, &window, &shot_sphere, &shot_per_light), &saved, &default)
}

fn load_png(path: &PathBuf) -> Result<(u32, u32, Vec<u8>), Outcome> {
    let img = image::open(path).map_err(|e| fail(format!("{}: {e}", path.display())))?.to_rgb8();
    Ok((img.width(), img.height(), img.into_raw()))
}

/// The largest difference of two 8-bit images, and how many channels differ by more than one step.
fn steps(got: &[u8], want: &[u8]) -> (u8, usize) {
    let max = got.iter().zip(want).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
    (max, got.iter().zip(want).filter(|(a, b)| a.abs_diff(**b) > 1).count())
}

fn check(
    gpu: &GpuRenderer,
    (shot, shot_cpu, window, shot_sphere, shot_per_light): (&PathBuf, &PathBuf, &PathBuf, &PathBuf, &PathBuf),
    saved: &Path,
    default: &Scene,
) -> Result<(), Outcome> {
    let edited = Scene::load(saved).map_err(|e| fail(e.to_string()))?;
    // The inputs took effect: the click selected light 0, the ctrl drag moved it, the orbit
    // and zoom moved the camera, the panel actions changed light 2 and a material.
    if edited.lights[0].intensity != 7.0 {
        return Err(fail(format!(
            "light 0's intensity is {}, not 7: the click did not select it",
            edited.lights[0].intensity
        )));
    }
    if (centroid(&edited.lights[0]) - centroid(&default.lights[0])).length() < 1e-3 {
        return Err(fail("the ctrl drag did not move light 0"));
    }
    if edited.camera.position == default.camera.position || edited.lights[2].vertices.len() != 5 {
        return Err(fail("the orbit or the light-sides edit did not happen"));
    }
    if edited.materials[edited.objects[1].material].roughness != 0.6 {
        return Err(fail("the roughness edit did not happen"));
    }
    // The shape light was selected, moved and resized (to rounding of the sums).
    match edited.shape_lights.as_slice() {
        [ShapeLight { shape: polylight::Shape::Sphere(s), .. }]
            if (s.center() - DVec3::new(-0.7, 1.0, 0.9)).length() < 1e-12 && s.radius() == 0.15 => {}
        other => return Err(fail(format!("the shape light edits did not happen: {other:?}"))),
    }
    let (w, h, got) = load_png(shot)?;
    if (w, h) != SIZE {
        return Err(fail(format!("screenshot is {w}x{h}, expected {}x{}", SIZE.0, SIZE.1)));
    }
    let render = gpu.render(&edited, w, h).map_err(|e| fail(e.to_string()))?;
    let want = tonemap_to_srgb8(&render, edited.camera.exposure_ev);
    // One step: both quantise the same f32 radiance; the shader's f32 tonemap and the CPU's
    // f64 one differ by far less than 1/255, so only values on a rounding boundary can differ.
    let (max, bad) = steps(&got, &want);
    if max > 1 {
        return Err(fail(format!(
            "screenshot differs from the headless render by up to {max} steps ({bad} channels > 1)"
        )));
    }
    // The CPU-shaded view: the same present pass over `render_cpu`'s radiance.
    let (cw, ch, got_cpu) = load_png(shot_cpu)?;
    let want_cpu = tonemap_to_srgb8(
        &render_cpu(&edited, cw, ch, &polylight::ShadingOptions::default()).image,
        edited.camera.exposure_ev,
    );
    let (max, bad) = steps(&got_cpu, &want_cpu);
    if (cw, ch) != SIZE || max > 1 {
        return Err(fail(format!(
            "the CPU-shaded screenshot ({cw}x{ch}) differs from render_cpu by up to {max} steps ({bad} channels > 1)"
        )));
    }
    // What reached the window with the panel hidden (on lavapipe, the host's bytes copied
    // into it, no present pass): the same bytes.
    let (ww, wh, got_window) = load_png(window)?;
    let (max, bad) = steps(&got_window, &want_cpu);
    if (ww, wh) != SIZE || max > 1 {
        return Err(fail(format!(
            "the window ({ww}x{wh}) differs from render_cpu by up to {max} steps ({bad} channels > 1)"
        )));
    }
    // The sphere approximation on the CPU: `render_cpu`'s image, and not the exact one.
    let (sw, sh, got_sphere) = load_png(shot_sphere)?;
    let sphere =
        render_cpu(&edited, sw, sh, &polylight::ShadingOptions::default().with_horizon(Horizon::SphereApproximation));
    let want_sphere = tonemap_to_srgb8(&sphere.image, edited.camera.exposure_ev);
    let (max, bad) = steps(&got_sphere, &want_sphere);
    if (sw, sh) != SIZE || max > 1 {
        return Err(fail(format!(
            "the CPU sphere-mode screenshot ({sw}x{sh}) differs from render_cpu by up to {max} steps ({bad} channels > 1)"
        )));
    }
    if want_sphere != want_cpu && got_sphere == got_cpu {
        return Err(fail("the sphere-mode screenshot is the exact one: the clipping switch did not re-render"));
    }
    // Per-light specular on the GPU: the headless renderer's image in that mode, not the table's.
    let (pw, ph, got_per_light) = load_png(shot_per_light)?;
    let per_light = gpu
        .clone()
        .with_shading(&polylight::ShadingOptions::default().with_specular(SpecularMode::PER_LIGHT).unwrap())
        .render(&edited, pw, ph)
        .map_err(|e| fail(e.to_string()))?;
    let want_per_light = tonemap_to_srgb8(&per_light, edited.camera.exposure_ev);
    let (max, bad) = steps(&got_per_light, &want_per_light);
    if (pw, ph) != SIZE || max > 1 {
        return Err(fail(format!(
            "the per-light screenshot ({pw}x{ph}) differs from the headless per-light render by up to {max} steps ({bad} channels > 1)"
        )));
    }
    if want_per_light == want || got_per_light == got {
        return Err(fail("the per-light screenshot is the table's: the specular switch did not re-render"));
    }
    // Where the two renderers' bytes differ, so must the two screenshots (not a stale frame).
    if want_cpu != want && got_cpu == got {
        return Err(fail("the CPU-shaded screenshot is the GPU one: the switch did not re-render"));
    }
    eprintln!("GPU vs CPU headless bytes: {:?} (max step, channels > 1)", steps(&want, &want_cpu));
    // And it is not the unedited view.
    let before = tonemap_to_srgb8(&gpu.render(default, w, h).map_err(|e| fail(e.to_string()))?, 0.0);
    let changed = got.iter().zip(&before).filter(|(a, b)| a.abs_diff(**b) > 8).count();
    if changed < got.len() / 20 {
        return Err(fail(format!("only {changed} channels differ from the unedited view")));
    }
    Ok(())
}
