//! One line of `polylight eval` input: JSON parsing and field validation.
//!
//! Every error message names the field it is about (`field `view`: ...`), and the query's `id`
//! is recovered whenever the line is JSON enough to hold one.

use glam::DVec3;
use polylight::brdf::Ggx;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::Value;
use std::fmt;

/// Smallest accepted perceptual roughness: `0.01^2 = 1e-4` is the smallest supported alpha.
pub const ROUGHNESS_MIN: f64 = 0.01;

/// A query with every field present, typed and range-checked (world space, not yet in the
/// shading frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// GGX alpha in `[1e-4, 1]`.
    pub alpha: f64,
    /// Schlick reflectance at normal incidence, in `[0, 1]`.
    pub f0: f64,
    /// Direction to the viewer (any length, finite).
    pub view: DVec3,
    /// Light vertices relative to the shading point (finite).
    pub polygon: Vec<DVec3>,
    /// Whether the light emits on both sides.
    pub two_sided: bool,
    /// Surface normal (any length, finite).
    pub normal: DVec3,
    /// Texture file of a textured quad (relative to the working directory).
    pub texture: Option<String>,
    /// A tube, disk, ellipse or sphere light instead of the polygon (`"shape"`; then `polygon`
    /// is empty).
    pub shape: Option<super::shape::ShapeSpec>,
}

/// The fields as written. Values stay JSON until [`Fields::check`] so that every message can
/// name its field; `deny_unknown_fields` and parsing from the text (not from a `Value`) also
/// catch unknown and duplicate fields.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields, expecting = "a JSON object")]
struct Fields {
    #[serde(default)]
    id: Value,
    #[serde(default, deserialize_with = "present")]
    alpha: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    roughness: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    f0: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    view: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    polygon: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    two_sided: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    normal: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    texture: Option<Value>,
    // Shape lights (`super::shape`).
    #[serde(default, deserialize_with = "present")]
    shape: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    p0: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    p1: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    radius: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    caps: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    center: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    axis_u: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    axis_v: Option<Value>,
}

/// `Some(value)` for a field that is present, `null` included (plain `Option` would turn an
/// explicit null into "absent").
fn present<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<Value>, D::Error> {
    Value::deserialize(deserializer).map(Some)
}

/// Parses and validates one non-blank line: its id (null when absent or unrecoverable) and the
/// query, or what is wrong with it, naming the field.
pub fn parse(line: &str) -> (Value, Result<Query, String>) {
    // serde lets a struct be written as a JSON array too; a query must be an object.
    if !line.trim_start().starts_with('{') {
        let message = match serde_json::from_str::<Value>(line) {
            Ok(value) => format!("expected a JSON object {{...}}, got {}", kind(&value)),
            Err(error) => describe(&error),
        };
        return (Value::Null, Err(message));
    }
    match serde_json::from_str::<Fields>(line) {
        Ok(mut fields) => (std::mem::take(&mut fields.id), fields.check()),
        Err(error) => {
            let walk = Walk::new(line);
            let message = match (&walk.failure, &walk.key) {
                (Some(failure), Some(key)) => format!("field `{key}`: {}", describe(failure)),
                _ => describe(&error),
            };
            (walk.id.unwrap_or_else(|| id_skipping_values(line)), Err(message))
        }
    }
}

impl Fields {
    fn check(self) -> Result<Query, String> {
        let alpha = match (&self.alpha, &self.roughness) {
            (Some(alpha), None) => {
                let alpha = number("alpha", alpha)?;
                Ggx::try_new(alpha).map_err(|e| format!("field `alpha`: {e}"))?.alpha()
            }
            (None, Some(roughness)) => {
                let roughness = number("roughness", roughness)?;
                if !(ROUGHNESS_MIN..=1.0).contains(&roughness) {
                    return Err(format!(
                        "field `roughness`: roughness = {roughness} is outside [{ROUGHNESS_MIN}, 1] \
                         (alpha = roughness^2 must be in [{}, 1])",
                        Ggx::ALPHA_MIN
                    ));
                }
                // 0.01^2 rounds to 1e-4 in f64; the max guards against a rounding step below it.
                (roughness * roughness).max(Ggx::ALPHA_MIN)
            }
            (Some(_), Some(_)) => return Err("give exactly one of `alpha` and `roughness`, not both".into()),
            (None, None) => return Err("give exactly one of `alpha` and `roughness` (neither is present)".into()),
        };
        let f0 = match &self.f0 {
            None => 1.0,
            Some(value) => {
                let f0 = number("f0", value)?;
                if !(0.0..=1.0).contains(&f0) {
                    return Err(format!("field `f0`: f0 = {f0} is outside [0, 1]"));
                }
                f0
            }
        };
        let two_sided = match &self.two_sided {
            None => false,
            Some(Value::Bool(b)) => *b,
            Some(other) => return Err(format!("field `two_sided`: expected true or false, got {}", kind(other))),
        };
        let normal = match &self.normal {
            None => DVec3::Z,
            Some(value) => vec3(value).map_err(|e| format!("field `normal`: {e}"))?,
        };
        let view = vec3(self.view.as_ref().ok_or("missing field `view`")?).map_err(|e| format!("field `view`: {e}"))?;
        let others = super::shape::Others {
            polygon: self.polygon.is_some(),
            texture: self.texture.is_some(),
            normal: self.normal.as_ref(),
            two_sided: self.two_sided.as_ref(),
        };
        let shape_fields = super::shape::ShapeFields {
            shape: self.shape,
            p0: self.p0,
            p1: self.p1,
            radius: self.radius,
            caps: self.caps,
            center: self.center,
            axis_u: self.axis_u,
            axis_v: self.axis_v,
        };
        if let Some(shape) = shape_fields.check(&others)? {
            // A disk's `normal` is its own; the surface normal is then +z.
            let normal = if shape.owns_normal() { DVec3::Z } else { normal };
            return Ok(Query {
                alpha,
                f0,
                view,
                polygon: Vec::new(),
                two_sided,
                normal,
                texture: None,
                shape: Some(shape),
            });
        }
        let polygon = vertices(self.polygon.as_ref().ok_or("missing field `polygon`")?)?;
        let texture = match &self.texture {
            None => None,
            Some(Value::String(path)) if !path.is_empty() => Some(path.clone()),
            Some(other) => return Err(format!("field `texture`: expected a file name, got {}", kind(other))),
        };
        if texture.is_some() && polygon.len() != 4 {
            return Err(format!(
                "field `texture`: a textured light needs a `polygon` of 4 vertices, this one has {}",
                polygon.len()
            ));
        }
        Ok(Query { alpha, f0, view, polygon, two_sided, normal, texture, shape: None })
    }
}

