//! [`Camera`]: a pinhole camera.

use super::SceneError;
use super::raw::RawCamera;
use super::source::Source;
use glam::DVec3;
use toml::Spanned;

/// `[camera]`: a pinhole camera looking from `position` at `look_at`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub position: DVec3,
    /// The point at the centre of the image.
    pub look_at: DVec3,
    /// Up direction (default +y); not parallel to the view direction, need not be
    /// perpendicular to it.
    pub up: DVec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f64,
    /// Exposure compensation in stops (EV, default 0): radiance is multiplied by
    /// `2^exposure_ev` before tonemapping.
    pub exposure_ev: f64,
}

impl Camera {
    /// Unit view direction.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        (self.look_at - self.position).normalize()
    }

    pub(crate) fn parse(src: &Source<'_>, raw: &Spanned<RawCamera>) -> Result<Self, SceneError> {
        let c = raw.get_ref();
        let position = src.vec3(&c.position, "camera.position")?;
        let look_at = src.vec3(&c.look_at, "camera.look_at")?;
        let up = c.up.as_ref().map_or(Ok(DVec3::Y), |u| src.vec3(u, "camera.up"))?;
        let fov_y_deg = src.finite(&c.fov_y_deg, "camera.fov_y_deg")?;
        if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(src.error(
                c.fov_y_deg.span(),
                "camera.fov_y_deg",
                format!("must be in (0, 180) degrees, got {fov_y_deg}"),
            ));
        }
        let exposure_ev = c.exposure_ev.as_ref().map_or(Ok(0.0), |e| src.finite(e, "camera.exposure_ev"))?;
        let forward = look_at - position;
        if forward.length() <= 1e-9 * position.length().max(1.0) {
            return Err(src.error(c.look_at.span(), "camera.look_at", "must differ from camera.position"));
        }
        if forward.normalize().cross(up.normalize_or_zero()).length() < 1e-6 {
            let span = c.up.as_ref().map_or(raw.span(), Spanned::span);
            return Err(src.error(span, "camera.up", "must be non-zero and not parallel to the view direction"));
        }
        Ok(Self { position, look_at, up, fov_y_deg, exposure_ev })
    }
}
