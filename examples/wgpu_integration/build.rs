//! Composes `src/shader.wesl` with the `polylight::...` modules it imports into one WGSL file,
//! `OUT_DIR/shader.wgsl`, which `src/lib.rs` includes: no WESL compiler at run time.

fn main() {
    println!("cargo::rerun-if-changed=src/shader.wesl");
    let wgsl =
        polylight_wgsl::compiler("src").compile(&"package::shader".parse().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap()).join("shader.wgsl"), wgsl.to_string())
        .unwrap();
}
