//! `polylight export` and `polylight fit --out` with the export formats: the files each
//! extension asks for, with their magic numbers; unknown extensions refused before any work.
//! (The formats' contents are checked against independent readers in the core crate's
//! `tests/export.rs`.)

mod common;

use common::TempDir;
use std::process::Command;

fn polylight() -> Command {
    Command::new(env!("CARGO_BIN_EXE_polylight"))
}

#[test]
fn export_writes_every_format_by_extension() {
    let tmp = TempDir::new("export");
    let names = ["t.pltc", "t.ktx2", "t.dds", "t.json", "t.wgsl", "t.rs", "t.h", "t.js"];
    let mut cmd = polylight();
    cmd.arg("export");
    for name in names {
        cmd.arg("--out").arg(tmp.path(name));
    }
    let output = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("half-float storage error: max abs"), "{stderr}");
    let starts = |file: &str, magic: &[u8]| {
        let bytes = std::fs::read(tmp.path(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(bytes.starts_with(magic), "{file} starts with {:?}", &bytes[..magic.len().min(bytes.len())]);
    };
    starts("t.pltc", b"PLTCTAB\0");
    starts("t.ktx2", &[0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB]);
    starts("t_1.dds", b"DDS ");
    starts("t_2.dds", b"DDS ");
    starts("t.provenance.txt", b"polylight");
    starts("t.json", b"{");
    for source in ["t.wgsl", "t.rs", "t.h", "t.js"] {
        starts(source, b"// LTC table written by polylight");
    }
    // The .pltc export is the shipped table, byte for byte.
    let shipped = include_bytes!("../../polylight/tables/ggx_64.pltc");
    assert_eq!(std::fs::read(tmp.path("t.pltc")).unwrap(), shipped);
}

#[test]
fn unknown_extension_is_refused_before_work() {
    let tmp = TempDir::new("export-bad");
    for sub in [&["export"][..], &["fit", "--size", "64"][..]] {
        let output = polylight().args(sub).arg("--out").arg(tmp.path("t.png")).output().unwrap();
        assert!(!output.status.success());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("t.png: unknown table format `.png`"), "{stderr}");
    }
    let output = polylight()
        .args(["export", "--table"])
        .arg(tmp.path("missing.pltc"))
        .arg("--out")
        .arg(tmp.path("t.json"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing.pltc"));
}

#[test]
fn fit_writes_several_formats_in_one_run() {
    let tmp = TempDir::new("fit-export");
    let output = polylight()
        .args(["fit", "--size", "8", "--quiet", "--out"])
        .arg(tmp.path("small.pltc"))
        .arg("--out")
        .arg(tmp.path("small.ktx2"))
        .args(["--ktx2", "rgba32f"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let table = polylight::LtcTable::read(&tmp.path("small.pltc")).unwrap();
    assert_eq!(table.size(), 8);
    assert!(table.provenance().contains("--out small.pltc --out small.ktx2"), "{}", table.provenance());
    let ktx2 = std::fs::read(tmp.path("small.ktx2")).unwrap();
    // vkFormat 109 (RGBA32F) right after the 12-byte identifier.
    assert_eq!(u32::from_le_bytes(ktx2[12..16].try_into().unwrap()), 109);
}
