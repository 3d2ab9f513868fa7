//! Fuzz harness: mutated inputs through every public parser, none of which may panic, hang or
//! accept a value that renders to inf or NaN.
//!
//! Targets: `.pltc` tables, `.pltex` textures, scene TOML (the shipped scenes), glTF (text and
//! binary, through a scene), PNG and EXR images. Each mutation is seeded by (target, case), so a
//! failure names what reproduces it. Half of the binary cases have their CRC repaired after the
//! mutation, so that the checks behind the checksum are reached too. What is accepted is checked:
//! tables hold finite, plausible cells, textures finite non-negative texels, scenes coordinates
//! and radiance within the renderers' limits, images finite pixels.
//!
//! The default suite runs [`CASES`] cases per target; `cargo test --release -p
//! polylight-validation --test fuzz -- --ignored` runs [`LONG_CASES`] per target.
//! (`eval` lines are fuzzed through the binary in `polylight-cli/tests/fuzz_eval.rs`.)

use polylight::LtcTable;
use polylight::texture::{LinearImage, PrefilteredTexture};
use polylight_scene::{HdrImage, MAX_COORDINATE, MAX_RADIANCE, Scene, image_in, image_out};
use polylight_validation::mutate::Mutator;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Cases per target in the default suite.
const CASES: u64 = 10_000;
/// Cases per target in the long (ignored) run.
const LONG_CASES: u64 = 1_000_000;

/// Every panic in this process, caught or not (a library that catches its own panics and
/// returns an error still counts), with the target and case it happened in.
static PANICS: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

std::thread_local! {
    static CURRENT: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

fn count_panics() {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let case = CURRENT.with(|c| c.borrow().clone());
            PANICS.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push(format!("{case}: {info}"));
        }));
    });
}

