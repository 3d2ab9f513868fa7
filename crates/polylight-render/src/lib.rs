//! # polylight-render: scenes and the CPU renderer
//!
//! - Scenes ([`scene`]): the scene files of polylight's renderers, from [`polylight_scene`]
//!   (whose documentation describes the format), re-exported here at their former paths.
//! - The CPU renderer ([`render_cpu`], [`cpu`]): pinhole primary rays ([`camera_ray`]) cast
//!   against the analytic primitives and glTF meshes ([`intersect`], a BVH for the meshes),
//!   every light shaded at the hit point by LTC (specular + diffuse, no shadows), rows in
//!   parallel; output linear HDR ([`HdrImage`]). [`render_cpu_reusing`] keeps the primary
//!   visibility in a [`VisibilityCache`] and reshades it while only lights and materials change.
//! - The Monte Carlo reference renderer ([`reference_render`]), its lighting math from
//!   `polylight-reference`.
//! - Images and image files ([`HdrImage`], [`image_in`], [`image_out`], [`tonemap_table`]):
//!   from [`polylight_scene`], re-exported here at their former paths.
//!
//! ## Example
//!
//! Cast the centre pixel's ray into the built-in scene and shade the hit with LTC:
//!
//! ```
//! use polylight::ShadingOptions;
//! use polylight_render::{CameraRays, Scene, SceneGeometry, shade_point};
//!
//! let scene = Scene::default_scene(); // or Scene::load("scene.toml")?
//! let rays = CameraRays::new(&scene.camera, 320, 180);
//! let hit = SceneGeometry::new(&scene).intersect(&rays.ray(160, 90)).expect("the view hits the floor");
//! let radiance = shade_point(&scene, &ShadingOptions::default(), &hit, rays.origin()); // linear RGB
//! assert!(radiance.is_finite() && radiance.max_element() > 0.0);
//! let err = Scene::parse("[camera]\nposition = [0, 1]\n", "bad.toml").unwrap_err();
//! assert!(err.to_string().starts_with("bad.toml:2: camera.position: ")); // file, line, field
//! ```

pub mod camera_ray;
pub mod cpu;
pub mod intersect;
pub mod reference_render;
pub mod simd;
#[cfg(test)]
mod test_scenes;
pub mod visibility_cache;

pub use polylight_scene::{hdr_image, image_in, image_out, scene, tonemap, tonemap_table};

pub use camera_ray::{CameraRays, Ray};
pub use cpu::{CpuRender, render_cpu, render_cpu_f64, render_cpu_reusing, shade_point};
pub use intersect::{Hit, SceneGeometry};
pub use polylight_scene::{
    Camera, Light, LightShape, LightTexture, Material, Object, ObjectShape, Scene, SceneError, ShapeLight, Transform,
    TriangleMesh,
};
pub use polylight_scene::{HdrImage, ImageFormat, ImageOutError, write_image};
pub use reference_render::{
    ReferenceRender, ReferenceRenderError, ReferenceRenderer, ReferenceSettings, render_reference, write_reference_exr,
};
pub use visibility_cache::VisibilityCache;
