//! [`Light`]: a uniformly emitting planar polygon, from world-space vertices or a shape.

use super::light_texture::LightTexture;
use super::raw::{RawLight, RawLightShape};
use super::source::Source;
use super::{SceneError, Transform};
use glam::DVec3;
use polylight::Polygon;
use polylight::polygon::{MAX_VERTICES, newell_normal};
use polylight::texture::TexturedQuad;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;

/// A light shape in its local xy-plane, emitting toward local +z (vertices counter-clockwise
/// seen from +z).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightShape {
    /// The square `|x|, |y| <= 1` (so `scale` gives half-widths).
    Rectangle,
    /// The equilateral triangle inscribed in the unit circle, first vertex at +y.
    Triangle,
    /// The regular polygon with `sides` (3..=16) inscribed in the unit circle, first vertex at +y.
    Polygon {
        /// Number of vertices.
        sides: usize,
    },
}

impl LightShape {
    /// The local vertices (z = 0), counter-clockwise seen from +z.
    #[must_use]
    pub fn local_vertices(self) -> Vec<DVec3> {
        let regular = |n: usize| {
            (0..n)
                .map(|k| {
                    let phi = FRAC_PI_2 + TAU * k as f64 / n as f64;
                    DVec3::new(phi.cos(), phi.sin(), 0.0)
                })
                .collect()
        };
        match self {
            Self::Rectangle => {
                vec![
                    DVec3::new(-1.0, -1.0, 0.0),
                    DVec3::new(1.0, -1.0, 0.0),
                    DVec3::new(1.0, 1.0, 0.0),
                    DVec3::new(-1.0, 1.0, 0.0),
                ]
            }
            Self::Triangle => regular(3),
            Self::Polygon { sides } => regular(sides),
        }
    }
}

/// `[[light]]`: a planar simple polygon of 3 to 16 vertices emitting uniform radiance
/// `color * intensity` (W/(sr m^2) per unit colour) from its front side, or both sides.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// World-space vertices, counter-clockwise seen from the emitting side (for a one-sided
    /// light: its right-hand-rule normal is [`Light::normal`]).
    pub vertices: Vec<DVec3>,
    /// Linear colour (default `[1, 1, 1]`), components >= 0.
    pub color: DVec3,
    /// Radiance multiplier, >= 0.
    pub intensity: f64,
    /// Emits on both sides (default false).
    pub two_sided: bool,
    /// The validated world-space polygon of `vertices`, built once when the scene is read so a
    /// renderer can move it to each shading point without validating again
    /// ([`Polygon::relative_to`]).
    pub polygon: Polygon,
    /// The texture of a textured quad (`texture = "FILE"`), `None` for an untextured light.
    /// A textured light has 4 vertices, convex ([`TexturedQuad::new`] accepts its polygon), with
    /// texture coordinates `(0, 0)` at vertex 0, `(1, 0)` at 1, `(1, 1)` at 2, `(0, 1)` at 3
    /// (`v = 0` the image's top row); it emits `color * intensity * texel`.
    pub texture: Option<LightTexture>,
}

impl Light {
    /// Emitted radiance `color * intensity`, W/(sr m^2) per unit colour.
    #[must_use]
    pub fn radiance(&self) -> DVec3 {
        self.color * self.intensity
    }