/// Runs `case` for case numbers `0..cases` in parallel: the first panic (even one a library
/// catches) or failed check is reported with its target, seed and case number. A case returns whether its input was
/// accepted; both outcomes must occur, or the target tests nothing (every mutation refused) or
/// refuses nothing.
fn fuzz(target: &str, seed: u64, cases: u64, case: impl Fn(&mut Mutator, u64) -> Result<bool, String> + Sync) {
    count_panics();
    let outcomes: Vec<Result<bool, String>> = (0..cases)
        .into_par_iter()
        .map(|n| {
            CURRENT.with(|c| *c.borrow_mut() = format!("{target} seed {seed} case {n}"));
            let mut mutator = Mutator::new(seed, n);
            match catch_unwind(AssertUnwindSafe(|| case(&mut mutator, n))) {
                Ok(Ok(accepted)) => Ok(accepted),
                Ok(Err(message)) => Err(format!("{target} seed {seed} case {n}: {message}")),
                Err(_) => Err(format!("{target} seed {seed} case {n}: panicked")),
            }
        })
        .collect();
    let panics = std::mem::take(&mut *PANICS.lock().unwrap_or_else(std::sync::PoisonError::into_inner));
    assert!(panics.is_empty(), "{} panics, the first: {}", panics.len(), panics[0]);
    if let Some(Err(failure)) = outcomes.iter().find(|o| o.is_err()) {
        panic!("{failure}");
    }
    let accepted = outcomes.iter().filter(|o| matches!(o, Ok(true))).count();
    eprintln!("{target}: {cases} cases, {accepted} accepted and checked, {} refused", cases as usize - accepted);
    assert!(accepted > 0 && accepted < cases as usize, "{target}: {accepted} of {cases} accepted");
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Overwrites the little-endian CRC-32 at `at` with that of `bytes[from..]` (when long enough).
fn repair_crc(bytes: &mut [u8], at: usize, from: usize) {
    if bytes.len() >= from && from >= at + 4 {
        let crc = crc32fast::hash(&bytes[from..]);
        bytes[at..at + 4].copy_from_slice(&crc.to_le_bytes());
    }
}

fn table_case(base: &[u8], m: &mut Mutator, n: u64) -> Result<bool, String> {
    let mut bytes = m.bytes(base);
    if n.is_multiple_of(2) {
        repair_crc(&mut bytes, 36, 40);
    }
    let Ok(table) = LtcTable::from_bytes(&bytes) else { return Ok(false) };
    for e in table.cells() {
        let values = [e.m_inv[0], e.m_inv[1], e.m_inv[2], e.m_inv[3], e.norm, e.fresnel];
        if values.iter().any(|v| !v.is_finite()) || e.norm < 0.0 || e.fresnel < 0.0 || e.fresnel > e.norm * 1.001 + 1e-6
        {
            return Err(format!("accepted an impossible cell {e:?}"));
        }
    }
    Ok(true)
}

fn texture_case(base: &[u8], m: &mut Mutator, n: u64) -> Result<bool, String> {
    let mut bytes = m.bytes(base);
    if n.is_multiple_of(2) {
        repair_crc(&mut bytes, 28, 32);
    }
    let Ok(texture) = PrefilteredTexture::from_bytes(&bytes) else { return Ok(false) };
    let bad = texture.levels().iter().flat_map(|l| l.texels()).flatten().find(|c| !(c.is_finite() && **c >= 0.0));
    bad.map_or(Ok(true), |c| Err(format!("accepted texel value {c}")))
}

fn scene_case(texts: &[String], m: &mut Mutator, n: u64) -> Result<bool, String> {
    let text = m.text(&texts[n as usize % texts.len()], false);
    let text = String::from_utf8(text).expect("text mutations keep UTF-8");
    match Scene::parse_in(&text, "fuzz.toml", &repo().join("scenes")) {
        Ok(scene) => check_scene(&scene).map(|()| true),
        Err(e) => {
            let shown = e.to_string();
            if shown.starts_with("fuzz.toml:") {
                Ok(false)
            } else {
                Err(format!("error without its file and line: {shown}"))
            }
        }
    }
}

/// What an accepted scene holds is within the renderers' limits.
fn check_scene(scene: &Scene) -> Result<(), String> {
    let far = |p: glam::DVec3| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE;
    for (i, light) in scene.lights.iter().enumerate() {
        let texel = light.texture.as_ref().map_or(1.0, |t| f64::from(t.brightest_texel()));
        if light.vertices.iter().any(|v| far(*v)) || light.radiance().max_element() * texel > MAX_RADIANCE {
            return Err(format!("light {i} accepted beyond the limits: {:?}", light.vertices));
        }
    }
    for (i, light) in scene.shape_lights.iter().enumerate() {
        let radiance = light.color.max_element() * light.intensity;
        if !radiance.is_finite() || radiance > MAX_RADIANCE {
            return Err(format!("shape light {i} accepted with radiance beyond the limit"));
        }
    }
    if far(scene.camera.position) || far(scene.camera.look_at) {
        return Err("camera accepted beyond the limits".into());
    }
    Ok(())
}

/// A scene with one glTF object: the mutated file, written where the scene finds it.
fn gltf_case(base: &[u8], binary: bool, dir: &Path, m: &mut Mutator, n: u64) -> Result<bool, String> {
    let bytes = if binary { m.bytes(base) } else { m.text(std::str::from_utf8(base).expect("UTF-8 glTF"), true) };
    let name = format!("case-{n}.{}", if binary { "glb" } else { "gltf" });
    std::fs::write(dir.join(&name), &bytes).map_err(|e| e.to_string())?;
    let text = format!(
        "[camera]\nposition = [0, 2, 6]\nlook_at = [0, 0, 0]\nfov_y_deg = 40\n\n[[object]]\nshape = \"gltf\"\npath = \"{name}\"\n"
    );
    let result = Scene::parse_in(&text, "fuzz.toml", dir);
    std::fs::remove_file(dir.join(&name)).ok();
    match result {
        Ok(scene) => check_scene(&scene).map(|()| true),
        Err(_) => Ok(false),
    }
}

fn image_case(base: &[u8], ext: &str, dir: &Path, m: &mut Mutator, n: u64) -> Result<bool, String> {
    let path = dir.join(format!("case-{n}.{ext}"));
    std::fs::write(&path, m.bytes(base)).map_err(|e| e.to_string())?;
    let result = image_in::read_linear_image(&path);
    let texture = image_in::read_texture_image(&path);
    std::fs::remove_file(&path).ok();
    if let Ok(image) = &result
        && image.rgb.iter().flatten().any(|v| !v.is_finite())
    {
        return Err("accepted a non-finite pixel".into());
    }
    if let Ok(texture) = texture
        && texture.texels().iter().flatten().any(|v| !(v.is_finite() && *v >= 0.0))
    {
        return Err("accepted a non-finite or negative texel".into());
    }
    Ok(result.is_ok())
}

fn table_base() -> Vec<u8> {
    LtcTable::ggx().resampled(8).expect("8x8").to_bytes()
}

fn texture_base() -> Vec<u8> {
    let image = LinearImage::new(4, 3, (0..12).map(|i| [i as f32 / 12.0, 0.5, 1.0]).collect()).expect("image");
    PrefilteredTexture::with_levels(&image, 2).expect("levels").to_bytes()
}

fn scene_texts() -> Vec<String> {
    ["default.toml", "shapes.toml", "mesh.toml", "tiny.toml"]
        .iter()
        .map(|f| std::fs::read_to_string(repo().join("scenes").join(f)).expect("a shipped scene"))
        .collect()
}

/// A small image of each format, written by the project's own writers.
fn image_bases(dir: &Path) -> [(Vec<u8>, &'static str); 2] {
    let image = HdrImage { width: 8, height: 4, pixels: (0..32).map(|i| [i as f32 / 32.0, 0.25, 2.0]).collect() };
    ["png", "exr"].map(|ext| {
        let path = dir.join(format!("base.{ext}"));
        image_out::write_image(&path, &image, 0.0).expect("write the base image");
        (std::fs::read(&path).expect("read it back"), ext)
    })
}

fn gltf_bases() -> [(Vec<u8>, bool); 2] {
    let assets = repo().join("crates/polylight-render/tests/assets");
    [
        (std::fs::read(assets.join("cube.gltf")).expect("cube.gltf"), false),
        (std::fs::read(assets.join("cube.glb")).expect("cube.glb"), true),
    ]
}

fn run_all(cases: u64) {
    let (table, texture) = (table_base(), texture_base());
    fuzz("pltc", 1, cases, |m, n| table_case(&table, m, n));
    fuzz("pltex", 2, cases, |m, n| texture_case(&texture, m, n));
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (k, (base, ext)) in image_bases(dir.path()).iter().enumerate() {
        fuzz(ext, 3 + k as u64, cases, |m, n| image_case(base, ext, dir.path(), m, n));
    }
}

#[test]
fn binary_formats_and_images_survive_mutation() {
    run_all(CASES);
}

#[test]
fn scenes_survive_mutation() {
    let texts = scene_texts();
    fuzz("scene", 5, CASES, |m, n| scene_case(&texts, m, n));
}

#[test]
fn gltf_files_survive_mutation() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (k, (base, binary)) in gltf_bases().iter().enumerate() {
        fuzz(if *binary { "glb" } else { "gltf" }, 6 + k as u64, CASES, |m, n| {
            gltf_case(base, *binary, dir.path(), m, n)
        });
    }
}

#[test]
#[ignore = "long: a million cases per target (cargo test --release -- --ignored)"]
fn long_binary_formats_and_images() {
    run_all(LONG_CASES);
}

#[test]
#[ignore = "long: a million cases per target (cargo test --release -- --ignored)"]
fn long_scenes_and_gltf() {
    let texts = scene_texts();
    fuzz("scene", 15, LONG_CASES, |m, n| scene_case(&texts, m, n));
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (k, (base, binary)) in gltf_bases().iter().enumerate() {
        fuzz(if *binary { "glb" } else { "gltf" }, 16 + k as u64, LONG_CASES, |m, n| {
            gltf_case(base, *binary, dir.path(), m, n)
        });
    }
}
