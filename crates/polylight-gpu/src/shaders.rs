//! The WGSL sources, composed at build time (`build.rs`, the `wesl` compiler) from this
//! crate's `shaders/` (the passes' entry points, bindings, the analytic ray cast and the light
//! loops) and polylight-wgsl's modules (the shading math, imported by name:
//! `import polylight::polygon::light_setup;`). Composed without mangling or stripping, so each
//! result keeps every module-level name of its sources; each is one complete module, validated
//! by naga in the tests.

/// Pass 1: rasterised mesh triangles, the G-buffer (drawn only for scenes with meshes).
pub const VISIBILITY_WGSL: &str = include_str!(concat!(env!("OUT_DIR"), "/visibility.wgsl"));

/// The shape-light math without any binding: polylight-wgsl's `horizon` (the clipped-cap
/// closed form and the sphere approximation), `line`, `ellipse` (disks and spheres too) and
/// `shapes` (tubes and the `shape_integrate` dispatch). Part of [`SHADE_WGSL`]; a test kernel
/// can append its own entry point to it.
pub const SHAPE_FUNCTIONS_WGSL: &str = include_str!(concat!(env!("OUT_DIR"), "/shape_functions.wgsl"));

/// Pass 2: the analytic ray cast and LTC shading of every pixel.
pub const SHADE_WGSL: &str = include_str!(concat!(env!("OUT_DIR"), "/shade.wgsl"));

/// The shade pass's pipeline-overridable switches, each `bool` (true by default): false compiles
/// a block out of the pipeline (`renderer::ShadeVariant`). In order: analytic planes, boxes and
/// spheres (hit.wesl); the mesh G-buffer read; convex and other polygon lights by exact
/// clipping; polygon lights by the sphere approximation; tube, ellipse (and disk) and sphere
/// lights (shape_lights.wesl); textured quads (texture.wesl).
pub const SHADE_OVERRIDES: [&str; 11] = [
    "SHADE_PLANES",
    "SHADE_BOXES",
    "SHADE_SPHERES",
    "SHADE_MESHES",
    "SHADE_CONVEX_LIGHTS",
    "SHADE_GENERAL_LIGHTS",
    "SHADE_SPHERE_APPROXIMATION",
    "SHADE_TUBE_LIGHTS",
    "SHADE_ELLIPSE_LIGHTS",
    "SHADE_SPHERE_LIGHTS",
    "SHADE_TEXTURED_LIGHTS",
];