    /// Unit right-hand-rule (Newell) normal: the emitting side of a one-sided light.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.polygon.normal()
    }

    /// A light from world-space `vertices` (counter-clockwise seen from the emitting side),
    /// validated like a `[[light]]` table: a valid polygon ([`Polygon::new`]), a finite colour
    /// with no negative component, a finite intensity >= 0. Used for emissive glTF surfaces.
    pub(crate) fn from_world(
        vertices: Vec<DVec3>,
        color: DVec3,
        intensity: f64,
        two_sided: bool,
    ) -> Result<Self, String> {
        if !color.is_finite() || color.min_element() < 0.0 {
            return Err(format!("colour must be finite and >= 0, got {:?}", color.to_array()));
        }
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(format!("intensity must be finite and >= 0, got {intensity}"));
        }
        if let Some(message) = super::source::radiance_error(color, intensity, 1.0) {
            return Err(message);
        }
        let polygon = Polygon::new(&vertices).map_err(|e| e.to_string())?;
        Ok(Self { vertices, color, intensity, two_sided, polygon, texture: None })
    }

    /// Parses a polygon light table; `textures` shares each texture file (by path as written)
    /// between the lights of one scene, resolved relative to `base_dir`.
    pub(crate) fn parse(
        src: &Source<'_>,
        raw: &RawLight,
        at: &str,
        table: std::ops::Range<usize>,
        base_dir: &Path,
        textures: &mut HashMap<String, LightTexture>,
    ) -> Result<Self, SceneError> {
        let field = |key: &str| format!("{at}.{key}");
        if let Some((key, span)) = raw.shape_keys().into_iter().next() {
            return Err(src.error(
                span,
                field(key),
                "only for shape = \"tube\" | \"disk\" | \"ellipse\" | \"sphere\", not for polygon lights",
            ));
        }
        let (vertices, polygon) = match (&raw.vertices, &raw.shape) {
            (Some(_), Some(shape)) => {
                return Err(src.error(shape.span(), field("shape"), "give either `vertices` or `shape`, not both"));
            }
            (None, None) => {
                return Err(src.error(
                    table,
                    at,
                    "needs `vertices = [[x, y, z], ...]` or `shape = \"rectangle\" | \"triangle\" | \"polygon\" | \"tube\" | \"disk\" | \"ellipse\" | \"sphere\"`",
                ));
            }
            (Some(vertices), None) => {
                for (key, value) in
                    [("translation", &raw.translation), ("rotation_deg", &raw.rotation_deg), ("scale", &raw.scale)]
                {
                    if let Some(v) = value {
                        return Err(src.error(
                            v.span(),
                            field(key),
                            "only for shape lights: `vertices` are already in world space",
                        ));
                    }
                }
                if let Some(s) = &raw.sides {
                    return Err(src.error(s.span(), field("sides"), "only for shape = \"polygon\""));
                }
                let list = vertices.get_ref();
                if list.len() < 3 {
                    return Err(src.error(
                        vertices.span(),
                        field("vertices"),
                        format!("needs at least 3 vertices, got {}", list.len()),
                    ));
                }
                if list.len() > MAX_VERTICES {
                    return Err(src.error(
                        vertices.span(),
                        field("vertices"),
                        format!("at most {MAX_VERTICES} vertices, got {}", list.len()),
                    ));
                }
                let world = list
                    .iter()
                    .enumerate()
                    .map(|(i, v)| src.vec3(v, &format!("{at}.vertices[{i}]")))
                    .collect::<Result<Vec<_>, _>>()?;
                let polygon =
                    Polygon::new(&world).map_err(|e| src.error(vertices.span(), field("vertices"), e.to_string()))?;
                (world, polygon)
            }
            (None, Some(shape)) => {
                let shape_value = match (*shape.get_ref(), &raw.sides) {
                    (RawLightShape::Polygon, None) => {
                        return Err(src.error(
                            shape.span(),
                            field("sides"),
                            "shape = \"polygon\" needs `sides` (3 to 16)",
                        ));
                    }
                    (RawLightShape::Polygon, Some(s)) => {
                        let n = *s.get_ref();
                        if !(3..=MAX_VERTICES as i64).contains(&n) {
                            return Err(src.error(
                                s.span(),
                                field("sides"),
                                format!("must be 3 to {MAX_VERTICES}, got {n}"),
                            ));
                        }
                        LightShape::Polygon { sides: n as usize }
                    }
                    (_, Some(s)) => return Err(src.error(s.span(), field("sides"), "only for shape = \"polygon\"")),
                    (RawLightShape::Rectangle, None) => LightShape::Rectangle,
                    (RawLightShape::Triangle, None) => LightShape::Triangle,
                    // Shape lights are parsed by `ShapeLight::parse`, never here.
                    (_, None) => return Err(src.error(shape.span(), field("shape"), "not a polygon light")),
                };
                let transform = Transform::parse(src, raw.transform(), at)?;
                let m = transform.matrix();
                let mut world: Vec<_> =
                    shape_value.local_vertices().into_iter().map(|v| m.transform_point3(v)).collect();
                // Emission follows the image of local +z; a mirroring transform flips the
                // winding, so restore it.
                if m.transform_vector3(DVec3::Z).dot(newell_normal(&world)) < 0.0 {
                    world.reverse();
                }
                let polygon = Polygon::new(&world).map_err(|e| {
                    src.error(shape.span(), field("shape"), format!("the transformed shape is invalid: {e}"))
                })?;
                (world, polygon)
            }
        };
        let color = raw.color.as_ref().map_or(Ok(DVec3::ONE), |c| src.color(c, &field("color")))?;
        let two_sided = raw.two_sided.as_ref().is_some_and(|t| *t.get_ref());
        let texture = match &raw.texture {
            None => None,
            Some(path) => {
                let span = path.span();
                TexturedQuad::new(polygon).map_err(|e| src.error(span.clone(), field("texture"), e.to_string()))?;
                let path = path.get_ref();
                let texture = match textures.get(path) {
                    Some(t) => t.clone(),
                    None => LightTexture::load(path, base_dir).map_err(|e| src.error(span, field("texture"), e))?,
                };
                textures.insert(path.clone(), texture.clone());
                Some(texture)
            }
        };
        let texel = texture.as_ref().map_or(1.0, |t| f64::from(t.brightest_texel()));
        let intensity = src.intensity(&raw.intensity, color, texel, &field("intensity"))?;
        Ok(Self { vertices, color, intensity, two_sided, polygon, texture })
    }
}
