//! `polylight render --table FILE` and `polylight view --table FILE`: the renderers shade with
//! any fitted table. A fresh 64x64 GGX fit gives the default image bit for bit (the shipped
//! table is that fit); a table of another size or BRDF changes the image, on both backends;
//! unreadable tables and per-light specular with another BRDF's table are refused by name.

mod common;

use common::TempDir;
use polylight_render::image_in::read_linear_image;
use std::path::Path;
use std::process::{Command, Output};

fn polylight(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_polylight")).args(args).current_dir(dir).output().expect("run polylight")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Fits a table with `polylight fit --quiet --out NAME EXTRA..` in `dir`.
fn fit(dir: &TempDir, name: &str, extra: &[&str]) -> String {
    let path = dir.path(name).to_str().unwrap().to_owned();
    let out = polylight(&[&["fit", "--quiet", "--out", &path][..], extra].concat(), dir.dir());
    assert!(out.status.success(), "fit {extra:?}: {}", stderr(&out));
    path
}

/// The 64x36 default-scene image of `polylight render --backend BACKEND EXTRA..`, or `None`
/// where the GPU backend finds no adapter (a failure with `POLYLIGHT_REQUIRE_GPU=1`).
fn render(dir: &TempDir, backend: &str, extra: &[&str]) -> Option<Vec<[f64; 3]>> {
    let file = dir.path("out.exr");
    let args = ["render", "--backend", backend, "--width", "64", "--height", "36", "--out", file.to_str().unwrap()];
    let out = polylight(&[&args[..], extra].concat(), dir.dir());
    if !out.status.success() && backend == "gpu" && stderr(&out).contains("no GPU adapter") {
        assert!(std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"), "{}", stderr(&out));
        eprintln!("render --backend gpu: skipped, no GPU adapter");
        return None;
    }
    assert!(out.status.success(), "render --backend {backend} {extra:?}: {}", stderr(&out));
    Some(read_linear_image(&file).unwrap_or_else(|e| panic!("{e}")).rgb)
}

/// The share of channels brighter than 1e-3 in `a` that differ from `b` by over 0.1%.
fn changed_share(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let (mut changed, mut lit) = (0usize, 0usize);
    for (p, q) in a.iter().zip(b) {
        for c in 0..3 {
            if p[c] > 1e-3 {
                lit += 1;
                changed += usize::from((q[c] / p[c] - 1.0).abs() > 1e-3);
            }
        }
    }
    changed as f64 / lit.max(1) as f64
}

#[test]
fn a_fresh_64_fit_renders_the_default_image_bit_for_bit() {
    let dir = TempDir::new("table-fresh");
    let fresh = fit(&dir, "fresh.pltc", &[]);
    for backend in ["cpu", "gpu"] {
        let Some(default) = render(&dir, backend, &[]) else { continue };
        let with_table = render(&dir, backend, &["--table", &fresh]).expect("the adapter was there a moment ago");
        assert!(with_table == default, "--backend {backend}: --table with a fresh 64x64 fit changed the image");
    }
}

#[test]
fn tables_of_another_size_or_brdf_change_the_image_on_both_backends() {
    let dir = TempDir::new("table-other");
    let small = fit(&dir, "ggx_16.pltc", &["--size", "16"]);
    let beckmann = fit(&dir, "beckmann_16.pltc", &["--size", "16", "--brdf", "beckmann"]);
    let cpu_default = render(&dir, "cpu", &[]).unwrap();
    let cpu_small = render(&dir, "cpu", &["--table", &small]).unwrap();
    let cpu_beckmann = render(&dir, "cpu", &["--table", &beckmann]).unwrap();
    for (what, image) in [("16x16 GGX", &cpu_small), ("16x16 Beckmann", &cpu_beckmann)] {
        let share = changed_share(&cpu_default, image);
        assert!(share > 0.05, "CPU, {what} table: only {share:.3} of the lit channels changed");
    }
    // The GPU takes the same table: its image moves away from its default and to the CPU's.
    let Some(gpu_default) = render(&dir, "gpu", &[]) else { return };
    let gpu_small = render(&dir, "gpu", &["--table", &small]).unwrap();
    assert!(changed_share(&gpu_default, &gpu_small) > 0.05, "the GPU ignored --table");
    let (before, after) = (changed_share(&cpu_small, &gpu_default), changed_share(&cpu_small, &gpu_small));
    assert!(
        after < before / 2.0,
        "GPU vs CPU with the 16x16 table: {after:.3} of channels differ (default: {before:.3})"
    );
}

#[test]
fn bad_tables_and_impossible_combinations_are_refused_by_name() {
    let dir = TempDir::new("table-bad");
    let missing = dir.path("no-such-table.pltc");
    let missing = missing.to_str().unwrap();
    for command in ["render", "view"] {
        let out = polylight(&[command, "--table", missing], dir.dir());
        let err = stderr(&out);
        assert!(!out.status.success() && err.contains("--table") && err.contains("no-such-table.pltc"), "{err}");
    }
    std::fs::write(dir.path("junk.pltc"), b"PLTCTAB\0 not a table").unwrap();
    let out = polylight(&["render", "--backend", "cpu", "--table", "junk.pltc"], dir.dir());
    assert!(!out.status.success() && stderr(&out).contains("junk.pltc"), "{}", stderr(&out));
    // Per-light specular evaluates GGX at each light: with a Beckmann table it is refused.
    let beckmann = fit(&dir, "beckmann_8.pltc", &["--size", "8", "--brdf", "beckmann"]);
    for command in ["render", "view"] {
        let out = polylight(&[command, "--table", &beckmann, "--specular", "per-light"], dir.dir());
        let err = stderr(&out);
        assert!(!out.status.success() && err.contains("beckmann") && err.contains("GGX"), "{command}: {err}");
    }
    assert!(!dir.path("polylight.png").exists(), "a refused render wrote an image");
    // eval's reference integrates GGX: with a Beckmann table it is refused by name, while the
    // table's own LTC answer is given.
    let eval = |args: &[&str]| {
        let query =
            r#"{"roughness":0.5,"view":[0,0,1],"two_sided":true,"polygon":[[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]]}"#;
        common::run_with_stdin(&[&["eval"][..], args].concat(), Some(dir.dir()), &[], format!("{query}\n").into_bytes())
    };
    let out = eval(&["--table", &beckmann, "--reference", "--samples", "64"]);
    let err = stderr(&out);
    assert!(!out.status.success() && err.contains("--reference") && err.contains("beckmann"), "{err}");
    let out = eval(&["--table", &beckmann]);
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("specular"), "{}", stderr(&out));
}
