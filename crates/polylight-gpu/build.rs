//! Composes the WGSL of both passes from `shaders/` and polylight-wgsl's WESL package into
//! `OUT_DIR` (`src/shaders.rs` includes them). No mangling and no stripping: the output keeps
//! every name (the pipeline overrides, the host structs' WGSL twins and the functions the
//! test kernels call), and the driver's compiler drops what an entry point does not use.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let shaders = manifest.join("shaders");
    println!("cargo::rerun-if-changed=shaders");
    let mut compiler = polylight_wgsl::compiler(&shaders);
    compiler.set_mangler(wesl::ManglerKind::None).use_stripping(false);
    for root in ["shade", "visibility", "shape_functions"] {
        let path = format!("package::{root}").parse().expect("module path");
        let wgsl = compiler.compile(&path).unwrap_or_else(|e| panic!("composing shaders/{root}: {e}")).to_string();
        std::fs::write(out.join(format!("{root}.wgsl")), wgsl).expect("writing the composed WGSL");
    }
}
