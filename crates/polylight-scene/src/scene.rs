//! Scenes: loading and validating the TOML scene format (described in the [crate docs](crate)).

mod camera;
mod emissive;
mod error;
mod exact;
mod gltf_accessor;
mod gltf_import;
mod gltf_object;
mod light;
mod light_texture;
mod material;
mod mesh;
mod object;
mod raw;
mod shape_light;
mod source;
mod transform;

/// The largest scene file [`Scene::load`] reads, in bytes (a regular file only: a pipe or a
/// device is refused before reading).
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

/// The largest coordinate (and scale, angle or radius) a scene may hold, in absolute value: far
/// below where f32 renderers overflow (their squares reach 1e24 at most).
pub const MAX_COORDINATE: f64 = 1e12;
/// The largest radiance (colour x intensity, times the brightest texel of a textured light) a
/// light may have: its image, and the square in a reference's variance, stay finite in f32.
pub const MAX_RADIANCE: f64 = 1e15;

pub use camera::Camera;
pub use error::SceneError;
pub use light::{Light, LightShape};
pub use light_texture::LightTexture;
pub use material::Material;
pub use mesh::TriangleMesh;
pub use object::{Object, ObjectShape};
pub use shape_light::ShapeLight;
pub use transform::Transform;

use source::Source;
use std::collections::HashMap;
use std::path::Path;

/// The built-in default scene's text (`scenes/default.toml` at the repository root; the
/// crate keeps a byte-identical copy in its own folder so that the packaged crate builds).
pub const DEFAULT_SCENE_TOML: &str = include_str!("../scenes/default.toml");

/// A validated scene: every number finite, every light a valid polygon, every material
/// reference resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Materials, in file order, then those generated from glTF materials (named
    /// `path#material name`, see the [crate docs](crate)).
    pub materials: Vec<Material>,
    /// Objects, in file order; a glTF object gives one entry per triangle primitive.
    pub objects: Vec<Object>,
    /// Lights, in file order, then the lights of emissive glTF surfaces in object order.
    pub lights: Vec<Light>,
    /// Triangle meshes that [`ObjectShape::Mesh`] objects index, in local space.
    pub meshes: Vec<TriangleMesh>,
    /// Tube, disk, ellipse and sphere lights, in file order ([`Scene::lights`] holds the
    /// polygon lights, textured or not).
    pub shape_lights: Vec<ShapeLight>,
}

