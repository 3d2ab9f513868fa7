//! Textured lights from the command line: `polylight prefilter` and `polylight eval` with a
//! `"texture"` field (sRGB decoding of PNGs, linear EXRs, RGB answers, errors naming the field).

use polylight::texture::PrefilteredTexture;
use serde_json::{Value, json};
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn polylight(args: &[&str], stdin: &str, dir: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_polylight"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start polylight");
    child.stdin.take().expect("stdin").write_all(stdin.as_bytes()).expect("write stdin");
    child.wait_with_output().expect("run polylight")
}

fn answers(output: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&output.stdout).lines().map(|l| serde_json::from_str(l).expect("JSON line")).collect()
}

fn rgb(answer: &Value, field: &str) -> [f64; 3] {
    let v = answer[field].as_array().unwrap_or_else(|| panic!("{answer}: `{field}` is not an array"));
    assert_eq!(v.len(), 3, "{answer}");
    [0, 1, 2].map(|i| v[i].as_f64().expect("number"))
}

/// The numbers of `field` in an answer line, parsed from the text with Rust's correctly
/// rounded parser (serde_json's default float parsing may be off by an ulp, which the exact
/// comparisons below would see).
fn exact(line: &str, field: &str) -> Vec<f64> {
    let key = format!("\"{field}\":");
    let start = line.find(&key).unwrap_or_else(|| panic!("{line} has no `{field}`")) + key.len();
    let rest = line[start..].trim_start_matches('[');
    let end = rest.find([']', '}']).expect("end of the field");
    let text = if line[start..].starts_with('[') { &rest[..end] } else { rest[..end].split(',').next().unwrap() };
    text.split(',').map(|x| x.trim().parse().expect("a number")).collect()
}

fn write_png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) {
    image::RgbImage::from_fn(w, h, |x, y| image::Rgb(f(x, y))).save(path).expect("write PNG");
}

/// The sRGB decoding (IEC 61966-2-1) of an 8-bit value, as a reader would store it (f32).
fn srgb(v: u8) -> f64 {
    let c = f64::from(v) / 255.0;
    let linear = if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) };
    f64::from(linear as f32)
}

/// A unit square at height 1 over the point, lit side down, in texture order.
const SQUARE: [[f64; 3]; 4] = [[-0.5, -0.5, 1.0], [-0.5, 0.5, 1.0], [0.5, 0.5, 1.0], [0.5, -0.5, 1.0]];

fn query(texture: Option<&str>) -> Value {
    let mut q = json!({"roughness": 0.6, "f0": 0.5, "view": [0.4, 0.1, 0.9], "polygon": SQUARE});
    if let Some(t) = texture {
        q["texture"] = json!(t);
    }
    q
}

