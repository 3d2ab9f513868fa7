//! [`Material`]: the glTF metallic-roughness model.

use super::SceneError;
use super::raw::RawMaterial;
use super::source::Source;
use glam::DVec3;

/// `[[material]]`: glTF 2.0 metallic-roughness parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name objects refer to it by (unique in a scene).
    pub name: String,
    /// Linear base colour, each component in [0, 1].
    pub base_color: DVec3,
    /// Perceptual roughness in [0, 1]; `alpha = roughness^2`.
    pub roughness: f64,
    /// Metalness in [0, 1] (default 0).
    pub metallic: f64,
}

impl Material {
    /// Lambertian albedo: `base_color * (1 - metallic)`.
    #[must_use]
    pub fn diffuse_color(&self) -> DVec3 {
        self.base_color * (1.0 - self.metallic)
    }

    /// Specular reflectance at normal incidence: `mix(0.04, base_color, metallic)`.
    #[must_use]
    pub fn f0(&self) -> DVec3 {
        DVec3::splat(0.04).lerp(self.base_color, self.metallic)
    }

    /// The GGX parameter `roughness^2`, clamped to [`polylight::brdf::Ggx::ALPHA_MIN`].
    #[must_use]
    pub fn alpha(&self) -> f64 {
        (self.roughness * self.roughness).max(polylight::brdf::Ggx::ALPHA_MIN)
    }

    pub(crate) fn parse(src: &Source<'_>, raw: &RawMaterial, at: &str) -> Result<Self, SceneError> {
        let base_color = src.color(&raw.base_color, &format!("{at}.base_color"))?;
        if base_color.max_element() > 1.0 {
            return Err(src.error(
                raw.base_color.span(),
                format!("{at}.base_color"),
                format!("components must be in [0, 1], got {:?}", base_color.to_array()),
            ));
        }
        let roughness = src.in_range(&raw.roughness, &format!("{at}.roughness"), 0.0, 1.0)?;
        let metallic =
            raw.metallic.as_ref().map_or(Ok(0.0), |m| src.in_range(m, &format!("{at}.metallic"), 0.0, 1.0))?;
        Ok(Self { name: raw.name.get_ref().clone(), base_color, roughness, metallic })
    }
}
