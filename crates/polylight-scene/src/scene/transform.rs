//! [`Transform`]: translation, Euler rotation and scale of an object or a shape light.

use super::SceneError;
use super::raw::RawTransform;
use super::source::Source;
use glam::{DAffine3, DMat3, DVec3};

/// `world = translation + R * (scale * local)` with `R = Rz * Ry * Rx`: scale first, then
/// rotate about the fixed x, y and z axes in that order (angles in degrees, right-handed),
/// then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// `translation` (default 0).
    pub translation: DVec3,
    /// `rotation_deg`: Euler angles about x, y, z in degrees (default 0).
    pub rotation_deg: DVec3,
    /// `scale` per local axis (default 1); no component may be 0.
    pub scale: DVec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self { translation: DVec3::ZERO, rotation_deg: DVec3::ZERO, scale: DVec3::ONE }
    }
}

impl Transform {
    /// The rotation `Rz * Ry * Rx`.
    #[must_use]
    pub fn rotation(&self) -> DMat3 {
        let r = self.rotation_deg * (std::f64::consts::PI / 180.0);
        DMat3::from_rotation_z(r.z) * DMat3::from_rotation_y(r.y) * DMat3::from_rotation_x(r.x)
    }

    /// Local to world.
    #[must_use]
    pub fn matrix(&self) -> DAffine3 {
        DAffine3::from_mat3_translation(self.rotation() * DMat3::from_diagonal(self.scale), self.translation)
    }

    pub(crate) fn parse(src: &Source<'_>, raw: RawTransform<'_>, at: &str) -> Result<Self, SceneError> {
        let mut t = Self::default();
        if let Some(v) = raw.translation {
            t.translation = src.vec3(v, &format!("{at}.translation"))?;
        }
        if let Some(v) = raw.rotation_deg {
            t.rotation_deg = src.vec3(v, &format!("{at}.rotation_deg"))?;
        }
        if let Some(v) = raw.scale {
            let field = format!("{at}.scale");
            t.scale = src.vec3(v, &field)?;
            if t.scale.abs().min_element() == 0.0 {
                return Err(src.error(v.span(), field, "scale components must be non-zero"));
            }
        }
        Ok(t)
    }
}