#[test]
fn prefilter_writes_the_set_eval_and_the_core_read() {
    let dir = tempfile::tempdir().unwrap();
    write_png(&dir.path().join("glass.png"), 12, 8, |x, y| [(x * 20) as u8, (y * 30) as u8, 200]);
    let out = polylight(&["prefilter", "glass.png"], "", dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let texture = PrefilteredTexture::read(&dir.path().join("glass.pltex")).expect("default output name");
    assert_eq!((texture.width(), texture.height()), (12, 8));
    assert_eq!(texture.levels().len(), PrefilteredTexture::default_levels(12, 8));
    // Level 0 inside the border is the decoded image: texel (3, 2) = (60, 60, 200) in sRGB.
    let level = &texture.levels()[0];
    let t = level.texels()[(3 + 3) + (2 + 2) * level.width()];
    assert_eq!(t.map(f64::from), [srgb(60), srgb(60), srgb(200)]);

    let out = polylight(&["prefilter", "glass.png", "--out", "three.pltex", "--levels", "3"], "", dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(PrefilteredTexture::read(&dir.path().join("three.pltex")).unwrap().levels().len(), 3);

    let out = polylight(&["prefilter", "glass.png", "--levels", "0"], "", dir.path());
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--levels"), "{}", String::from_utf8_lossy(&out.stderr));
    let out = polylight(&["prefilter", "missing.png"], "", dir.path());
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.png"));
    // The output may not replace its source, named either way.
    let before = std::fs::read(dir.path().join("glass.png")).unwrap();
    for out_name in ["glass.png", "./glass.png"] {
        let out = polylight(&["prefilter", "glass.png", "--out", out_name], "", dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("is the input image itself"), "{err}");
    }
    assert_eq!(std::fs::read(dir.path().join("glass.png")).unwrap(), before, "the source was changed");
}

#[test]
fn constant_textures_scale_the_untextured_answer_by_their_linear_colour() {
    let dir = tempfile::tempdir().unwrap();
    // 10 is on the sRGB curve's linear segment, 128 and 255 on its power segment.
    write_png(&dir.path().join("c.png"), 3, 5, |_, _| [10, 128, 255]);
    exr::prelude::write_rgb_file(dir.path().join("c.exr"), 4, 2, |_, _| (0.5f32, 2.0f32, 0.0f32)).expect("EXR");
    let input = [query(None), query(Some("c.png")), query(Some("c.exr"))].map(|q| format!("{q}\n")).concat();
    let out = polylight(&["eval"], &input, dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let a = answers(&out);
    let text: Vec<String> = String::from_utf8_lossy(&out.stdout).lines().map(String::from).collect();
    let (specular, diffuse) = (exact(&text[0], "specular")[0], exact(&text[0], "diffuse")[0]);
    assert!(specular > 0.0 && diffuse > 0.0);
    // EXR is linear and f32 exact: the product is exact.
    assert_eq!(exact(&text[2], "specular"), [0.5, 2.0, 0.0].map(|c| specular * c));
    assert_eq!(exact(&text[2], "diffuse"), [0.5, 2.0, 0.0].map(|c| diffuse * c));
    // PNG: decoded from sRGB; the reader divides by 255 in f32 before decoding, so allow f32
    // rounding (2 ulp) against this f64 decode.
    for (field, plain) in [("specular", specular), ("diffuse", diffuse)] {
        for (got, v) in rgb(&a[1], field).into_iter().zip([10u8, 128, 255]) {
            let want = plain * srgb(v);
            assert!((got - want).abs() <= 2.5e-7 * want, "{field} for sRGB {v}: {got} vs {want}");
        }
    }
}

#[test]
fn textured_reference_fields_are_rgb_and_agree_with_the_ltc() {
    let dir = tempfile::tempdir().unwrap();
    write_png(&dir.path().join("h.png"), 16, 16, |x, _| if x < 8 { [255, 0, 0] } else { [0, 0, 255] });
    let out =
        polylight(&["eval", "--reference", "--samples", "20000"], &format!("{}\n", query(Some("h.png"))), dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let a = &answers(&out)[0];
    for field in ["specular_ref", "specular_stderr", "diffuse_ref", "diffuse_stderr"] {
        rgb(a, field);
    }
    // Red left, blue right, nothing green; a square centred over the point sees both halves.
    let (d, r) = (rgb(a, "diffuse"), rgb(a, "diffuse_ref"));
    assert_eq!((d[1], r[1]), (0.0, 0.0));
    for c in [0, 2] {
        // 10%: the fetch's error for this light (measured 2-4%) plus the reference's noise.
        assert!((d[c] - r[c]).abs() < 0.1 * r[c], "diffuse {d:?} vs reference {r:?}");
    }
}

#[test]
fn bad_textures_are_errors_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("corrupt.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    write_png(&dir.path().join("ok.png"), 2, 2, |_, _| [255, 255, 255]);
    let mut triangle = query(Some("ok.png"));
    triangle["polygon"] = json!([[-0.5, -0.5, 1.0], [-0.5, 0.5, 1.0], [0.5, 0.5, 1.0]]);
    let mut dart = query(Some("ok.png"));
    dart["polygon"] = json!([[0.0, 0.0, 1.0], [0.0, 2.0, 1.0], [0.5, 0.5, 1.0], [2.0, 0.0, 1.0]]);
    let mut number = query(None);
    number["texture"] = json!(3);
    let lines = [query(Some("missing.png")), query(Some("corrupt.png")), triangle, dart, number, query(Some("ok.png"))];
    let out = polylight(&["eval"], &lines.map(|q| format!("{q}\n")).concat(), dir.path());
    assert_eq!(out.status.code(), Some(1));
    let a = answers(&out);
    assert_eq!(a.len(), 6);
    for (answer, needle) in a.iter().zip(["missing.png", "corrupt.png", "4 vertices", "convex", "file name"]) {
        let e = answer["error"].as_str().unwrap_or_else(|| panic!("{answer} is not an error"));
        assert!(e.starts_with("field `texture`") && e.contains(needle), "{e}");
    }
    // The good line is still answered.
    assert_eq!(rgb(&a[5], "diffuse").len(), 3);
}

/// An EXR whose colour is in a layer named `Beauty` with lower-case channels `r`, `g`, `b`, `a`
/// (so its channels read `Beauty.r`...), which the one image loader accepts.
fn write_layered_lower_case_exr(path: &Path, w: usize, h: usize, rgb: &[[f32; 3]]) {
    use exr::prelude::*;
    let plane = |c: usize| FlatSamples::F32(rgb.iter().map(|v| v[c]).collect());
    let channels = vec![
        AnyChannel::new("r", plane(0)),
        AnyChannel::new("g", plane(1)),
        AnyChannel::new("b", plane(2)),
        AnyChannel::new("a", FlatSamples::F32(vec![1.0; w * h])),
    ];
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("Beauty"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(SmallVec::from_vec(channels)),
    );
    Image::from_layer(layer).write().to_file(path).expect("write EXR");
}

#[test]
fn a_layered_lower_case_exr_loads_the_same_in_prefilter_eval_and_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (3, 2);
    let texels: Vec<[f32; 3]> = (0..w * h).map(|i| [i as f32 * 0.25, 1.0 - i as f32 * 0.125, 2.0]).collect();
    write_layered_lower_case_exr(&dir.path().join("layered.exr"), w, h, &texels);
    exr::prelude::write_rgb_file(dir.path().join("plain.exr"), w, h, |x, y| {
        let t = texels[x + y * w];
        (t[0], t[1], t[2])
    })
    .expect("EXR");

    // `polylight prefilter` and the scene loader (polylight_render) read the same image.
    let out = polylight(&["prefilter", "layered.exr"], "", dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let prefiltered = PrefilteredTexture::read(&dir.path().join("layered.pltex")).unwrap();
    let scene = polylight_render::LightTexture::load("layered.exr", dir.path()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(*scene.texture, prefiltered);
    assert_eq!(scene.unfiltered(), (w, h, texels));

    // `polylight eval` answers the same for it as for the plain `R`, `G`, `B` file.
    let input = [query(Some("layered.exr")), query(Some("plain.exr"))].map(|q| format!("{q}\n")).concat();
    let out = polylight(&["eval"], &input, dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<String> = String::from_utf8_lossy(&out.stdout).lines().map(String::from).collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].replace("layered.exr", "plain.exr"), lines[1]);
}
