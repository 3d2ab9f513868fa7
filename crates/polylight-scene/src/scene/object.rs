//! [`Object`]: a built-in primitive or a glTF triangle mesh with a transform and a material.

use super::raw::{RawObject, RawObjectShape};
use super::source::Source;
use super::{SceneError, Transform};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

/// What an object is, in its local space (then placed by the object's [`Transform`], so
/// `scale` gives half-extents or radii of the primitives).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectShape {
    /// The square `|x| <= 1, |z| <= 1` in the plane `y = 0`, normal +y.
    Plane,
    /// The cube `|x|, |y|, |z| <= 1`.
    Box,
    /// The unit sphere about the origin (an ellipsoid under non-uniform scale).
    Sphere,
    /// A triangle mesh: index into [`crate::Scene::meshes`] (one per glTF primitive of a
    /// `shape = "gltf"` object, node transforms already applied). A two-sided surface.
    Mesh(usize),
}

/// One entry of [`crate::Scene::objects`]: an `[[object]]` with a built-in shape, or one
/// triangle primitive of a `shape = "gltf"` object (which gives one entry per primitive, each
/// with the object's transform and its own material).
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// What it is.
    pub shape: ObjectShape,
    /// Where it is.
    pub transform: Transform,
    /// Index into [`crate::Scene::materials`].
    pub material: usize,
}

/// `material = "name"` resolved against the scene's materials.
pub(crate) fn lookup_material(
    src: &Source<'_>,
    name: &Spanned<String>,
    at: &str,
    materials: &HashMap<String, usize>,
) -> Result<usize, SceneError> {
    materials.get(name.get_ref().as_str()).copied().ok_or_else(|| {
        let mut known: Vec<_> = materials.keys().map(String::as_str).collect();
        known.sort_unstable();
        src.error(
            name.span(),
            format!("{at}.material"),
            format!(
                "unknown material `{}` (defined: {})",
                name.get_ref(),
                if known.is_empty() { "none".into() } else { known.join(", ") }
            ),
        )
    })
}

impl Object {
    /// The built-in shape `shape` names, `None` for `"gltf"` (read by [`super::gltf_object`]).
    pub(crate) fn builtin_shape(shape: RawObjectShape) -> Option<ObjectShape> {
        match shape {
            RawObjectShape::Plane => Some(ObjectShape::Plane),
            RawObjectShape::Box => Some(ObjectShape::Box),
            RawObjectShape::Sphere => Some(ObjectShape::Sphere),
            RawObjectShape::Gltf => None,
        }
    }

    /// An object with the built-in `shape`.
    pub(crate) fn parse_primitive(
        src: &Source<'_>,
        raw: &RawObject,
        shape: ObjectShape,
        at: &str,
        table: Range<usize>,
        materials: &HashMap<String, usize>,
    ) -> Result<Self, SceneError> {
        if let Some(path) = &raw.path {
            return Err(src.error(path.span(), format!("{at}.path"), "only meaningful with shape = \"gltf\""));
        }
        if let Some(e) = &raw.emissive_lights {
            return Err(src.error(e.span(), format!("{at}.emissive_lights"), "only meaningful with shape = \"gltf\""));
        }
        let transform = Transform::parse(src, raw.transform(), at)?;
        let Some(name) = &raw.material else {
            return Err(src.error(table, format!("{at}.material"), "missing field `material`"));
        };
        let material = lookup_material(src, name, at, materials)?;
        Ok(Self { shape, transform, material })
    }
}
