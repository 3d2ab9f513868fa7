//! The WGSL sources. `common.wgsl` (frame uniform, objects, camera ray) is prepended to each
//! pass, since WGSL has no includes; each result is one complete module, validated by naga in
//! the tests.

/// Pass 1: rasterised proxies, analytic hits, the G-buffer.
pub const VISIBILITY_WGSL: &str =
    concat!(include_str!("../shaders/common.wgsl"), include_str!("../shaders/visibility.wgsl"));

/// Pass 2: LTC shading of every pixel.
pub const SHADE_WGSL: &str = concat!(include_str!("../shaders/common.wgsl"), include_str!("../shaders/shade.wgsl"));
