//! Tube, disk, ellipse and sphere lights in `polylight eval` (`"shape"`): field validation and
//! shading (`polylight::shape`), with `--reference` from `polylight_reference::shapes`.

use super::query::{kind, number, vec3};
use super::{Evaluator, Numbers, ReferenceFields, finite, line_seed, reference_error};
use glam::DVec3;
use polylight::{Ellipse, ShadingFrame, Shape, Sides, Sphere, Tube};
use polylight_reference::{ReferenceError, ReferenceShape, shape_reference};
use serde_json::Value;

/// The shape fields as written (JSON values, each `Some` when present).
pub struct ShapeFields {
    pub shape: Option<Value>,
    pub p0: Option<Value>,
    pub p1: Option<Value>,
    pub radius: Option<Value>,
    pub caps: Option<Value>,
    pub center: Option<Value>,
    pub axis_u: Option<Value>,
    pub axis_v: Option<Value>,
}

/// The polygon-light fields a shape must not have, and the shared ones it may.
pub struct Others<'a> {
    pub polygon: bool,
    pub texture: bool,
    pub normal: Option<&'a Value>,
    pub two_sided: Option<&'a Value>,
}

/// A validated shape light in world space (relative to the shading point).
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeSpec {
    /// `{"shape": "tube", "p0", "p1", "radius", "caps"}`.
    Tube { p0: DVec3, p1: DVec3, radius: f64, caps: bool },
    /// `{"shape": "disk", "center", "normal", "radius", "two_sided"}`.
    Disk { center: DVec3, normal: DVec3, radius: f64, two_sided: bool },
    /// `{"shape": "ellipse", "center", "axis_u", "axis_v", "two_sided"}`.
    Ellipse { center: DVec3, axis_u: DVec3, axis_v: DVec3, two_sided: bool },
    /// `{"shape": "sphere", "center", "radius"}`.
    Sphere { center: DVec3, radius: f64 },
}

impl ShapeSpec {
    /// Whether the query's `normal` is the light's (a disk's) rather than the surface's.
    pub fn owns_normal(&self) -> bool {
        matches!(self, ShapeSpec::Disk { .. })
    }
}

const SHAPES: &str = "\"polygon\", \"tube\", \"disk\", \"ellipse\" or \"sphere\"";

impl ShapeFields {
    /// The shape light, `None` for a polygon (`"shape"` absent or `"polygon"`), or what is
    /// wrong, naming the field: a field of another shape, a missing or mistyped one.
    pub fn check(&self, others: &Others) -> Result<Option<ShapeSpec>, String> {
        let name = match &self.shape {
            None => "polygon",
            Some(Value::String(s)) if ["polygon", "tube", "disk", "ellipse", "sphere"].contains(&s.as_str()) => {
                s.as_str()
            }
            Some(other) => return Err(format!("field `shape`: expected {SHAPES}, got {}", kind(other))),
        };
        let allowed: &[&str] = match name {
            "polygon" => &["polygon", "texture", "two_sided", "normal"],
            "tube" => &["p0", "p1", "radius", "caps", "normal"],
            "disk" => &["center", "normal", "radius", "two_sided"],
            "ellipse" => &["center", "axis_u", "axis_v", "two_sided", "normal"],
            _ => &["center", "radius", "normal"],
        };
        let present = [
            ("polygon", others.polygon),
            ("texture", others.texture),
            ("two_sided", others.two_sided.is_some()),
            ("p0", self.p0.is_some()),
            ("p1", self.p1.is_some()),
            ("radius", self.radius.is_some()),
            ("caps", self.caps.is_some()),
            ("center", self.center.is_some()),
            ("axis_u", self.axis_u.is_some()),
            ("axis_v", self.axis_v.is_some()),
        ];
        if let Some((field, _)) = present.iter().find(|(f, p)| *p && !allowed.contains(f)) {
            return Err(format!("field `{field}`: not a field of shape \"{name}\" (it takes {})", allowed.join(", ")));
        }
        let point = |field: &str, value: &Option<Value>| -> Result<DVec3, String> {
            let value = value.as_ref().ok_or_else(|| format!("missing field `{field}` (shape \"{name}\")"))?;
            vec3(value).map_err(|e| format!("field `{field}`: {e}"))
        };
        let radius = || -> Result<f64, String> {
            number("radius", self.radius.as_ref().ok_or_else(|| format!("missing field `radius` (shape \"{name}\")"))?)
        };
        let flag = |field: &str, value: Option<&Value>| match value {
            None => Ok(false),
            Some(Value::Bool(b)) => Ok(*b),
            Some(other) => Err(format!("field `{field}`: expected true or false, got {}", kind(other))),
        };
        let two_sided = flag("two_sided", others.two_sided)?;
        Ok(Some(match name {
            "polygon" => return Ok(None),
            "tube" => ShapeSpec::Tube {
                p0: point("p0", &self.p0)?,
                p1: point("p1", &self.p1)?,
                radius: radius()?,
                caps: flag("caps", self.caps.as_ref())?,
            },
            "disk" => {
                let normal = others.normal.cloned();
                ShapeSpec::Disk {
                    center: point("center", &self.center)?,
                    normal: point("normal", &normal)?,
                    radius: radius()?,
                    two_sided,
                }
            }
            "ellipse" => ShapeSpec::Ellipse {
                center: point("center", &self.center)?,
                axis_u: point("axis_u", &self.axis_u)?,
                axis_v: point("axis_v", &self.axis_v)?,
                two_sided,
            },
            _ => ShapeSpec::Sphere { center: point("center", &self.center)?, radius: radius()? },
        }))
    }
}

