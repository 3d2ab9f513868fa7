//! [`Object`]: a built-in primitive with a transform and a material.

use super::raw::{RawObject, RawObjectShape};
use super::source::Source;
use super::{SceneError, Transform};
use std::collections::HashMap;

/// A built-in primitive, in its local space (then placed by the object's [`Transform`], so
/// `scale` gives half-extents or radii).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// The square `|x| <= 1, |z| <= 1` in the plane `y = 0`, normal +y.
    Plane,
    /// The cube `|x|, |y|, |z| <= 1`.
    Box,
    /// The unit sphere about the origin (an ellipsoid under non-uniform scale).
    Sphere,
}

/// `[[object]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// What it is.
    pub shape: Shape,
    /// Where it is.
    pub transform: Transform,
    /// Index into [`crate::Scene::materials`].
    pub material: usize,
}

impl Object {
    pub(crate) fn parse(
        src: &Source<'_>,
        raw: &RawObject,
        at: &str,
        materials: &HashMap<&str, usize>,
    ) -> Result<Self, SceneError> {
        let shape = match *raw.shape.get_ref() {
            RawObjectShape::Plane => Shape::Plane,
            RawObjectShape::Box => Shape::Box,
            RawObjectShape::Sphere => Shape::Sphere,
            RawObjectShape::Gltf => {
                return Err(src.error(
                    raw.shape.span(),
                    format!("{at}.shape"),
                    "glTF meshes are not yet supported; use \"plane\", \"box\" or \"sphere\"",
                ));
            }
        };
        if let Some(path) = &raw.path {
            return Err(src.error(path.span(), format!("{at}.path"), "only meaningful with shape = \"gltf\""));
        }
        let transform = Transform::parse(src, raw.transform(), at)?;
        let name = raw.material.get_ref();
        let Some(&material) = materials.get(name.as_str()) else {
            let mut known: Vec<_> = materials.keys().copied().collect();
            known.sort_unstable();
            return Err(src.error(
                raw.material.span(),
                format!("{at}.material"),
                format!(
                    "unknown material `{name}` (defined: {})",
                    if known.is_empty() { "none".into() } else { known.join(", ") }
                ),
            ));
        };
        Ok(Self { shape, transform, material })
    }
}
