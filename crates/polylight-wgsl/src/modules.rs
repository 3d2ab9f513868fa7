//! The WGSL modules' sources, one constant each, and (feature `wesl`) the WESL package that
//! serves them to a composer under the name `polylight`.
//!
//! Every module is plain WGSL plus WESL `import` lines naming what it uses from its siblings
//! (`import package::table::apply_m_inv;`). None declares a binding: textures, samplers and
//! light buffers are the caller's, passed in as arguments or read by the caller's own loops.
//! Module-level names are unique across the package, so the modules also compose without
//! mangling.

/// `table`: `LtcEntry`, `ltc_lookup` (polylight::LtcTable::lookup's uv mapping on the caller's
/// texture and sampler), `apply_m_inv` and `ltc_matrix` (M^-1 as a `mat3x3`).
pub const TABLE: &str = include_str!("../shaders/table.wesl");
/// `frame`: the local shading frame (`shading_frame`, `any_orthonormal`, `frame_to_local`).
pub const FRAME: &str = include_str!("../shaders/frame.wesl");
/// `polygon`: the `Light` storage format, `light_setup` (the one set-up of a polygon light at
/// a shading point), horizon crossings, the edge integrals (`edge_vector_fast_from`,
/// `edge_z_from`), the convex clipper (`convex_clip_start`, `convex_clip_edge`,
/// `convex_clip_finish`) and `convex_integrals`, a whole convex `Light`'s diffuse and specular.
pub const POLYGON: &str = include_str!("../shaders/polygon.wesl");
/// `per_light`: per-light Fresnel and lobe (`per_light_lobe`, `light_specular`) behind the
/// `SHADE_PER_LIGHT_FRESNEL` and `SHADE_PER_LIGHT_LOBE` overrides.
pub const PER_LIGHT: &str = include_str!("../shaders/per_light.wesl");
/// `horizon`: the horizon-clipped spherical cap (`clipped_cap_form_factor`, the one WGSL copy),
/// `sphere_form_factor` and the accurate edge integral `edge_vector_from`.
pub const HORIZON: &str = include_str!("../shaders/horizon.wesl");
/// `line`: the LTC line integral (`line_integral`).
pub const LINE: &str = include_str!("../shaders/line.wesl");
/// `ellipse`: ellipse, disk and sphere lights (`ellipse_integrate`, `disk_integrate`,
/// `sphere_integrate`, `sphere_diffuse`).
pub const ELLIPSE: &str = include_str!("../shaders/ellipse.wesl");
/// `shapes`: the `ShapeLight` storage format, the per-kind entries `tube_light_integrals`,
/// `ellipse_light_integrals` and `sphere_light_integrals` (world space in, diffuse and specular
/// out), tubes (`tube_integrate`), `shape_clamp` and the `shape_integrate` dispatch.
pub const SHAPES: &str = include_str!("../shaders/shapes.wesl");
/// `float`: `not_finite`, Inf or NaN by the exponent bits.
pub const FLOAT: &str = include_str!("../shaders/float.wesl");
/// `sphere_approximation`: polygon lights by the clipless horizon
/// (`sphere_approximation_integrals` and its edge-by-edge form).
pub const SPHERE_APPROXIMATION: &str = include_str!("../shaders/sphere_approximation.wesl");
/// `texture`: the fetch of textured quads (`tex_fetch`, `tex_inverse_bilinear`).
pub const TEXTURE: &str = include_str!("../shaders/texture.wesl");

/// Every module as `(name, source)`, the names as a composer imports them
/// (`polylight::<name>`).
pub const MODULES: [(&str, &str); 11] = [
    ("table", TABLE),
    ("frame", FRAME),
    ("polygon", POLYGON),
    ("per_light", PER_LIGHT),
    ("horizon", HORIZON),
    ("line", LINE),
    ("ellipse", ELLIPSE),
    ("shapes", SHAPES),
    ("float", FLOAT),
    ("sphere_approximation", SPHERE_APPROXIMATION),
    ("texture", TEXTURE),
];

#[cfg(feature = "wesl")]
mod package {
    use wesl::{CodegenModule, CodegenPkg};

    macro_rules! module {
        ($name:ident, $file:literal) => {
            static $name: CodegenModule = CodegenModule {
                name: $file,
                source: include_str!(concat!("../shaders/", $file, ".wesl")),
                submodules: &[],
            };
        };
    }
    module!(TABLE, "table");
    module!(FRAME, "frame");
    module!(POLYGON, "polygon");
    module!(PER_LIGHT, "per_light");
    module!(HORIZON, "horizon");
    module!(LINE, "line");
    module!(ELLIPSE, "ellipse");
    module!(SHAPES, "shapes");
    module!(FLOAT, "float");
    module!(SPHERE_APPROXIMATION, "sphere_approximation");
    module!(TEXTURE, "texture");

    static ROOT: CodegenModule = CodegenModule {
        name: "polylight",
        source: "",
        submodules: &[
            &TABLE,
            &FRAME,
            &POLYGON,
            &PER_LIGHT,
            &HORIZON,
            &LINE,
            &ELLIPSE,
            &SHAPES,
            &FLOAT,
            &SPHERE_APPROXIMATION,
            &TEXTURE,
        ],
    };

    /// The modules as the WESL package `polylight`: add it to a `wesl::Wesl` compiler
    /// (`add_package(&PACKAGE)`) and import from it (`import polylight::polygon::light_setup;`).
    pub static PACKAGE: CodegenPkg = CodegenPkg { crate_name: "polylight_wgsl", root: &ROOT, dependencies: &[] };
}

#[cfg(feature = "wesl")]
pub use package::PACKAGE;
