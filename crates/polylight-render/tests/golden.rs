//! Golden images: every scene in the repository's `scenes/` folder, rendered by `render_cpu` at
//! 192x108, against `tests/golden/<scene>.exr` (half-float RGB, ZIP-compressed).
//!
//! A golden that is missing fails, naming the file and how to make it: run
//! `POLYLIGHT_BLESS=1 cargo test -p polylight-render --test golden`, look at the
//! `<scene>.png` previews written beside the goldens, and commit both.
//!
//! Tolerance, per channel: `|ours - golden| <= 2^-10 max(|ours|, |golden|) + 1e-6`.
//! - `2^-10`: the golden is stored as f16, which rounds to within half an ulp, `2^-11`
//!   relative; twice that leaves room for the renderer's f32 arithmetic on another CPU
//!   (the kernel's instruction sequence is fixed at compile time, so only libm calls can move).
//! - `1e-6` absolute: near-black pixels, where f16 subnormals (spacing 6e-8) and a zero in
//!   one image against a rounding residue in the other would otherwise count.
//! - At most [`MAX_OUTLIER_FRACTION`] of the pixels may exceed that: a pixel centre within an
//!   ulp of a silhouette can flip object when the camera's f64 set-up (`tan`, which libm rounds
//!   per platform) moves by an ulp. A changed renderer moves far more pixels than that. (Seen
//!   once, between two commits of the scene code: 145 pixels of `grazing`, on the far floor near
//!   the foot of its panel, moved by up to 1.9% while the rest stayed within 1e-4; the goldens
//!   were re-blessed then.)

use exr::prelude::*;
use polylight_render::{HdrImage, Scene, render_cpu, write_image};
use std::path::{Path, PathBuf};

const WIDTH: u32 = 192;
const HEIGHT: u32 = 108;
const RELATIVE_TOLERANCE: f32 = 1.0 / 1024.0;
const ABSOLUTE_TOLERANCE: f32 = 1e-6;
/// 0.1% of 20736 pixels: 20.
const MAX_OUTLIER_FRACTION: f64 = 1e-3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn scene_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo_root().join("scenes"))
        .expect("the scenes/ folder")
        .map(|e| e.expect("a scenes/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn write_golden(path: &Path, image: &HdrImage) {
    let (w, h) = (image.width as usize, image.height as usize);
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let [r, g, b] = image.pixels[p.x() + p.y() * w];
        (f16::from_f32(r), f16::from_f32(g), f16::from_f32(b))
    });
    let mut layer = Layer::new((w, h), LayerAttributes::default(), Encoding::SMALL_LOSSLESS, channels);
    layer.encoding.compression = Compression::ZIP16;
    Image::from_layer(layer).write().to_file(path).expect("write the golden");
}

fn read_golden(path: &Path) -> HdrImage {
    let image = read_first_rgba_layer_from_file(
        path,
        |resolution, _| HdrImage::black(resolution.width() as u32, resolution.height() as u32),
        |image: &mut HdrImage, p, (r, g, b, _a): (f32, f32, f32, f32)| {
            let w = image.width as usize;
            image.pixels[p.x() + p.y() * w] = [r, g, b];
        },
    )
    .unwrap_or_else(|e| panic!("reading golden {}: {e}", path.display()));
    image.layer_data.channel_data.pixels
}

/// Pixels outside the tolerance, and the largest relative difference among all pixels.
fn compare(ours: &HdrImage, golden: &HdrImage) -> (usize, f32) {
    let mut outliers = 0;
    let mut worst = 0.0f32;
    for (a, b) in ours.pixels.iter().zip(&golden.pixels) {
        let mut outside = false;
        for (&x, &y) in a.iter().zip(b) {
            let scale = x.abs().max(y.abs());
            let diff = (x - y).abs();
            outside |= diff.is_nan() || diff > RELATIVE_TOLERANCE * scale + ABSOLUTE_TOLERANCE;
            if scale > 1e-4 {
                worst = worst.max(diff / scale);
            }
        }
        outliers += usize::from(outside);
    }
    (outliers, worst)
}

#[test]
fn every_scene_matches_its_golden_image() {
    let bless = std::env::var_os("POLYLIGHT_BLESS").is_some_and(|v| v == "1");
    let files = scene_files();
    assert!(files.len() >= 5, "expected the scenes/ folder's scenes, found {files:?}");
    let mut failures = Vec::new();
    for file in &files {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        let scene = Scene::load(file).unwrap_or_else(|e| panic!("{e}"));
        let render = render_cpu(&scene, WIDTH, HEIGHT, &polylight::ShadingOptions::default());
        assert_eq!(render.non_finite_pixels, 0, "{name}: non-finite pixels");
        let golden_path = golden_dir().join(format!("{name}.exr"));
        if bless {
            std::fs::create_dir_all(golden_dir()).unwrap();
            write_golden(&golden_path, &render.image);
            let preview = golden_dir().join(format!("{name}.png"));
            write_image(&preview, &render.image, scene.camera.exposure_ev).unwrap();
            println!("blessed {}", golden_path.display());
            continue;
        }
        if !golden_path.exists() {
            failures.push(format!(
                "{name}: golden image {} is missing; make it with POLYLIGHT_BLESS=1 cargo test -p polylight-render --test golden",
                golden_path.display()
            ));
            continue;
        }
        let golden = read_golden(&golden_path);
        if (golden.width, golden.height) != (WIDTH, HEIGHT) {
            failures.push(format!("{name}: golden is {}x{}, expected {WIDTH}x{HEIGHT}", golden.width, golden.height));
            continue;
        }
        let (outliers, worst) = compare(&render.image, &golden);
        let allowed = (MAX_OUTLIER_FRACTION * (WIDTH * HEIGHT) as f64) as usize;
        println!(
            "{name}: {outliers} pixels outside tolerance (allowed {allowed}), worst relative difference {worst:.2e}"
        );
        if outliers > allowed {
            failures.push(format!("{name}: {outliers} pixels differ from the golden (allowed {allowed})"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The comparison itself must be able to fail: a 1% brighter render is caught everywhere lit.
#[test]
fn a_changed_image_fails_the_comparison() {
    let scene = Scene::default_scene();
    let image = render_cpu(&scene, 48, 27, &polylight::ShadingOptions::default()).image;
    let mut brighter = image.clone();
    for p in &mut brighter.pixels {
        for c in p {
            *c *= 1.01;
        }
    }
    let lit = image.pixels.iter().filter(|p| p.iter().any(|&c| c > 1e-4)).count();
    let (outliers, _) = compare(&brighter, &image);
    assert!(lit > 48 * 27 / 2, "the default scene is mostly lit");
    assert!(outliers >= lit, "{outliers} outliers of {lit} lit pixels");
    assert_eq!(compare(&image, &image).0, 0);
}

/// The f16 round trip alone stays inside the tolerance (so the tolerance is not too tight).
#[test]
fn the_golden_format_round_trips_within_tolerance() {
    let image = render_cpu(&Scene::default_scene(), 48, 27, &polylight::ShadingOptions::default()).image;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("round_trip.exr");
    write_golden(&path, &image);
    let back = read_golden(&path);
    assert_eq!((back.width, back.height), (48, 27));
    assert_eq!(compare(&image, &back).0, 0);
}