/// `p` in the shading frame (a position relative to the shading point, or a direction), divided
/// by `scale`.
fn local(frame: &ShadingFrame, p: DVec3, scale: f64) -> DVec3 {
    frame.to_local(p / scale)
}

impl Evaluator {
    /// Shades a shape light: to the shading frame (positions and lengths scaled together when
    /// they are extreme, as polygons are), core validation, LTC, reference.
    pub(super) fn shape(
        &self,
        number: u64,
        query: &super::Query,
        spec: &ShapeSpec,
        frame: &ShadingFrame,
    ) -> Result<Numbers, String> {
        let sizes: Vec<f64> = match spec {
            ShapeSpec::Tube { p0, p1, radius, .. } => vec![p0.abs().max_element(), p1.abs().max_element(), *radius],
            ShapeSpec::Disk { center, radius, .. } | ShapeSpec::Sphere { center, radius } => {
                vec![center.abs().max_element(), *radius]
            }
            ShapeSpec::Ellipse { center, axis_u, axis_v, .. } => {
                vec![center.abs().max_element(), axis_u.abs().max_element(), axis_v.abs().max_element()]
            }
        };
        let largest = sizes.iter().copied().filter(|x| x.is_finite()).fold(0.0, f64::max);
        let scale = super::scale_of(largest);
        let sides = |two: bool| if two { Sides::Two } else { Sides::One };
        let field_error = |e: polylight::ShapeError| format!("field `{}`: {e}", e.field());
        let (shape, reference) = match *spec {
            ShapeSpec::Tube { p0, p1, radius, caps } => {
                let (p0, p1, r) = (local(frame, p0, scale), local(frame, p1, scale), radius / scale);
                (
                    Shape::Tube(Tube::new(p0, p1, r, caps).map_err(field_error)?),
                    Ok(ReferenceShape::Tube { p0, p1, radius: r, caps }),
                )
            }
            ShapeSpec::Disk { center, normal, radius, two_sided } => {
                let (c, n, r) = (local(frame, center, scale), frame.to_local(normal), radius / scale);
                (
                    Shape::Ellipse(Ellipse::disk(c, n, r, sides(two_sided)).map_err(field_error)?),
                    ReferenceShape::disk(c, n, r, two_sided),
                )
            }
            ShapeSpec::Ellipse { center, axis_u, axis_v, two_sided } => {
                let (c, u, v) = (local(frame, center, scale), local(frame, axis_u, scale), local(frame, axis_v, scale));
                let e = Ellipse::new(c, u, v, sides(two_sided)).map_err(field_error)?;
                (Shape::Ellipse(e), Ok(ReferenceShape::Ellipse { center: c, axis_u: u, axis_v: v, two_sided }))
            }
            ShapeSpec::Sphere { center, radius } => {
                let (c, r) = (local(frame, center, scale), radius / scale);
                (
                    Shape::Sphere(Sphere::new(c, r).map_err(field_error)?),
                    Ok(ReferenceShape::Sphere { center: c, radius: r }),
                )
            }
        };
        let view = frame.local_view();
        let shading = polylight::shade_shape(self.shading.table(), query.alpha, query.f0, view, &shape);
        let reference = match self.reference {
            None => None,
            Some(settings) => {
                let r = reference.and_then(|shape| {
                    shape_reference(
                        &shape,
                        view,
                        query.alpha,
                        query.f0,
                        settings.samples,
                        line_seed(settings.seed, number),
                    )
                });
                let r = r.map_err(|e| match e {
                    ReferenceError::InvalidShape { field, reason } => {
                        format!("field `{field}`: the reference rejects this query: {reason}")
                    }
                    other => reference_error(other),
                })?;
                Some(ReferenceFields {
                    specular_ref: r.specular.mean.into(),
                    specular_stderr: r.specular.stderr.into(),
                    diffuse_ref: r.diffuse.mean.into(),
                    diffuse_stderr: r.diffuse.stderr.into(),
                })
            }
        };
        finite(Numbers { specular: shading.specular.into(), diffuse: shading.diffuse.into(), reference })
    }
}
