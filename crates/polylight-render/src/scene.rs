//! Scenes: loading and validating the TOML scene format (described in the [crate docs](crate)).

mod camera;
mod error;
mod light;
mod material;
mod object;
mod raw;
mod source;
mod transform;

pub use camera::Camera;
pub use error::SceneError;
pub use light::{Light, LightShape};
pub use material::Material;
pub use object::{Object, Shape};
pub use transform::Transform;

use source::Source;
use std::collections::HashMap;
use std::path::Path;

/// The built-in default scene's text (`scenes/default.toml` at the repository root).
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../../scenes/default.toml");

/// A validated scene: every number finite, every light a valid polygon, every material
/// reference resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Materials, in file order.
    pub materials: Vec<Material>,
    /// Objects, in file order.
    pub objects: Vec<Object>,
    /// Lights, in file order.
    pub lights: Vec<Light>,
}

impl Scene {
    /// Reads and validates the scene file at `path`; errors name the path (as given), the line
    /// and the field.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| SceneError::Read { path: path.to_owned(), source })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses and validates scene text; `name` is the file name used in errors.
    pub fn parse(text: &str, name: &str) -> Result<Self, SceneError> {
        let src = Source { name, text };
        let raw: raw::RawScene = toml::from_str(text).map_err(|e| src.toml_error(&e))?;
        let camera = Camera::parse(&src, &raw.camera)?;
        let mut materials = Vec::with_capacity(raw.material.len());
        let mut by_name = HashMap::new();
        for (i, m) in raw.material.iter().enumerate() {
            let at = format!("material[{i}]");
            let material = Material::parse(&src, m.get_ref(), &at)?;
            if by_name.insert(m.get_ref().name.get_ref().as_str(), i).is_some() {
                let name = &m.get_ref().name;
                return Err(src.error(
                    name.span(),
                    format!("{at}.name"),
                    format!("material `{}` is defined twice", name.get_ref()),
                ));
            }
            materials.push(material);
        }
        let objects = raw
            .object
            .iter()
            .enumerate()
            .map(|(i, o)| Object::parse(&src, o.get_ref(), &format!("object[{i}]"), &by_name))
            .collect::<Result<_, _>>()?;
        let lights = raw
            .light
            .iter()
            .enumerate()
            .map(|(i, l)| Light::parse(&src, l.get_ref(), &format!("light[{i}]"), l.span()))
            .collect::<Result<_, _>>()?;
        Ok(Self { camera, materials, objects, lights })
    }

    /// The built-in default scene ([`DEFAULT_SCENE_TOML`]): a glossy floor, three spheres of
    /// roughness 0.1, 0.4 and 0.8 and a gold box, lit by a rectangle that crosses the floor, a
    /// triangle, a hexagon and a world-space quad.
    #[must_use]
    pub fn default_scene() -> Self {
        Self::parse(DEFAULT_SCENE_TOML, "scenes/default.toml").expect("the built-in default scene is valid (tested)")
    }
}
