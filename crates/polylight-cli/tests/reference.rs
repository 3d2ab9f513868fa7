//! Integration tests of `polylight reference`: the EXR with its variance, read back by
//! `polylight compare`; PNG output and previews; shadows; bad output names, bad sample counts
//! and missing scene files.

mod common;

use common::TempDir;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn polylight(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_polylight")).args(args).current_dir(dir).output().expect("run polylight")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The EXR's channels by name, as f32 planes.
fn channels(path: &Path) -> Vec<(String, Vec<f32>)> {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("read EXR");
    image.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect()
}

fn plane<'a>(channels: &'a [(String, Vec<f32>)], name: &str) -> &'a [f32] {
    &channels.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no channel {name}")).1
}

#[test]
fn the_reference_exr_carries_a_variance_that_compare_reads() {
    let dir = TempDir::new("reference");
    let size = ["--width", "24", "--height", "16"];
    let out =
        polylight(&[&["reference", "--out", "ref.exr", "--spp", "8", "--seed", "3"], &size[..]].concat(), dir.dir());
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("rendered the reference of the default scene at 24x16, 8 spp, no shadows, in"), "{err}");
    assert!(err.contains("mean relative standard error:"), "{err}");
    let ltc = polylight(&[&["render", "--backend", "cpu", "--out", "ltc.exr"], &size[..]].concat(), dir.dir());
    assert!(ltc.status.success(), "{}", stderr(&ltc));

    // The fraction of pixels outside k standard errors, computed here from the two files.
    let (a, b) = (channels(&dir.path("ltc.exr")), channels(&dir.path("ref.exr")));
    let outside = |k: f32| {
        let n = plane(&b, "R").len();
        let count = (0..n)
            .filter(|&i| {
                ["R", "G", "B"].iter().any(|c| {
                    let sigma = plane(&b, &format!("var.{c}"))[i].sqrt();
                    (plane(&a, c)[i] - plane(&b, c)[i]).abs() > k * sigma
                })
            })
            .count();
        count as f64 / n as f64
    };
    assert!(plane(&b, "var.G").iter().any(|&v| v > 0.0), "the variance is not all zero");
    for k in ["3", "1"] {
        let run = polylight(&["compare", "ltc.exr", "ref.exr", "--json", "--k", k], dir.dir());
        assert!(run.status.success(), "{}", stderr(&run));
        let report: Value = serde_json::from_slice(&run.stdout).expect("JSON report");
        let reported = report["outside_k"].as_f64().unwrap_or_else(|| panic!("no outside_k in {report}"));
        let expected = outside(k.parse().unwrap());
        assert!((reported - expected).abs() < 1e-12, "k = {k}: compare says {reported}, the files say {expected}");
    }
    // Not vacuous: some pixels are outside 1 standard error; the reference against itself is
    // never outside.
    assert!(outside(1.0) > 0.0);
    let same = polylight(&["compare", "ref.exr", "ref.exr", "--json"], dir.dir());
    let report: Value = serde_json::from_slice(&same.stdout).expect("JSON report");
    assert_eq!(report["outside_k"].as_f64(), Some(0.0), "{report}");
}

#[test]
fn png_preview_and_shadows() {
    let dir = TempDir::new("reference-png");
    let out = polylight(
        &["reference", "--out", "ref.png", "--spp", "4", "--width", "20", "--height", "10", "--shadows", "--quiet"],
        dir.dir(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("4 spp with shadows"), "{}", stderr(&out));
    let png = image::open(dir.path("ref.png")).expect("a PNG");
    assert_eq!((png.width(), png.height()), (20, 10));
    // The EXR and a preview from one run; the preview must be a PNG.
    let both = polylight(
        &["reference", "--out", "r.exr", "--preview", "r.png", "--spp", "2", "--width", "20", "--height", "10"],
        dir.dir(),
    );
    assert!(both.status.success(), "{}", stderr(&both));
    assert!(dir.path("r.exr").is_file() && dir.path("r.png").is_file());
    let bad = polylight(&["reference", "--out", "s.exr", "--preview", "s.exr", "--spp", "2"], dir.dir());
    assert!(!bad.status.success());
    assert!(stderr(&bad).contains("s.exr: the preview is a PNG; use .png"), "{}", stderr(&bad));
    assert!(!dir.path("s.exr").exists());
}

#[test]
fn bad_output_names_sample_counts_and_scenes_are_errors() {
    let dir = TempDir::new("reference-bad");
    let tiny = ["--width", "8", "--height", "8", "--spp", "2"];
    let run = |args: &[&str]| polylight(&[&["reference"], args, &tiny[..]].concat(), dir.dir());

    let jpg = run(&["--out", "x.jpg"]);
    assert!(!jpg.status.success());
    assert!(stderr(&jpg).contains("x.jpg: unknown image extension; use .exr"), "{}", stderr(&jpg));
    assert!(!dir.path("x.jpg").exists());

    let missing = run(&["nowhere.toml", "--out", "x.exr"]);
    assert!(!missing.status.success());
    assert!(stderr(&missing).contains("nowhere.toml"), "{}", stderr(&missing));
    assert!(!dir.path("x.exr").exists());

    let broken = dir.path("broken.toml");
    std::fs::write(&broken, "[camera]\nposition = [0, 1, 2]\n").unwrap();
    let bad = run(&[broken.to_str().unwrap(), "--out", "x.exr"]);
    assert!(!bad.status.success());
    assert!(stderr(&bad).contains("broken.toml"), "{}", stderr(&bad));

    let no_out = run(&[]);
    assert!(!no_out.status.success());
    assert!(stderr(&no_out).contains("--out"), "{}", stderr(&no_out));

    let one = polylight(&["reference", "--out", "x.exr", "--spp", "1"], dir.dir());
    assert!(!one.status.success());
    assert!(stderr(&one).contains("--spp"), "{}", stderr(&one));
}