pub(super) fn number(field: &str, value: &Value) -> Result<f64, String> {
    match value.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(format!("field `{field}`: expected a number, got {}", kind(value))),
    }
}

/// `[x, y, z]`, all finite numbers; an array of 3 with a bad element names that element.
pub(super) fn vec3(value: &Value) -> Result<DVec3, String> {
    let Value::Array(items) = value else {
        return Err(format!("expected 3 numbers [x, y, z], got {}", kind(value)));
    };
    if items.len() != 3 {
        return Err(format!("expected 3 numbers [x, y, z], got {}", kind(value)));
    }
    let mut c = [0.0; 3];
    for (i, (slot, item)) in c.iter_mut().zip(items).enumerate() {
        *slot = match item.as_f64() {
            Some(x) if x.is_finite() => x,
            _ => return Err(format!("expected 3 numbers [x, y, z], element {i} is {}", kind(item))),
        };
    }
    Ok(DVec3::from_array(c))
}

fn vertices(value: &Value) -> Result<Vec<DVec3>, String> {
    let Value::Array(items) = value else {
        return Err(format!("field `polygon`: expected an array of vertices [x, y, z], got {}", kind(value)));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| vec3(item).map_err(|e| format!("field `polygon`: vertex {i}: {e}")))
        .collect()
}

/// A short description of a JSON value for messages.
pub(super) fn kind(value: &Value) -> String {
    match value {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) if s.chars().count() <= 20 => format!("the string {s:?}"),
        Value::String(_) => "a string".into(),
        Value::Array(items) if items.len() == 1 => "an array of 1 element".into(),
        Value::Array(items) => format!("an array of {} elements", items.len()),
        Value::Object(_) => "an object".into(),
    }
}

/// The `id` of a line that may not be a valid query (null when it cannot be had).
pub fn recover_id(line: &str) -> Value {
    if !line.trim_start().starts_with('{') {
        return Value::Null;
    }
    Walk::new(line).id.unwrap_or_else(|| id_skipping_values(line))
}

/// The `id` of an object whose other values are skipped (serde's `IgnoredAny` scans without
/// converting), so that e.g. `1e999` in a field before the id does not hide it. Null when the
/// object does not parse.
fn id_skipping_values(line: &str) -> Value {
    #[derive(serde::Deserialize)]
    struct IdOnly {
        #[serde(default)]
        id: Value,
    }
    serde_json::from_str::<IdOnly>(line).map(|x| x.id).unwrap_or(Value::Null)
}

/// A serde_json error without its "at line 1 column N" suffix (each input line is one
/// document), syntax errors marked as such with their column.
fn describe(error: &serde_json::Error) -> String {
    let text = error.to_string();
    let suffix = format!(" at line {} column {}", error.line(), error.column());
    let message = text.strip_suffix(&suffix).unwrap_or(&text);
    if message == "number out of range" {
        return format!("number out of range: too large for f64 (column {})", error.column());
    }
    match error.classify() {
        serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
            format!("not valid JSON: {message} (column {})", error.column())
        }
        _ => message.to_string(),
    }
}

/// A walk through a JSON object, value by value, as far as it parses: the first `id` seen, and
/// on failure the key whose value failed (None when the failure is outside a value).
#[derive(Default)]
struct Walk {
    id: Option<Value>,
    key: Option<String>,
    failure: Option<serde_json::Error>,
}

impl Walk {
    fn new(line: &str) -> Self {
        let mut walk = Walk::default();
        if let Err(error) = serde_json::Deserializer::from_str(line).deserialize_map(&mut walk) {
            walk.failure = Some(error);
        }
        walk
    }
}

impl<'de> Visitor<'de> for &mut Walk {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        loop {
            self.key = None;
            let Some(key) = map.next_key::<String>()? else { return Ok(()) };
            self.key = Some(key);
            let value = map.next_value::<Value>()?;
            if self.key.as_deref() == Some("id") && self.id.is_none() {
                self.id = Some(value);
            }
        }
    }
}