impl Scene {
    /// Reads and validates the scene file at `path`; errors name the path (as given), the line
    /// and the field (`(text)` for bytes that are not UTF-8). glTF `path`s and light `texture` files resolve relative to the scene file's
    /// folder.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let read_error = |source| SceneError::Read { path: path.to_owned(), source };
        let metadata = std::fs::metadata(path).map_err(read_error)?;
        if !metadata.is_file() || metadata.len() > MAX_SCENE_BYTES {
            let why = if metadata.is_file() {
                format!("{} bytes, more than the {MAX_SCENE_BYTES} a scene file may have", metadata.len())
            } else {
                "not a regular file".to_owned()
            };
            return Err(read_error(std::io::Error::new(std::io::ErrorKind::InvalidInput, why)));
        }
        let bytes = std::fs::read(path).map_err(read_error)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
            let column = valid.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
            SceneError::Invalid {
                file: path.display().to_string(),
                line,
                field: "(text)".into(),
                message: format!("not valid UTF-8 at byte {} (column {column})", valid.len()),
            }
        })?;
        Self::parse_in(&text, &path.display().to_string(), path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and validates scene text; `name` is the file name used in errors. glTF `path`s and
    /// light `texture` files resolve relative to the current directory (use [`Scene::parse_in`]
    /// to give a folder).
    pub fn parse(text: &str, name: &str) -> Result<Self, SceneError> {
        Self::parse_in(text, name, Path::new(""))
    }

    /// [`Scene::parse`] with glTF `path`s and light `texture` files resolved relative to
    /// `base_dir`.
    pub fn parse_in(text: &str, name: &str, base_dir: &Path) -> Result<Self, SceneError> {
        let src = Source { name, text };
        let raw: raw::RawScene = toml::from_str(text).map_err(|e| src.toml_error(&e))?;
        let camera = Camera::parse(&src, &raw.camera)?;
        let mut materials = Vec::with_capacity(raw.material.len());
        let mut by_name = HashMap::new();
        for (i, m) in raw.material.iter().enumerate() {
            let at = format!("material[{i}]");
            let material = Material::parse(&src, m.get_ref(), &at)?;
            if by_name.insert(m.get_ref().name.get_ref().clone(), i).is_some() {
                let name = &m.get_ref().name;
                return Err(src.error(
                    name.span(),
                    format!("{at}.name"),
                    format!("material `{}` is defined twice", name.get_ref()),
                ));
            }
            materials.push(material);
        }
        let mut objects = Vec::with_capacity(raw.object.len());
        let (mut meshes, mut emissive, mut generated) = (Vec::new(), Vec::new(), HashMap::new());
        for (i, o) in raw.object.iter().enumerate() {
            let at = format!("object[{i}]");
            let raw_object = o.get_ref();
            match Object::builtin_shape(*raw_object.shape.get_ref()) {
                Some(shape) => {
                    objects.push(Object::parse_primitive(&src, raw_object, shape, &at, o.span(), &by_name)?);
                }
                None => {
                    let first_light = emissive.len();
                    let parts = gltf_object::SceneParts {
                        materials: &mut materials,
                        by_name: &mut by_name,
                        generated: &mut generated,
                        meshes: &mut meshes,
                        lights: &mut emissive,
                    };
                    objects.extend(gltf_object::parse_gltf_object(&src, raw_object, &at, o.span(), base_dir, parts)?);
                    // Its emissive lights, with the object's transform (the import checked the
                    // file's own positions).
                    let points = emissive[first_light..].iter().flat_map(|l: &Light| l.vertices.iter().copied());
                    within_extent(&src, points, &at, o.span())?;
                }
            }
        }
        let (mut lights, mut shape_lights, mut textures) = (Vec::new(), Vec::new(), HashMap::new());
        for (i, l) in raw.light.iter().enumerate() {
            let (at, raw_light) = (format!("light[{i}]"), l.get_ref());
            match raw_light.shape.as_ref().map(|s| *s.get_ref()) {
                Some(kind) if kind.is_shape_light() => {
                    let light = ShapeLight::parse(&src, raw_light, kind, &at, l.span())?;
                    within_extent(&src, shape_extent(&light.shape), &at, l.span())?;
                    shape_lights.push(light);
                }
                _ => {
                    let light = Light::parse(&src, raw_light, &at, l.span(), base_dir, &mut textures)?;
                    within_extent(&src, light.vertices.iter().copied(), &at, l.span())?;
                    lights.push(light);
                }
            }
        }
        lights.extend(emissive);
        Ok(Self { camera, materials, objects, lights, meshes, shape_lights })
    }

    /// The built-in default scene ([`DEFAULT_SCENE_TOML`]): a glossy floor, three spheres of
    /// roughness 0.1, 0.4 and 0.8 and a gold box, lit by a rectangle that crosses the floor, a
    /// triangle, a hexagon and a world-space quad.
    #[must_use]
    pub fn default_scene() -> Self {
        Self::parse(DEFAULT_SCENE_TOML, "scenes/default.toml").expect("the built-in default scene is valid (tested)")
    }
}

/// The world-space points of a shape light, with its radius as a point's offset.
fn shape_extent(shape: &polylight::shape::Shape) -> Vec<glam::DVec3> {
    use polylight::shape::Shape;
    match shape {
        Shape::Tube(t) => vec![t.p0(), t.p1(), glam::DVec3::splat(t.radius())],
        Shape::Ellipse(e) => vec![e.center(), e.center() + e.axis_u(), e.center() + e.axis_v()],
        Shape::Sphere(s) => vec![s.center(), glam::DVec3::splat(s.radius())],
    }
}

/// Every point (after the element's transform) within [`MAX_COORDINATE`] of the origin, so
/// that the f32 renderers' differences and squares stay finite; the error names the element.
fn within_extent(
    src: &Source<'_>,
    points: impl IntoIterator<Item = glam::DVec3>,
    at: &str,
    table: std::ops::Range<usize>,
) -> Result<(), SceneError> {
    match points.into_iter().find(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE) {
        None => Ok(()),
        Some(p) => Err(src.error(
            table,
            at,
            format!("a point of it lies at {:?}, beyond the ±{MAX_COORDINATE:e} a scene may span", p.to_array()),
        )),
    }
}
