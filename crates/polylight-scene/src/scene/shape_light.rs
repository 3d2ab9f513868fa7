//! [`ShapeLight`]: a tube, disk, ellipse or sphere light (`polylight::shape`), in world space.

use super::SceneError;
use super::raw::{RawLight, RawLightShape};
use super::source::Source;
use glam::DVec3;
use polylight::Sides;
use polylight::shape::{Ellipse, Shape, ShapeError, Sphere, Tube};
use std::ops::Range;
use toml::Spanned;

/// `[[light]]` with `shape = "tube" | "disk" | "ellipse" | "sphere"`: a surface emitting
/// uniform radiance `color * intensity` (W/(sr m^2) per unit colour).
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeLight {
    /// World-space validated shape (polylight::shape::Shape; one/two-sidedness inside Ellipse).
    pub shape: Shape,
    /// Linear colour (default `[1, 1, 1]`), components >= 0.
    pub color: DVec3,
    /// Radiance multiplier, >= 0.
    pub intensity: f64,
}

impl ShapeLight {
    /// Emitted radiance `color * intensity`, W/(sr m^2) per unit colour.
    #[must_use]
    pub fn radiance(&self) -> DVec3 {
        self.color * self.intensity
    }

    /// Parses a shape light table (`kind` is a shape light); errors name file, line and field.
    pub(crate) fn parse(
        src: &Source<'_>,
        raw: &RawLight,
        kind: RawLightShape,
        at: &str,
        table: Range<usize>,
    ) -> Result<Self, SceneError> {
        let field = |key: &str| format!("{at}.{key}");
        let (name, allowed): (&str, &[&str]) = match kind {
            RawLightShape::Tube => ("tube", &["p0", "p1", "radius", "caps"]),
            RawLightShape::Disk => ("disk", &["center", "normal", "radius"]),
            RawLightShape::Ellipse => ("ellipse", &["center", "axis_u", "axis_v"]),
            _ => ("sphere", &["center", "radius"]),
        };
        // Keys of polygon lights mean nothing here: the shape is given in world space.
        let polygon_keys = [
            ("vertices", raw.vertices.as_ref().map(Spanned::span)),
            ("sides", raw.sides.as_ref().map(Spanned::span)),
            ("translation", raw.translation.as_ref().map(Spanned::span)),
            ("rotation_deg", raw.rotation_deg.as_ref().map(Spanned::span)),
            ("scale", raw.scale.as_ref().map(Spanned::span)),
        ];
        for (key, span) in polygon_keys {
            if let Some(span) = span {
                return Err(src.error(
                    span,
                    field(key),
                    format!("not for shape = \"{name}\": its fields are world-space ({})", allowed.join(", ")),
                ));
            }
        }
        if let Some(t) = &raw.texture {
            return Err(src.error(t.span(), field("texture"), "only a quad light (4 vertices) can be textured"));
        }
        let sided = matches!(kind, RawLightShape::Disk | RawLightShape::Ellipse);
        if let (false, Some(t)) = (sided, &raw.two_sided) {
            return Err(src.error(t.span(), field("two_sided"), format!("not for shape = \"{name}\"")));
        }
        for (key, span) in raw.shape_keys() {
            if !allowed.contains(&key) {
                return Err(src.error(
                    span,
                    field(key),
                    format!("not for shape = \"{name}\" (it takes {})", allowed.join(", ")),
                ));
            }
        }
        let vec3 = |key: &str, value: &Option<Spanned<[f64; 3]>>| match value {
            Some(v) => src.vec3(v, &field(key)),
            None => Err(src.error(table.clone(), field(key), format!("shape = \"{name}\" needs `{key}`"))),
        };
        let radius = || match &raw.radius {
            Some(r) => src.length(r, &field("radius")),
            None => Err(src.error(table.clone(), field("radius"), format!("shape = \"{name}\" needs `radius`"))),
        };
        let sides = if raw.two_sided.as_ref().is_some_and(|t| *t.get_ref()) { Sides::Two } else { Sides::One };
        let shape = match kind {
            RawLightShape::Tube => {
                let caps = raw.caps.as_ref().is_some_and(|c| *c.get_ref());
                Tube::new(vec3("p0", &raw.p0)?, vec3("p1", &raw.p1)?, radius()?, caps).map(Shape::Tube)
            }
            RawLightShape::Disk => {
                Ellipse::disk(vec3("center", &raw.center)?, vec3("normal", &raw.normal)?, radius()?, sides)
                    .map(Shape::Ellipse)
            }
            RawLightShape::Ellipse => {
                let (center, u, v) =
                    (vec3("center", &raw.center)?, vec3("axis_u", &raw.axis_u)?, vec3("axis_v", &raw.axis_v)?);
                Ellipse::new(center, u, v, sides).map(Shape::Ellipse)
            }
            _ => Sphere::new(vec3("center", &raw.center)?, radius()?).map(Shape::Sphere),
        }
        .map_err(|e| shape_error(src, raw, at, table.clone(), &e))?;
        let color = raw.color.as_ref().map_or(Ok(DVec3::ONE), |c| src.color(c, &field("color")))?;
        let intensity = src.intensity(&raw.intensity, color, 1.0, &field("intensity"))?;
        Ok(Self { shape, color, intensity })
    }
}

/// A [`ShapeError`] at the line of the key it names (`ShapeError::field`).
fn shape_error(src: &Source<'_>, raw: &RawLight, at: &str, table: Range<usize>, error: &ShapeError) -> SceneError {
    let key = error.field();
    let span = raw.shape_keys().into_iter().find(|(k, _)| *k == key).map_or(table, |(_, span)| span);
    src.error(span, format!("{at}.{key}"), error.to_string())
}
