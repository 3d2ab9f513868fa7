//! Shared by the GPU tests: open the renderer or skip.

use polylight_gpu::{GpuError, GpuRenderer};

/// The renderer, or `None` (with a message) when there is no adapter, unless
/// `POLYLIGHT_REQUIRE_GPU=1`, which turns the skip into a failure. Any other error fails.
pub fn renderer(test: &str) -> Option<GpuRenderer> {
    match GpuRenderer::new() {
        Ok(r) => Some(r),
        Err(GpuError::NoAdapter(why)) => {
            assert!(
                std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"),
                "{test}: POLYLIGHT_REQUIRE_GPU=1 but there is no GPU adapter ({why})"
            );
            eprintln!("{test}: skipped, no GPU adapter ({why})");
            None
        }
        Err(e) => panic!("{test}: {e}"),
    }
}
