//! # polylight-gpu: the wgpu/WGSL renderer
//!
//! A headless renderer of polylight scenes on any wgpu adapter (Vulkan, Metal, DX12, GL; on a
//! machine without a GPU, Mesa's llvmpipe/lavapipe): [`GpuRenderer::new`] opens the adapter,
//! [`GpuRenderer::render`] returns the same linear HDR [`polylight_scene::HdrImage`] as
//! `polylight_render::render_cpu` (row-major from the top-left pixel, pixel-centre pinhole
//! rays), computed with the same math as `polylight_render::shade_point` in f32.
//!
//! ## Example
//!
//! Render the built-in scene headless and write a PNG (`no_run`: it needs an adapter; on a
//! machine without one, [`GpuRenderer::new`] returns [`GpuError::NoAdapter`]):
//!
//! ```no_run
//! use polylight_gpu::GpuRenderer;
//! use polylight_scene::{Scene, write_image};
//!
//! let renderer = GpuRenderer::new()?;
//! println!("adapter: {}", renderer.adapter_name());
//! let scene = Scene::default_scene();
//! let image = renderer.render(&scene, 640, 360)?; // linear HDR, as render_cpu's
//! write_image("default.png".as_ref(), &image, scene.camera.exposure_ev)?; // or .exr
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## WGSL sources
//!
//! The shading math (table lookup, polygon clipping and edge integrals, per-light specular,
//! shape lights, textured quads' fetch, the sphere approximation) is `polylight-wgsl`'s WGSL
//! modules, the same ones other renderers import; this crate's `shaders/` hold the entry
//! points, bindings, the analytic ray cast and the light loops over its buffers, and import
//! those modules by WESL `import` lines. `build.rs` composes both passes into plain WGSL
//! ([`shaders`]).
//!
//! ## Two passes
//!
//! 1. **Mesh visibility** (`shaders/visibility.wesl`), only for scenes with meshes: the mesh
//!    triangles are rasterised with the interpolated normal (two-sided like the CPU's) and
//!    `frag_depth = 1 / (1 + t)` (depth compare Greater) into a G-buffer of world normal and
//!    ray distance `t` (Rgba32Float) and object index + 1 (R32Uint, 0 = nothing).
//! 2. **Shading** (`shaders/hit.wesl` + `shaders/shade.wesl`): a full-screen triangle; each
//!    pixel recomputes its ray exactly as `CameraRays` does and intersects every analytic
//!    primitive (plane square, box, sphere) in its local space (eye transformed on the host in
//!    f64), keeping the nearest hit, the mesh G-buffer's included, so silhouettes and normals
//!    are those of the CPU's `intersect.rs`. The object loop is the same for every pixel, so
//!    each object costs one test of its own shape; there are no proxies to rasterise and no
//!    G-buffer for them. At the hit it rebuilds the frame
//!    `T1 = normalize(V - N (N.V))`, `T2 = N x T1`, looks the LTC table up with
//!    `LtcTable::lookup`'s uv mapping, and for every light clips the polygon to the horizon,
//!    transforms it by `M^-1`, clips again and sums the edge integrals with the rational
//!    `theta_over_sin_fast` (diffuse: the horizon-clipped contour with `M = I`). Convex lights
//!    (the host tests each, [`gpu_types::is_convex`]) take a branch-free path of `2 N + 3` edge
//!    integrals whether or not a clip cuts; other lights the general one (star terms).
//!    Specular is `I (f0 norm + (1 - f0) fresnel)` per channel, or per light (below). Textured quads
//!    (`shaders/texture.wesl`, [`light_texture`]) take the convex path with vector sums: the
//!    integral is its z, the sum itself the lobe's average direction, whose hit on the light's
//!    plane (inverse bilinear) and blur pick the prefiltered texel (Heitz et al. 2016, section
//!    5.2), exactly as `polylight::texture::shade_textured`. Output: Rgba32Float, rgb the
//!    radiance, alpha the object index + 1, negated where the radiance was not finite (then
//!    written as 0 and counted in [`GpuRender::non_finite_pixels`]). Every pixel is written.
//!
//! **Shape lights** (polylight-wgsl's `line`, `ellipse`, `horizon` and `shapes` modules; `shaders/shape_lights.wesl`): tubes, disks,
//! ellipses and spheres (`Scene::shape_lights`) in their own buffer, sorted by kind (one loop
//! per kind, no branch on the kind inside: llvmpipe runs both sides of a branch in a loop, so
//! a dispatch on the kind would make every shape light cost all kinds; `examples/pass_timing.rs`
//! times each kind, figures in `docs/performance.md`), moved to each shading point's frame and
//! integrated as `polylight::shape::Shape::integrate` does (Heitz and Hill 2017: the line
//! integral times the diameter plus end disks; the transformed ellipse's vector form factor
//! through the horizon-clipped sphere; a sphere as its facing disk), in f32 with
//! accurate `atan`/`acos` polynomials and a trigonometry-free Jacobi rotation where WGSL's
//! intrinsics lost precision (`tests/shape_functions.rs` bounds the error against the f64 core).
//! The horizon-clipped sphere integral is the closed form, not the 64x64 `SphereTable`: it is
//! exact where the table interpolates, and no slower on llvmpipe (`examples/pass_timing.rs`;
//! figures in `docs/performance.md` and `docs/accuracy.md`).
//!
//! **Horizon** ([`GpuRenderer::set_shading`], [`GpuFrame::set_horizon`]): polygon lights are
//! clipped exactly (`polylight::Horizon::Clip`, the default) or shaded by the sphere
//! approximation (`Horizon::SphereApproximation`, `shaders/sphere_approximation.wesl`: the
//! unclipped transformed polygon's vector form factor through the same closed form), a uniform
//! flag, so switching needs no new pipeline.
//!
//! **Specular** ([`GpuRenderer::set_shading`], [`GpuFrame::set_specular`]): the table's split
//! (`polylight::SpecularMode::TABLE`, the default) or per light (polylight-wgsl's `per_light` module,
//! `polylight::per_light` in f32): the clipped paths sum the specular contour as a vector form
//! factor `F` (its z is the integral), and `L = M F` gives each light's Schlick weight and the
//! GGX lobe's ratio to the LTC there, blended by the light's share of the lobe. Pipeline
//! overrides (`SHADE_PER_LIGHT_FRESNEL`, `SHADE_PER_LIGHT_LOBE`) compile it in; in the table
//! mode the sums' x and y are dead code, which the driver's compiler drops, so the table mode
//! computes every result by the same operations as without the overrides. Shape lights and
//! textured quads keep the table's specular (as the CPU's `shade_point` does), and so does the sphere
//! approximation, which has no per-light form (the CLI refuses the combination).
//! `tests/parity.rs` checks every scene, and a non-convex light, against the f64
//! `render_cpu_f64` with the clipped path's tolerances.
//!
//! A [`GpuFrame`] ([`GpuRenderer::prepare`]) keeps a scene's buffers and targets:
//! [`GpuFrame::update`] moves the camera and lights by buffer writes, and
//! [`GpuFrame::radiance_view`] lets a window present the image without a readback
//! ([`GpuRenderer::from_device`] shares the window's device).
//!
//! f32 needs two care points the f64 code does not: polygon vertices are stored as offsets from
//! their centroid and edges are summed from differences of those offsets, so a small light far
//! away keeps its shape; and `sin^2` for the edge integral comes from `|a x b|^2`, not
//! `1 - cos^2`, which cancels for nearly opposite vertices.
//!
//! ## Binding layout (group 0)
//!
//! | binding | pass | resource |
//! |---|---|---|
//! | 0 | both | uniform `Frame` ([`gpu_types::FrameUniform`]): eye, camera basis, size, light and object counts |
//! | 1 | both | storage `array<Object>` ([`gpu_types::ObjectData`]) |
//! | 2 | shade | storage `array<Material>` ([`gpu_types::MaterialData`]) |
//! | 3 | shade | storage `array<Light>` ([`gpu_types::LightData`], up to 16 vertices each, any count) |
//! | 4 | shade | `texture_2d_array<f32>`: the LTC table, layer 0 `M^-1 (x, y, z, w)`, layer 1 `(norm, fresnel)` |
//! | 5 | shade | linear clamp-to-edge sampler |
//! | 6 | shade | mesh G-buffer normal + t (`texture_2d<f32>`, unfilterable; 1x1 and unread without meshes) |
//! | 7 | shade | mesh G-buffer object index + 1 (`texture_2d<u32>`) |
//! | 8 | shade | storage `array<ShapeLight>` ([`gpu_types::ShapeLightData`]: tubes, disks, ellipses, spheres) |
//! | 12 | shade | storage `TexturedLights` ([`light_texture::TexturedHeader`] + [`light_texture::TexturedLightData`]s): textured quads |
//! | 13 | shade | storage `array<vec4<f32>>`: every level of every light texture, border included ([`light_texture`]) |
//!
//! Vertex buffer of the visibility pass: [`gpu_types::Vertex`] (position, object, normal,
//! face normal), mesh triangles only. Every host struct's size and offsets are tested against naga's layout of
//! the WGSL (`tests/layout.rs`), and both modules are validated and translated to SPIR-V by naga.
//!
//! ## Fallbacks
//!
//! - **Backends**: `WGPU_BACKEND` (e.g. `vulkan`, `gl`) picks them; unset, all are tried.
//!   No adapter gives [`GpuError::NoAdapter`] (the CLI then renders on the CPU).
//! - **Table format** ([`TableFormat`]): Rgba32Float with linear filtering when the adapter has
//!   `FLOAT32_FILTERABLE` (llvmpipe/Vulkan does), else Rgba16Float (`half`), which rounds each
//!   entry by up to 2^-11; [`GpuRenderer::table_format`] says which one is in use.
//! - The G-buffer and output need Rgba32Float and R32Uint render targets (all of Vulkan, Metal,
//!   DX12 have them); an adapter without gives [`GpuError::Unsupported`].

mod error;
mod frame;
pub mod gpu_types;
pub mod light_texture;
mod renderer;
pub mod shaders;
pub mod table;

pub use error::GpuError;
pub use frame::{GpuFrame, GpuRender, Pass};
pub use renderer::GpuRenderer;
pub use table::TableFormat;
