//! Integration tests of `polylight render`: PNG and EXR output, backend choice (GPU or CPU),
//! bad scene files and unknown extensions.

mod common;

use common::TempDir;
use std::path::Path;
use std::process::{Command, Output};

fn render(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_polylight"))
        .arg("render")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run polylight render")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn renders_png_and_exr_on_the_cpu() {
    let dir = TempDir::new("ok");
    for name in ["x.png", "x.exr"] {
        let file = dir.path(name);
        let out = render(
            &["--backend", "cpu", "--width", "64", "--height", "36", "--out", file.to_str().unwrap()],
            dir.dir(),
        );
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        assert!(stderr(&out).contains("rendered 64x36 on the CPU in"), "{}", stderr(&out));
        assert!(std::fs::metadata(&file).unwrap().len() > 0);
    }
    let png = image::open(dir.path("x.png")).unwrap();
    assert_eq!((png.width(), png.height()), (64, 36));
}

#[test]
fn without_a_backend_it_says_which_it_used_and_writes_polylight_png() {
    let dir = TempDir::new("default");
    let out = render(&["--width", "16", "--height", "9"], dir.dir());
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    let gpu = err.contains("polylight: rendering on the GPU (") && err.contains("rendered 16x9 on the GPU in");
    let cpu = err.contains("polylight: no GPU adapter (") && err.contains("): rendering on the CPU");
    assert!(gpu != cpu, "says neither or both: {err}");
    assert!(dir.path("polylight.png").is_file());
}

