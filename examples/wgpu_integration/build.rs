//! Composes `src/shader.wesl` and the `polylight::...` modules it imports into one WGSL file in
//! `OUT_DIR`, which `src/lib.rs` includes: shader errors show at build time, and the program
//! itself needs no WESL compiler.

fn main() {
    println!("cargo::rerun-if-changed=src/shader.wesl");
    let wgsl = polylight_wgsl::compiler("src").compile(&"package::shader".parse().expect("module path"));
    let wgsl = wgsl.unwrap_or_else(|e| panic!("composing src/shader.wesl: {e}")).to_string();
    std::fs::write(std::path::Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("shader.wgsl"), wgsl)
        .expect("writing shader.wgsl");
}
