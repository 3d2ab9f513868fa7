//! # polylight-scene: the scene model and image I/O of polylight's renderers
//!
//! - Scenes ([`scene`]): the scene files of polylight's renderers, described below, loaded into
//!   a [`Scene`] (camera, materials, objects, glTF meshes, polygon, textured and shape lights).
//! - Images ([`HdrImage`]): the renderers' output, linear HDR RGB.
//! - Image files ([`image_out`]): EXR (linear f32) or PNG (exposure, ACES fitted tonemap,
//!   sRGB, [`tonemap`]), by extension; the PNG bytes from a per-exposure table ([`tonemap_table`]).
//! - Reading images ([`image_in`]): PNG (sRGB) or EXR (linear, optional variance) into linear
//!   RGB, for light textures and `polylight compare`.
//! - Comparing images ([`compare`]): the per-pixel relative error and its statistics, the one
//!   metric of `polylight compare` and the viewer's difference mode.
//!
//! ## Example
//!
//! ```
//! use polylight_scene::Scene;
//!
//! let scene = Scene::default_scene(); // or Scene::load("scene.toml")?
//! assert_eq!(scene.lights.len(), 4);
//! let err = Scene::parse("[camera]\nposition = [0, 1]\n", "bad.toml").unwrap_err();
//! assert!(err.to_string().starts_with("bad.toml:2: camera.position: ")); // file, line, field
//! ```
//!
//! The CPU renderer (`polylight-render`) and the GPU renderer (`polylight-gpu`) both read scenes
//! from here, so that neither pulls in the other.
//!
//! ## Scenes
//!
//! A TOML format with a camera, glTF-style materials, built-in primitives and polygonal area
//! lights, loaded by [`Scene::load`] and validated so that every error names the file, line and field, e.g.
//! `scenes/foo.toml:12: light[2].vertices: needs at least 3 vertices, got 2`.
//!
//! ### The format
//!
//! World space is right-handed, y up, in metres. Unknown keys are errors; TOML's `nan` and
//! `inf` are rejected wherever a number is read.
//!
//! - `[camera]`: `position`, `look_at` (`[x, y, z]`), `up` (default `[0, 1, 0]`),
//!   `fov_y_deg` (vertical field of view in degrees, in (0, 180)), `exposure_ev` (stops,
//!   default 0: radiance is multiplied by `2^exposure_ev` before tonemapping).
//! - `[[material]]`: `name`, `base_color` (linear `[r, g, b]` in [0, 1]), `roughness`
//!   (perceptual, [0, 1]; `alpha = roughness^2`), `metallic` ([0, 1], default 0). As in
//!   glTF: diffuse colour `base_color * (1 - metallic)`, `f0 = mix(0.04, base_color, metallic)`.
//! - `[[object]]`: `shape = "plane" | "box" | "sphere"`, `material = "name"`, and a
//!   transform: `translation` (default 0), `rotation_deg` (Euler angles in degrees, applied
//!   about the fixed x, then y, then z axes: `R = Rz Ry Rx`; default 0), `scale` (per axis,
//!   non-zero, default 1); `world = translation + R (scale * local)`. The primitives are the
//!   square `|x|, |z| <= 1` at `y = 0` with normal +y, the cube `[-1, 1]^3` and the unit
//!   sphere, so `scale` gives half-extents or radii.
//! - `[[object]] shape = "gltf"`: the triangle meshes of a glTF 2.0 file, `path = "file.gltf"`
//!   (embedded or external buffers) or `.glb`, relative to the scene file ([`Scene::load`]; the
//!   current directory for [`Scene::parse`], a given one for [`Scene::parse_in`]). Every mesh
//!   of the file's default scene (else scene 0) is read with its node transforms applied; the
//!   object's transform keys apply on top. Only triangle primitives (mode 4) with float
//!   `POSITION`s are accepted; `NORMAL`s are used when present, else generated (area-weighted
//!   face normals per vertex). Meshes are two-sided surfaces. Each primitive becomes one entry
//!   of [`Scene::objects`] ([`ObjectShape::Mesh`] indexing [`Scene::meshes`]) with, by default, its
//!   glTF material's `baseColorFactor` (rgb), `roughnessFactor` and `metallicFactor` added to
//!   the materials as `"path#material name"` (glTF's default material for primitives without
//!   one: `path#default`); `material = "name"` instead gives every primitive that scene
//!   material. **Textures are ignored** (as are vertex colours, skins, morph targets and
//!   animations). `emissive_lights = true` turns the triangles of every glTF material with
//!   a non-zero `emissiveFactor` (also under a `material` override) into one-sided lights,
//!   listed after the `[[light]]`s: radiance `color * intensity` = `emissiveFactor *
//!   emissiveStrength` (`KHR_materials_emissive_strength`, default 1),
//!   emitting from the counter-clockwise front (glTF's convention, kept under mirroring
//!   transforms); coplanar triangles sharing edges merge into one polygon where the union is
//!   a simple polygon of at most 16 corners, else each triangle is its own light. Sparse
//!   accessors are not supported. Errors name the `path` key, e.g. `scenes/x.toml:7:
//!   object[2].path: cannot read glTF `foo.gltf`: ...`.
//! - `[[light]]`: either `vertices = [[x, y, z], ...]` (world space, 3 to 16, planar and
//!   simple, convex or not) or `shape = "rectangle" | "triangle" | "polygon"` (with
//!   `sides = 3..16` for `polygon`) plus the object transform keys. Shapes lie in their local
//!   xy-plane and emit toward local +z before the transform: the rectangle is `|x|, |y| <= 1`,
//!   the triangle and polygons are regular and inscribed in the unit circle, first vertex at
//!   +y. `color` (linear, >= 0, default `[1, 1, 1]`), `intensity` (>= 0), `two_sided`
//!   (default false). **Units:** the light emits uniform radiance `color * intensity`, in
//!   W/(sr m^2) per unit colour ([`Light::radiance`]). A one-sided light emits toward its
//!   right-hand-rule (Newell) normal: world `vertices` are listed counter-clockwise as seen from
//!   the lit side (polylight's convention); shape lights get that winding automatically, also
//!   under a mirroring scale.
//! - `[[light]]` shape lights (`polylight::shape`, [`Scene::shape_lights`]), in world space with
//!   `polylight eval`'s field names: `shape = "tube"` with `p0`, `p1` (the axis' endpoints),
//!   `radius`, `caps` (default false; an open tube's inner wall emits too; LTC shades an open
//!   end like a cap, since the inner wall seen through it emits like the end disk, so `caps`
//!   changes the reference renderer's geometry but not LTC renders); `shape = "disk"` with
//!   `center`, `normal` (a one-sided disk emits toward it), `radius`, `two_sided`;
//!   `shape = "ellipse"` with `center`, `axis_u`, `axis_v` (semi-axis vectors, not parallel; a
//!   one-sided ellipse emits toward `axis_u x axis_v`), `two_sided`; `shape = "sphere"` with
//!   `center`, `radius`. Plus `color` and `intensity`. The polygon keys (`vertices`, `sides`,
//!   `translation`, `rotation_deg`, `scale`) and `texture` are errors on them.
//! - Textured quads: a polygon light of 4 vertices (`vertices` or `shape = "rectangle"`), convex,
//!   may have `texture = "FILE"` (relative to the scene file's folder, like glTF paths): a PNG
//!   (sRGB-encoded, decoded to linear), an EXR (linear) or a `.pltex` file of `polylight
//!   prefilter`. Texture coordinate `(0, 0)` is at vertex 0, `(1, 0)` at vertex 1, `(1, 1)` at
//!   vertex 2, `(0, 1)` at vertex 3 (after the winding fix of a mirroring scale), `v = 0` the
//!   image's top row; the light emits `color * intensity * texel` ([`Light::texture`]). Seen
//!   from the lit side of a one-sided quad, `u` along edge 0-1 to the right, counter-clockwise
//!   winding makes `v` run upward: the image appears flipped vertically (store it flipped).
//!
//! ```toml
//! [camera]
//! position = [0, 2, 6]
//! look_at = [0, 0.5, 0]
//! fov_y_deg = 40
//!
//! [[material]]
//! name = "floor"
//! base_color = [0.5, 0.5, 0.5]
//! roughness = 0.3
//!
//! [[object]]
//! shape = "plane"
//! scale = [10, 1, 10]
//! material = "floor"
//!
//! [[light]]   # a 1 m x 0.5 m panel 2 m up, facing down
//! shape = "rectangle"
//! translation = [0, 2, 0]
//! rotation_deg = [90, 0, 0]
//! scale = [0.5, 0.25, 1]
//! intensity = 10
//!
//! [[light]]   # a triangle in world space, lit side facing +z
//! vertices = [[-1, 0.5, -2], [1, 0.5, -2], [0, 1.5, -2]]
//! color = [1, 0.8, 0.6]
//! intensity = 4
//! two_sided = true
//! ```
//!
//! The built-in [`Scene::default_scene`] and the files in the repository's `scenes/` folder
//! (grazing, tiny, huge and many lights; glTF meshes and an emissive glTF panel in `mesh.toml`; every
//! light shape and a textured quad in `shapes.toml`)
//! are examples; a test parses every one.

pub mod compare;
pub mod hdr_image;
pub mod image_in;
pub mod image_out;
pub mod scene;
pub mod tonemap;
pub mod tonemap_table;

pub use hdr_image::HdrImage;
pub use image_out::{ImageFormat, ImageOutError, write_image};
pub use scene::{
    Camera, Light, LightShape, LightTexture, MAX_COORDINATE, MAX_RADIANCE, MAX_SCENE_BYTES, Material, Object,
    ObjectShape, Scene, SceneError, ShapeLight, Transform, TriangleMesh,
};
