//! # polylight-wgsl: LTC area-light shading as WGSL modules for other renderers
//!
//! The WGSL of polylight's GPU renderer (`polylight-gpu`), split into modules with explicit
//! WESL imports and no bindings of their own, so that another renderer's shader can import
//! them: LTC table lookup with its uv mapping, horizon clipping and the contour integrals of
//! polygon lights (Heitz, Dupuy, Hill and Neubelt, "Real-Time Polygonal-Light Shading with
//! Linearly Transformed Cosines", SIGGRAPH 2016), per-light Fresnel and lobe, the clipped
//! spherical cap, tube, disk, ellipse and sphere lights (Heitz and Hill, "Real-Time Line- and
//! Disk-Light Shading with Linearly Transformed Cosines", SIGGRAPH 2017 course) and the fetch
//! of textured quads. [`modules`] lists them. `polylight-gpu` composes its own shading pass
//! from exactly these modules.
//!
//! Composition is by [WESL](https://wesl-lang.dev) (the `wesl` crate, feature `wesl`): the
//! modules form the WESL package `polylight` ([`PACKAGE`]); a composer resolves a shader's
//! `import polylight::...` lines against it and writes one plain WGSL module, which any wgpu
//! (or other WebGPU implementation) takes as `ShaderSource::Wgsl`: the output is text, so the
//! composer's version is independent of the user's naga.
//!
//! The host side (feature `host`): the `#[repr(C)]` twins of the WGSL light structs
//! ([`LightData`], [`ShapeLightData`]) and the table texture ([`table::create_table_texture`],
//! [`table::layout_entries`]).
//!
//! ## Using the modules in your own shader: three additions
//!
//! 1. **Bindings.** The table texture and its sampler, made on your device by
//!    [`table::create_table_texture`], with [`table::layout_entries`] in your bind group
//!    layout; and your lights, e.g. storage buffers of [`LightData`] (polygons, here quads)
//!    and [`ShapeLightData`] (here tubes):
//!
//!    ```wgsl
//!    @group(0) @binding(0) var ltc_table: texture_2d_array<f32>;
//!    @group(0) @binding(1) var ltc_sampler: sampler;
//!    @group(0) @binding(2) var<storage, read> quads: array<Light>;
//!    @group(0) @binding(3) var<storage, read> tubes: array<ShapeLight>;
//!    ```
//!
//! 2. **Imports** at the top of the shader:
//!
//!    ```wgsl
//!    import polylight::table::{ltc_lookup, ltc_matrix};
//!    import polylight::frame::{frame_to_local, shading_frame};
//!    import polylight::polygon::{Light, convex_integrals};
//!    import polylight::shapes::{ShapeLight, tube_light_integrals};
//!    ```
//!
//! 3. **The calls**, in the local shading frame `(t1, t2, n)` of [`polylight`'s conventions]
//!    (`shading_frame`): look the table up once per pixel, then integrate each light: a
//!    polygon's diffuse form factor and LTC specular in one call, a shape's in another
//!    (`tube_`, `ellipse_` and `sphere_light_integrals`). Radiance is
//!    `L_e (diffuse_color E + (f0 norm + (1 - f0) fresnel) S)`:
//!
//!    ```wgsl
//!    let f = shading_frame(n, v); // n.v > 0
//!    let entry = ltc_lookup(ltc_table, ltc_sampler, roughness, f.cos_v);
//!    let albedo = f0 * entry.norm + (1.0 - f0) * entry.fresnel;
//!    let quad = convex_integrals(quads[0], p, f.t1, f.t2, n, entry.m_inv);
//!    var rgb = quads[0].radiance * (diffuse_color * quad.diffuse + albedo * quad.specular.z);
//!    let to_local = frame_to_local(f.t1, f.t2, n);
//!    let tube = tube_light_integrals(tubes[0], p, to_local, ltc_matrix(entry.m_inv));
//!    rgb += tubes[0].radiance * (diffuse_color * tube.diffuse + albedo * tube.specular);
//!    ```
//!
//!    Non-convex polygons take the renderer's general clipper, not yet a module (`polylight-gpu`'s
//!    `integrate_light`); `sphere_approximation_integrals` shades any polygon by the clipless
//!    horizon.
//!
//! and compose it, e.g. in a build script with the shader files in `shaders/`:
//!
//! ```no_run
//! # #[cfg(feature = "wesl")] {
//! let wgsl = polylight_wgsl::compiler("shaders").compile(&"package::main".parse().unwrap()).unwrap().to_string();
//! # let _ = wgsl; }
//! ```
//!
//! Module-level names are unique across the package (most carry their module's prefix:
//! `ltc_`, `horizon_`, `line_`, `ellipse_`, `shape_`, `tex_`, `per_light_`), so it also
//! composes without mangling, as `polylight-gpu` composes it to keep the names its pipeline
//! overrides and tests use. With WESL's default mangler a user's own names cannot collide with
//! them; the per-light overrides (`SHADE_PER_LIGHT_FRESNEL`, `SHADE_PER_LIGHT_LOBE`, false: the
//! table's Fresnel and lobe) then carry the mangled names.
//!
//! [`polylight`'s conventions]: polylight

#[cfg(feature = "host")]
pub mod table;
#[cfg(feature = "host")]
mod types;

pub mod modules;

#[cfg(feature = "wesl")]
pub use modules::PACKAGE;
#[cfg(feature = "host")]
pub use types::{LightData, ShapeLightData, is_convex, shape_light_flags, shape_light_kind};

/// A WESL compiler for the shader files under `base` (`package::...` paths) with
/// [`PACKAGE`] added (`polylight::...` paths), WESL's default options otherwise.
#[cfg(feature = "wesl")]
#[must_use]
pub fn compiler(base: impl AsRef<std::path::Path>) -> wesl::Wesl<wesl::StandardResolver> {
    let mut compiler = wesl::Wesl::new(base);
    compiler.add_package(&PACKAGE);
    compiler
}
