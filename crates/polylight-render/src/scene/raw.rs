//! The file format exactly as written: serde structs, every key spanned so that validation can
//! name its line. Nothing here is checked beyond TOML types; see the sibling modules.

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
    pub position: Spanned<[f64; 3]>,
    pub look_at: Spanned<[f64; 3]>,
    pub up: Opt<[f64; 3]>,
    pub fov_y_deg: Spanned<f64>,
    pub exposure_ev: Opt<f64>,
}

/// `[[material]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMaterial {
    pub name: Spanned<String>,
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
    pub translation: Opt<[f64; 3]>,
    pub rotation_deg: Opt<[f64; 3]>,
    pub scale: Opt<[f64; 3]>,
    pub material: Opt<String>,
    pub emissive_lights: Opt<bool>,
}

impl RawObject {
    pub fn transform(&self) -> RawTransform<'_> {
        RawTransform { translation: &self.translation, rotation_deg: &self.rotation_deg, scale: &self.scale }
    }
}

/// `shape` of a `[[light]]`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawLightShape {
    Rectangle,
    Triangle,
    Polygon,
}

/// `[[light]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLight {
    pub vertices: Opt<Vec<Spanned<[f64; 3]>>>,
    pub shape: Opt<RawLightShape>,
    pub sides: Opt<i64>,
    pub translation: Opt<[f64; 3]>,
    pub rotation_deg: Opt<[f64; 3]>,
    pub scale: Opt<[f64; 3]>,
    pub color: Opt<[f64; 3]>,
    pub intensity: Spanned<f64>,
    pub two_sided: Opt<bool>,
}

impl RawLight {
    pub fn transform(&self) -> RawTransform<'_> {
        RawTransform { translation: &self.translation, rotation_deg: &self.rotation_deg, scale: &self.scale }
    }
}
