//! The WGSL sources. `common.wgsl` (frame uniform, objects, camera ray) is prepended to each
//! pass, and `hit.wgsl` (the analytic ray hits) to the shading pass, since WGSL has no
//! includes; each result is one complete module, validated by naga in the tests.

/// Pass 1: rasterised mesh triangles, the G-buffer (drawn only for scenes with meshes).
pub const VISIBILITY_WGSL: &str =
    concat!(include_str!("../shaders/common.wgsl"), include_str!("../shaders/visibility.wgsl"));

/// The shape-light math without any binding: `horizon.wgsl` (the clipped-cap closed form and
/// the sphere approximation), `line.wgsl`, `ellipse.wgsl` (disks and spheres too) and
/// `shapes.wgsl` (tubes and the `shape_integrate` dispatch). Part of [`SHADE_WGSL`]; a test
/// kernel can prepend it to its own entry point.
pub const SHAPE_FUNCTIONS_WGSL: &str = concat!(
    include_str!("../shaders/horizon.wgsl"),
    include_str!("../shaders/line.wgsl"),
    include_str!("../shaders/ellipse.wgsl"),
    include_str!("../shaders/shapes.wgsl")
);

/// Pass 2: the analytic ray cast and LTC shading of every pixel.
pub const SHADE_WGSL: &str = concat!(
    include_str!("../shaders/common.wgsl"),
    include_str!("../shaders/hit.wgsl"),
    include_str!("../shaders/shade.wgsl"),
    include_str!("../shaders/per_light.wgsl"),
    include_str!("../shaders/horizon.wgsl"),
    include_str!("../shaders/line.wgsl"),
    include_str!("../shaders/ellipse.wgsl"),
    include_str!("../shaders/shapes.wgsl"),
    include_str!("../shaders/shape_lights.wgsl"),
    include_str!("../shaders/sphere_approximation.wgsl"),
    include_str!("../shaders/texture.wgsl")
);

/// The shade pass's pipeline-overridable switches, each `bool` (true by default): false compiles
/// a block out of the pipeline (`renderer::ShadeVariant`). In order: analytic planes, boxes and
/// spheres (hit.wgsl); the mesh G-buffer read; convex and other polygon lights by exact
/// clipping; polygon lights by the sphere approximation; tube, ellipse (and disk) and sphere
/// lights (shape_lights.wgsl); textured quads (texture.wgsl).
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
