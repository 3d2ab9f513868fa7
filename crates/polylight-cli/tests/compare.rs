//! Integration tests of `polylight compare`: synthetic EXR and PNG images are written to a
//! temporary folder, the binary compares them, and its report (JSON or text), exit status and
//! heat map are checked.

mod common;

use common::TempDir;
use exr::prelude::{
    AnyChannel, AnyChannels, Encoding, FlatSamples, Image, ImageAttributes, IntegerBounds, Layer, LayerAttributes,
    SmallVec, WritableImage, f16,
};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// What one run of the binary gave.
struct Run {
    status: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn json(&self) -> Value {
        serde_json::from_str(self.stdout.trim())
            .unwrap_or_else(|e| panic!("stdout {:?} is not one JSON object: {e}; stderr {}", self.stdout, self.stderr))
    }
}

fn compare(a: &Path, b: &Path, args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_polylight"))
        .arg("compare")
        .arg(a)
        .arg(b)
        .args(args)
        .output()
        .expect("run polylight");
    Run {
        status: output.status.code().expect("exit code"),
        stdout: String::from_utf8(output.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8_lossy(&output.stderr).into(),
    }
}

fn num(report: &Value, field: &str) -> f64 {
    report[field].as_f64().unwrap_or_else(|| panic!("report {report} has no number `{field}`"))
}

/// Row-major RGB pixels of a `w` x `h` image.
type Pixels = Vec<[f32; 3]>;

fn pixels(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Pixels {
    (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| f(x, y)).collect()
}

/// Channels `{prefix}R`, `{prefix}G`, `{prefix}B` of `p` as f32.
fn rgb_channels(prefix: &str, p: &[[f32; 3]]) -> Vec<AnyChannel<FlatSamples>> {
    ["R", "G", "B"]
        .iter()
        .enumerate()
        .map(|(c, name)| {
            AnyChannel::new(format!("{prefix}{name}").as_str(), FlatSamples::F32(p.iter().map(|v| v[c]).collect()))
        })
        .collect()
}

/// A one-layer EXR of `rgb`, with `var.R`, `var.G`, `var.B` channels when `variance` is given.
fn write_exr(path: &Path, w: usize, h: usize, rgb: &[[f32; 3]], variance: Option<&[[f32; 3]]>) {
    let mut channels = rgb_channels("", rgb);
    if let Some(var) = variance {
        channels.extend(rgb_channels("var.", var));
    }
    Image::from_channels((w, h), AnyChannels::sort(SmallVec::from_vec(channels)))
        .write()
        .to_file(path)
        .expect("write EXR");
}

/// An EXR whose colour is f16 RGBA (alpha 1).
fn write_exr_f16(path: &Path, w: usize, h: usize, rgb: &[[f32; 3]]) {
    let plane = |c: usize| FlatSamples::F16(rgb.iter().map(|v| f16::from_f32(v[c])).collect());
    let channels = vec![
        AnyChannel::new("R", plane(0)),
        AnyChannel::new("G", plane(1)),
        AnyChannel::new("B", plane(2)),
        AnyChannel::new("A", FlatSamples::F16(vec![f16::ONE; w * h])),
    ];
    Image::from_channels((w, h), AnyChannels::sort(SmallVec::from_vec(channels)))
        .write()
        .to_file(path)
        .expect("write EXR");
}

/// A two-layer EXR: colour in layer `beauty`, variance as R, G, B of layer `variance`.
fn write_exr_variance_layer(path: &Path, w: usize, h: usize, rgb: &[[f32; 3]], var: &[[f32; 3]]) {
    let layer = |name: &str, p: &[[f32; 3]]| {
        Layer::new(
            (w, h),
            LayerAttributes::named(name),
            Encoding::FAST_LOSSLESS,
            AnyChannels::sort(SmallVec::from_vec(rgb_channels("", p))),
        )
    };
    let attributes = ImageAttributes::new(IntegerBounds::from_dimensions((w, h)));
    Image::from_layers(attributes, vec![layer("beauty", rgb), layer("variance", var)])
        .write()
        .to_file(path)
        .expect("write EXR");
}

fn write_png(path: &Path, w: usize, h: usize, codes: &[[u8; 3]]) {
    image::RgbImage::from_raw(w as u32, h as u32, codes.concat()).expect("buffer").save(path).expect("write PNG");
}

/// The sRGB transfer function, written out here independently of the binary.
fn srgb_decode(code: u8) -> f64 {
    let v = f64::from(code) / 255.0;
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

fn srgb_encode(linear: f64) -> u8 {
    let v = if linear <= 0.0031308 { 12.92 * linear } else { 1.055 * linear.powf(1.0 / 2.4) - 0.055 };
    (v * 255.0).round() as u8
}

/// A varied, strictly positive test image.
fn gradient(w: usize, h: usize) -> Pixels {
    pixels(w, h, |x, y| [0.1 + x as f32 * 0.2, 0.5 + y as f32 * 0.3, 2.0 + (x * y) as f32])
}

#[test]
fn identical_images_have_zero_error_and_pass() {
    let dir = TempDir::new("identical");
    let (a, b, a16) = (dir.path("a.exr"), dir.path("b.exr"), dir.path("a16.exr"));
    // Values exact in f16, so the f16 copy is the same image.
    let rgb = pixels(6, 4, |x, y| [0.25 * x as f32, 0.5 + y as f32, 3.0]);
    write_exr(&a, 6, 4, &rgb, None);
    write_exr(&b, 6, 4, &rgb, None);
    write_exr_f16(&a16, 6, 4, &rgb);
    for a in [&a, &a16] {
        let run = compare(a, &b, &["--json", "--threshold", "0"]);
        assert_eq!(run.status, 0, "stderr: {}", run.stderr);
        let r = run.json();
        for field in ["mean_rel", "median_rel", "p90_rel", "p99_rel", "rmse"] {
            assert_eq!(num(&r, field), 0.0, "{field} in {r}");
        }
        assert_eq!((r["width"].as_u64(), r["height"].as_u64()), (Some(6), Some(4)));
        assert_eq!(r["outside_k"], Value::Null);
        assert_eq!(num(&r, "k"), 3.0);
        assert_eq!(num(&r, "threshold"), 0.0);
        assert_eq!(r["passed"], Value::Bool(true));
    }
}

#[test]
fn scaled_reference_gives_relative_error_one_eleventh() {
    let dir = TempDir::new("scaled");
    let (a, b) = (dir.path("a.exr"), dir.path("b.exr"));
    let rgb = gradient(5, 3);
    let scaled: Pixels = rgb.iter().map(|p| p.map(|v| v * 1.1)).collect();
    write_exr(&a, 5, 3, &rgb, None);
    write_exr(&b, 5, 3, &scaled, None);
    let run = compare(&a, &b, &["--json"]);
    assert_eq!(run.status, 0, "stderr: {}", run.stderr);
    let r = run.json();
    // |a - 1.1 a| / (1.1 a) in every channel of every pixel.
    for field in ["mean_rel", "median_rel", "p90_rel", "p99_rel"] {
        assert!((num(&r, field) - 0.1 / 1.1).abs() < 1e-6, "{field} in {r}");
    }
    let squares: f64 = rgb.iter().flat_map(|p| p.map(|v| (0.1 * f64::from(v)).powi(2))).sum();
    let rmse = (squares / (3.0 * rgb.len() as f64)).sqrt();
    assert!((num(&r, "rmse") / rmse - 1.0).abs() < 1e-5, "rmse {} vs {rmse}", num(&r, "rmse"));
    assert_eq!(r["threshold"], Value::Null);
    assert_eq!(r["passed"], Value::Bool(true));

    // The text report states the definition and the numbers.
    let text = compare(&a, &b, &[]);
    assert_eq!(text.status, 0);
    assert!(text.stdout.contains("max(|b|, eps)") && text.stdout.contains("0.090909"), "{}", text.stdout);
}

#[test]
fn exceeded_threshold_exits_1_and_says_so() {
    let dir = TempDir::new("threshold");
    let (a, b) = (dir.path("a.exr"), dir.path("b.exr"));
    let rgb = gradient(4, 4);
    write_exr(&a, 4, 4, &rgb, None);
    write_exr(&b, 4, 4, &rgb.iter().map(|p| p.map(|v| v * 1.1)).collect::<Pixels>(), None);

    let failed = compare(&a, &b, &["--threshold", "0.05"]);
    assert_eq!(failed.status, 1);
    assert!(failed.stderr.contains("mean relative error 0.090909 exceeds threshold 0.05"), "{}", failed.stderr);
    assert!(failed.stdout.contains("FAILED"), "{}", failed.stdout);
    let failed_json = compare(&a, &b, &["--threshold", "0.05", "--json"]);
    assert_eq!(failed_json.status, 1);
    assert_eq!(failed_json.json()["passed"], Value::Bool(false));

    let passed = compare(&a, &b, &["--threshold", "0.1", "--json"]);
    assert_eq!(passed.status, 0, "stderr: {}", passed.stderr);
    assert_eq!(passed.json()["passed"], Value::Bool(true));
}

#[test]
fn size_mismatch_names_both_sizes() {
    let dir = TempDir::new("sizes");
    let (a, b) = (dir.path("a.exr"), dir.path("b.png"));
    write_exr(&a, 4, 3, &gradient(4, 3), None);
    write_png(&b, 3, 4, &[[10, 20, 30]; 12]);
    let run = compare(&a, &b, &[]);
    assert_eq!(run.status, 1);
    assert!(run.stderr.contains("4x3") && run.stderr.contains("3x4"), "{}", run.stderr);
}

#[test]
fn unreadable_files_are_named() {
    let dir = TempDir::new("missing");
    let (a, missing, junk) = (dir.path("a.exr"), dir.path("no-such-image.exr"), dir.path("junk.png"));
    write_exr(&a, 2, 2, &gradient(2, 2), None);
    std::fs::write(&junk, "not an image").unwrap();
    for (x, y, bad) in [(&a, &missing, &missing), (&missing, &a, &missing), (&a, &junk, &junk)] {
        let run = compare(x, y, &[]);
        assert_eq!(run.status, 1);
        assert!(run.stderr.contains(&bad.display().to_string()), "{}", run.stderr);
    }
}

#[test]
fn png_and_exr_of_the_same_content_agree() {
    let dir = TempDir::new("png");
    let (w, h) = (8, 8);
    // Linear values from 0.05 to 1 and their 8-bit sRGB encoding.
    let linear = pixels(w, h, |x, y| {
        let t = (y * w + x) as f32 / (w * h - 1) as f32;
        [0.05 + 0.95 * t, 1.0 - 0.95 * t, 0.3]
    });
    let codes: Vec<[u8; 3]> = linear.iter().map(|p| p.map(|v| srgb_encode(f64::from(v)))).collect();
    let (png, exr, decoded) = (dir.path("a.png"), dir.path("b.exr"), dir.path("decoded.exr"));
    write_png(&png, w, h, &codes);
    write_exr(&exr, w, h, &linear, None);
    write_exr(&decoded, w, h, &codes.iter().map(|p| p.map(|c| srgb_decode(c) as f32)).collect::<Pixels>(), None);

    // Against the exact decoding of its codes the PNG agrees to f32 precision...
    let exact = compare(&png, &decoded, &["--json"]).json();
    assert!(num(&exact, "p99_rel") < 1e-6, "{exact}");
    // ...and against the original linear values to within half an 8-bit step of the sRGB code:
    // rounding moves a code by at most 1/2, and as the decoding is convex that moves the linear
    // value by at most half of the step above the code.
    let bound = linear
        .iter()
        .flat_map(|p| *p)
        .map(|v| {
            // At the top code only rounding down, by at most half the step below, is possible.
            let c = srgb_encode(f64::from(v)).min(254);
            (srgb_decode(c + 1) - srgb_decode(c)) / 2.0 / f64::from(v)
        })
        .fold(0.0, f64::max);
    let r = compare(&png, &exr, &["--json"]).json();
    assert!(num(&r, "p99_rel") <= bound, "{r} vs bound {bound}");
    assert!(num(&r, "mean_rel") > 0.0 && bound < 0.02, "{r} vs bound {bound}");
}

#[test]
fn variance_gives_outside_k_fraction() {
    let dir = TempDir::new("variance");
    let (w, h) = (10, 10);
    // B = 1 with standard error 0.1 everywhere; A is 0.25 off in every channel, and 0.35 off
    // in G for the 20 pixels of the first two rows: outside 3 standard errors there only.
    let b_rgb = vec![[1.0f32; 3]; w * h];
    let var = vec![[0.01f32; 3]; w * h];
    let a_rgb = pixels(w, h, |_, y| if y < 2 { [1.25, 1.35, 1.25] } else { [1.25; 3] });
    let (a, b, b_layer, b_plain) = (dir.path("a.exr"), dir.path("b.exr"), dir.path("b_layer.exr"), dir.path("b0.exr"));
    write_exr(&a, w, h, &a_rgb, None);
    write_exr(&b, w, h, &b_rgb, Some(&var));
    write_exr_variance_layer(&b_layer, w, h, &b_rgb, &var);
    write_exr(&b_plain, w, h, &b_rgb, None);

    for b in [&b, &b_layer] {
        let r = compare(&a, b, &["--json"]).json();
        assert!((num(&r, "outside_k") - 0.2).abs() < 1e-12, "{r}");
        assert!((num(&r, "mean_rel") - (0.8 * 0.25 + 0.2 * (0.85 / 3.0))).abs() < 1e-6, "{r}");
        let r2 = compare(&a, b, &["--json", "--k", "2"]).json();
        assert_eq!((num(&r2, "outside_k"), num(&r2, "k")), (1.0, 2.0), "{r2}");
    }
    // A's own variance does not count: only B's.
    let swapped = compare(&b, &b_plain, &["--json"]).json();
    assert_eq!(swapped["outside_k"], Value::Null);
    let text = compare(&a, &b, &[]);
    assert!(text.stdout.contains("outside 3 standard errors of B: 20.0000% of pixels"), "{}", text.stdout);
}

#[test]
fn heat_map_is_written_with_the_image_size() {
    let dir = TempDir::new("heatmap");
    let (w, h) = (5, 3);
    let (a, b) = (dir.path("render.exr"), dir.path("reference.exr"));
    // Pixel (0, 0) is exact, pixel (1, 0) is 20% off (above --heatmap-max), the rest 5% off.
    let b_rgb = vec![[1.0f32; 3]; w * h];
    let a_rgb = pixels(w, h, |x, y| match (x, y) {
        (0, 0) => [1.0; 3],
        (1, 0) => [1.2; 3],
        _ => [1.05; 3],
    });
    write_exr(&a, w, h, &a_rgb, None);
    write_exr(&b, w, h, &b_rgb, None);

    let run = compare(&a, &b, &["--json"]);
    assert_eq!(run.status, 0, "stderr: {}", run.stderr);
    let default = dir.path("render_vs_reference_diff.png");
    assert_eq!(run.json()["heatmap"].as_str(), Some(default.to_str().unwrap()));
    let map = image::open(&default).expect("default heat map").to_rgb8();
    assert_eq!(map.dimensions(), (w as u32, h as u32));
    assert_eq!(map.get_pixel(0, 0).0, [0x44, 0x01, 0x54], "0 is viridis' dark end");
    assert_eq!(map.get_pixel(1, 0).0, [0xfd, 0xe7, 0x25], "above the max is viridis' bright end");

    // An explicit path and maximum: 5% is then half-way (viridis' middle stop).
    let chosen = dir.path("chosen.png");
    let run = compare(&a, &b, &["--heatmap", chosen.to_str().unwrap(), "--heatmap-max", "0.1"]);
    assert_eq!(run.status, 0, "stderr: {}", run.stderr);
    let map = image::open(&chosen).expect("chosen heat map").to_rgb8();
    assert_eq!(map.dimensions(), (w as u32, h as u32));
    let mid = map.get_pixel(2, 2).0;
    assert!(mid.iter().zip([0x21u8, 0x90, 0x8c]).all(|(&m, e)| m.abs_diff(e) <= 1), "{mid:?}");
}

/// A black reference leaves eps at its floor: the comparison still runs, and says so on stderr
/// and in its text, rather than reporting huge relative errors as if they were meaningful.
#[test]
fn a_black_reference_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    write_exr(&a, 4, 3, &pixels(4, 3, |x, _| [x as f32 * 0.1, 0.0, 0.0]), None);
    write_exr(&b, 4, 3, &pixels(4, 3, |_, _| [0.0; 3]), None);
    let run = compare(&a, &b, &["--heatmap", dir.path().join("h.png").to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stderr.contains("is black, so eps is its floor 1e-12"), "{}", run.stderr);
    assert!(run.stdout.contains("eps = 1.000e-12 (the floor: B is black)"), "{}", run.stdout);
}