/// `--backend gpu` renders where wgpu finds an adapter; without one it fails with a message
/// pointing at `--backend cpu`, and the test is skipped (failed with POLYLIGHT_REQUIRE_GPU=1).
#[test]
fn gpu_backend_renders_or_names_the_missing_adapter() {
    let dir = TempDir::new("gpu");
    let out = render(&["--backend", "gpu", "--width", "8", "--height", "8"], dir.dir());
    let err = stderr(&out);
    if !out.status.success() {
        assert!(err.contains("no GPU adapter found") && err.contains("use --backend cpu"), "{err}");
        assert!(!dir.path("polylight.png").exists());
        assert!(std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"), "no GPU adapter: {err}");
        eprintln!("gpu_backend_renders_or_names_the_missing_adapter: skipped, no GPU adapter");
        return;
    }
    assert!(err.contains("rendered 8x8 on the GPU in"), "{err}");
    let png = image::open(dir.path("polylight.png")).expect("a readable PNG");
    assert_eq!((png.width(), png.height()), (8, 8));
}

#[test]
fn a_bad_scene_file_is_named() {
    let dir = TempDir::new("bad");
    let scene = dir.path("broken.toml");
    std::fs::write(&scene, "[camera]\nposition = [0, 1, 2]\n").unwrap();
    let out = render(&[scene.to_str().unwrap(), "--width", "8", "--height", "8"], dir.dir());
    assert!(!out.status.success());
    assert!(stderr(&out).contains("broken.toml"), "{}", stderr(&out));
    let missing = render(&["nowhere.toml", "--width", "8", "--height", "8"], dir.dir());
    assert!(!missing.status.success());
    assert!(stderr(&missing).contains("nowhere.toml"), "{}", stderr(&missing));
}

#[test]
fn an_unknown_extension_is_refused() {
    let dir = TempDir::new("ext");
    let out = render(&["--backend", "cpu", "--width", "8", "--height", "8", "--out", "x.jpg"], dir.dir());
    assert!(!out.status.success());
    assert!(stderr(&out).contains("x.jpg: unknown image extension; use .exr"), "{}", stderr(&out));
    assert!(!dir.path("x.jpg").exists());
}

/// `polylight` with no arguments (the README's first command) renders the default scene.
#[test]
fn no_arguments_renders_the_default_scene() {
    let dir = TempDir::new("noargs");
    let out = Command::new(env!("CARGO_BIN_EXE_polylight")).current_dir(dir.dir()).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let png = dir.path("polylight.png");
    let image = image::open(&png).expect("polylight.png is a readable PNG");
    assert_eq!((image.width(), image.height()), (1280, 720));
}

/// `--horizon sphere` renders the sphere approximation (the CPU's `render_cpu`, bit for
/// bit through the f32 EXR), `--horizon clip` the exact image, and the two differ.
#[test]
fn horizon_option_picks_the_treatment_on_the_cpu() {
    use polylight::Horizon;
    use polylight_render::image_in::read_linear_image;
    use polylight_render::{Scene, render_cpu};
    let dir = TempDir::new("horizon");
    let mut images = Vec::new();
    for (arg, horizon) in [("clip", Horizon::Clip), ("sphere", Horizon::SphereApproximation)] {
        let file = dir.path(&format!("{arg}.exr"));
        let args = ["--backend", "cpu", "--width", "64", "--height", "36", "--horizon", arg];
        let out = render(&[&args[..], &["--out", file.to_str().unwrap()]].concat(), dir.dir());
        assert!(out.status.success(), "{arg}: {}", stderr(&out));
        let got = read_linear_image(&file).unwrap_or_else(|e| panic!("{e}"));
        let want =
            render_cpu(&Scene::default_scene(), 64, 36, &polylight::ShadingOptions::default().with_horizon(horizon))
                .image;
        let want: Vec<[f64; 3]> = want.pixels.iter().map(|p| p.map(f64::from)).collect();
        assert_eq!(got.rgb, want, "--horizon {arg}");
        images.push(got.rgb);
    }
    assert_ne!(images[0], images[1], "the two treatments gave the same image");
    let out = render(&["--backend", "cpu", "--width", "8", "--height", "8", "--horizon", "none"], dir.dir());
    assert!(!out.status.success() && stderr(&out).contains("--horizon"), "{}", stderr(&out));
}

/// The 64x36 default-scene images of `polylight render --backend B --OPTION V` for each
/// `(B, V)`, or `None` (with a message naming `test`) where the GPU backend finds no adapter
/// and `POLYLIGHT_REQUIRE_GPU` is not 1.
fn backend_images(test: &str, option: &str, cases: &[(&str, &str)]) -> Option<Vec<Vec<[f64; 3]>>> {
    use polylight_render::image_in::read_linear_image;
    let dir = TempDir::new(test);
    let mut images = Vec::new();
    for (backend, value) in cases {
        let file = dir.path(&format!("{backend}_{value}.exr"));
        let args = ["--backend", backend, "--width", "64", "--height", "36", option, value];
        let out = render(&[&args[..], &["--out", file.to_str().unwrap()]].concat(), dir.dir());
        if !out.status.success() && *backend == "gpu" {
            assert!(std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"), "{}", stderr(&out));
            eprintln!("{test}: skipped, no GPU adapter");
            return None;
        }
        assert!(out.status.success(), "{backend} {option} {value}: {}", stderr(&out));
        images.push(read_linear_image(&file).unwrap_or_else(|e| panic!("{e}")).rgb);
    }
    Some(images)
}

/// The mean of `|a - b| / b` over channels where `b > 1e-3`, and their count.
fn mean_relative_difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> (f64, usize) {
    let (mut sum, mut count) = (0.0, 0);
    for (g, c) in a.iter().zip(b) {
        for k in 0..3 {
            if c[k] > 1e-3 {
                sum += (g[k] - c[k]).abs() / c[k];
                count += 1;
            }
        }
    }
    (sum / count.max(1) as f64, count)
}

/// `--horizon sphere` on the GPU: the WGSL sphere mode, which differs from the exact image and
/// stays within 1% (mean relative, over pixels brighter than 1e-3) of the CPU's sphere mode
/// (`polylight-gpu`'s parity tests bound it per pixel). Skipped without an adapter, as above.
#[test]
fn horizon_option_reaches_the_gpu() {
    let cases = [("gpu", "clip"), ("gpu", "sphere"), ("cpu", "sphere")];
    let Some(images) = backend_images("horizon_option_reaches_the_gpu", "--horizon", &cases) else { return };
    assert_ne!(images[0], images[1], "the GPU gave the exact image for --horizon sphere");
    let (mean, count) = mean_relative_difference(&images[1], &images[2]);
    assert!(count > 1000 && mean < 0.01, "GPU vs CPU sphere mode: mean relative difference {mean:.2e} over {count}");
}

/// `--specular per-light --backend cpu` renders with the CPU's f64 renderer in
/// `SpecularMode::PER_LIGHT` (bit for bit through the f32 EXR) and differs from the table's
/// image; the sphere approximation is refused by name.
#[test]
fn specular_option_renders_per_light_on_the_cpu() {
    use polylight::SpecularMode;
    use polylight_render::Scene;
    use polylight_render::cpu::render_cpu_f64;
    use polylight_render::image_in::read_linear_image;
    let dir = TempDir::new("specular");
    let want = render_cpu_f64(
        &Scene::default_scene(),
        64,
        36,
        &polylight::ShadingOptions::default().with_specular(SpecularMode::PER_LIGHT).unwrap(),
    )
    .image;
    let want: Vec<[f64; 3]> = want.pixels.iter().map(|p| p.map(f64::from)).collect();
    let file = dir.path("per_light.exr");
    let args = ["--backend", "cpu", "--width", "64", "--height", "36", "--specular", "per-light", "--out"];
    let out = render(&[&args[..], &[file.to_str().unwrap()]].concat(), dir.dir());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("on the CPU (f64, per-light specular)"), "{}", stderr(&out));
    assert_eq!(read_linear_image(&file).unwrap_or_else(|e| panic!("{e}")).rgb, want);
    // The same f64 renderer with the table alone: per light must change the image visibly.
    let table = render_cpu_f64(
        &Scene::default_scene(),
        64,
        36,
        &polylight::ShadingOptions::default().with_specular(SpecularMode::TABLE).unwrap(),
    )
    .image;
    let (mut changed, mut lit) = (0, 0);
    for (t, p) in table.pixels.iter().zip(&want) {
        for c in 0..3 {
            lit += usize::from(t[c] > 1e-3);
            changed += usize::from(t[c] > 1e-3 && (p[c] / f64::from(t[c]) - 1.0).abs() > 1e-3);
        }
    }
    assert!(changed > lit / 10, "per-light changed {changed} of {lit} lit channels by over 0.1%");
    let out = render(&["--width", "8", "--height", "8", "--specular", "per-light", "--horizon", "sphere"], dir.dir());
    assert!(!out.status.success() && stderr(&out).contains("--horizon clip"), "{}", stderr(&out));
}

/// `--specular per-light` on the GPU (per_light.wgsl): differs from the GPU's table image and
/// stays within 0.1% (mean relative, over pixels brighter than 1e-3) of the CPU's f64
/// per-light image (`polylight-gpu`'s parity tests bound it per pixel; per-scene medians of at
/// most 2.2e-6 there).
/// Skipped without an adapter, as above.
#[test]
fn specular_option_reaches_the_gpu() {
    let cases = [("gpu", "table"), ("gpu", "per-light"), ("cpu", "per-light")];
    let Some(images) = backend_images("specular_option_reaches_the_gpu", "--specular", &cases) else { return };
    assert_ne!(images[0], images[1], "the GPU gave the table's image for --specular per-light");
    let (mean, count) = mean_relative_difference(&images[1], &images[2]);
    assert!(count > 1000 && mean < 1e-3, "GPU vs CPU per-light: mean relative difference {mean:.2e} over {count}");
}
