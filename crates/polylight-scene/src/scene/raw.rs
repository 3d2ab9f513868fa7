//! The file format exactly as written: serde structs, every key spanned so that validation can
//! name its line. Nothing here is checked beyond TOML types; see the sibling modules.

use super::exact;
use serde::Deserialize;
use toml::Spanned;

/// Optional spanned value.
type Opt<T> = Option<Spanned<T>>;

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    pub camera: Spanned<RawCamera>,
    #[serde(default)]
    pub material: Vec<Spanned<RawMaterial>>,
    #[serde(default)]
    pub object: Vec<Spanned<RawObject>>,
    #[serde(default)]
    pub light: Vec<Spanned<RawLight>>,
}

/// `[camera]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCamera {
    #[serde(deserialize_with = "exact::required")]
    pub position: Spanned<[f64; 3]>,
    #[serde(deserialize_with = "exact::required")]
    pub look_at: Spanned<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub up: Opt<[f64; 3]>,
    pub fov_y_deg: Spanned<f64>,
    pub exposure_ev: Opt<f64>,
}

/// `[[material]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMaterial {
    pub name: Spanned<String>,
    #[serde(deserialize_with = "exact::required")]
    pub base_color: Spanned<[f64; 3]>,
    pub roughness: Spanned<f64>,
    pub metallic: Opt<f64>,
}

/// The transform keys shared by objects and shape lights (not flattened: serde's flatten
/// would lose the spans).
pub(crate) struct RawTransform<'a> {
    pub translation: &'a Opt<[f64; 3]>,
    pub rotation_deg: &'a Opt<[f64; 3]>,
    pub scale: &'a Opt<[f64; 3]>,
}

/// `shape` of an `[[object]]`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawObjectShape {
    Plane,
    Box,
    Sphere,
    Gltf,
}

/// `[[object]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObject {
    pub shape: Spanned<RawObjectShape>,
    pub path: Opt<String>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub translation: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub rotation_deg: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub scale: Opt<[f64; 3]>,
    pub material: Opt<String>,
    pub emissive_lights: Opt<bool>,
}

impl RawObject {
    pub fn transform(&self) -> RawTransform<'_> {
        RawTransform { translation: &self.translation, rotation_deg: &self.rotation_deg, scale: &self.scale }
    }
}

/// `shape` of a `[[light]]`: the polygons, then the shape lights of `polylight::shape`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawLightShape {
    Rectangle,
    Triangle,
    Polygon,
    Tube,
    Disk,
    Ellipse,
    Sphere,
}

impl RawLightShape {
    /// Whether this is a shape light (not a polygon).
    pub fn is_shape_light(self) -> bool {
        matches!(self, Self::Tube | Self::Disk | Self::Ellipse | Self::Sphere)
    }
}

/// `[[light]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLight {
    #[serde(default, deserialize_with = "exact::optional_points")]
    pub vertices: Opt<Vec<Spanned<[f64; 3]>>>,
    pub shape: Opt<RawLightShape>,
    pub sides: Opt<i64>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub translation: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub rotation_deg: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub scale: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub color: Opt<[f64; 3]>,
    pub intensity: Spanned<f64>,
    pub two_sided: Opt<bool>,
    /// Textured quads only.
    pub texture: Opt<String>,
    /// Shape lights only (`polylight eval`'s names).
    #[serde(default, deserialize_with = "exact::optional")]
    pub p0: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub p1: Opt<[f64; 3]>,
    pub radius: Opt<f64>,
    pub caps: Opt<bool>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub center: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub normal: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub axis_u: Opt<[f64; 3]>,
    #[serde(default, deserialize_with = "exact::optional")]
    pub axis_v: Opt<[f64; 3]>,
}

impl RawLight {
    pub fn transform(&self) -> RawTransform<'_> {
        RawTransform { translation: &self.translation, rotation_deg: &self.rotation_deg, scale: &self.scale }
    }

    /// The span of each shape-light key that is present, by name.
    pub fn shape_keys(&self) -> Vec<(&'static str, std::ops::Range<usize>)> {
        let vectors = [
            ("p0", &self.p0),
            ("p1", &self.p1),
            ("center", &self.center),
            ("normal", &self.normal),
            ("axis_u", &self.axis_u),
            ("axis_v", &self.axis_v),
        ];
        let mut keys: Vec<_> = vectors.iter().filter_map(|(k, v)| v.as_ref().map(|v| (*k, v.span()))).collect();
        keys.extend(self.radius.as_ref().map(|r| ("radius", r.span())));
        keys.extend(self.caps.as_ref().map(|c| ("caps", c.span())));
        keys.sort_by_key(|(_, span)| span.start);
        keys
    }
}
