//! The example stays small (issue 19: under 250 lines of Rust plus WGSL, its build script included).

#[test]
fn the_example_is_under_250_lines() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = ["build.rs", "src/lib.rs", "src/main.rs", "src/shader.wesl"];
    let lines: usize = files.iter().map(|f| std::fs::read_to_string(dir.join(f)).expect(f).lines().count()).sum();
    assert!(lines < 250, "the example has {lines} lines of Rust plus WGSL");
    let sources = std::fs::read_dir(dir.join("src")).unwrap().count();
    assert_eq!(sources, 3, "a new file in src/ must be counted here too");
}
