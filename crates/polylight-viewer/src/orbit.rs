//! Orbit, pan and zoom of a [`Camera`] about its `look_at` point.
//!
//! The scene camera itself is the state (no separate yaw/pitch): an untouched view renders
//! exactly the scene file's camera, and the saved scene holds exactly what is shown.

use glam::{DQuat, DVec3};
use polylight_render::Camera;

/// Radians of orbit per pixel of mouse motion (a 600-pixel drag is about half a turn).
pub const ORBIT_RADIANS_PER_PIXEL: f64 = 0.005;
/// Distance factor per scroll step: `exp(-ZOOM_PER_STEP)` closer per step toward `look_at`.
pub const ZOOM_PER_STEP: f64 = 0.1;
/// The pitch limit away from the up axis (radians): keeps `up` and the view direction from
/// becoming parallel, which the scene format forbids.
pub const POLE_MARGIN: f64 = 0.02;
/// Closest the eye may come to `look_at`, relative to the current distance scale of 1 m.
const MIN_DISTANCE: f64 = 1e-3;

/// An orbiting camera: the current [`Camera`] and the one [`OrbitCamera::reset`] returns to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// What is rendered.
    pub camera: Camera,
    home: Camera,
}

impl OrbitCamera {
    /// Starts at (and resets to) `camera`.
    #[must_use]
    pub fn new(camera: Camera) -> Self {
        Self { camera, home: camera }
    }

    /// Back to the camera given to [`OrbitCamera::new`].
    pub fn reset(&mut self) {
        self.camera = self.home;
    }

    /// The unit up axis the orbit turns about (the camera's `up`, normalised).
    fn axis(&self) -> DVec3 {
        self.camera.up.normalize()
    }

    /// Turns the eye about `look_at`: `dx` pixels about the up axis (a drag to the right
    /// moves the eye to the left, so the scene appears to turn with the mouse), `dy` pixels
    /// about the camera's right axis, stopping [`POLE_MARGIN`] short of the poles.
    pub fn orbit(&mut self, dx: f64, dy: f64) {
        let axis = self.axis();
        let offset = self.camera.position - self.camera.look_at;
        let yawed = DQuat::from_axis_angle(axis, -dx * ORBIT_RADIANS_PER_PIXEL) * offset;
        // Angle between the offset and the up axis, kept inside (margin, pi - margin).
        let polar = yawed.normalize().dot(axis).clamp(-1.0, 1.0).acos();
        let target = (polar - dy * ORBIT_RADIANS_PER_PIXEL).clamp(POLE_MARGIN, std::f64::consts::PI - POLE_MARGIN);
        let right = axis.cross(yawed).try_normalize().unwrap_or_else(|| axis.any_orthonormal_vector());
        // A rotation by +a about `right = axis x offset` adds a to the polar angle.
        let pitched = DQuat::from_axis_angle(right, target - polar) * yawed;
        self.camera.position = self.camera.look_at + pitched;
    }

    /// Slides eye and `look_at` in the image plane so that the point at `look_at`'s depth
    /// follows the mouse: `dx`, `dy` pixels in a view `height` pixels high.
    pub fn pan(&mut self, dx: f64, dy: f64, height: f64) {
        let (right, up) = self.basis();
        let distance = (self.camera.position - self.camera.look_at).length();
        // One pixel spans 2 d tan(fov/2) / height metres at the look_at depth.
        let metres_per_pixel = 2.0 * distance * (self.camera.fov_y_deg.to_radians() * 0.5).tan() / height.max(1.0);
        let shift = (-dx * right + dy * up) * metres_per_pixel;
        self.camera.position += shift;
        self.camera.look_at += shift;
    }

    /// Moves the eye toward `look_at` by `exp(-steps ZOOM_PER_STEP)` (negative steps move
    /// away), never closer than 1 mm.
    pub fn zoom(&mut self, steps: f64) {
        let offset = self.camera.position - self.camera.look_at;
        let distance = offset.length();
        let new_distance = (distance * (-steps * ZOOM_PER_STEP).exp()).max(MIN_DISTANCE);
        self.camera.position = self.camera.look_at + offset * (new_distance / distance);
    }

    /// `(right, up)` of the image plane, as `polylight_render::CameraRays` builds them.
    #[must_use]
    pub fn basis(&self) -> (DVec3, DVec3) {
        let forward = self.camera.forward();
        let right = forward.cross(self.camera.up).normalize();
        (right, right.cross(forward))
    }

    /// The unit ray direction through framebuffer point `(x, y)` (pixels, y down; pixel
    /// centres at `+0.5`) of a `width x height` view: `CameraRays::ray`'s formula.
    #[must_use]
    pub fn ray_direction(&self, x: f64, y: f64, width: f64, height: f64) -> DVec3 {
        let (right, up) = self.basis();
        let t = (self.camera.fov_y_deg.to_radians() * 0.5).tan();
        let sx = (2.0 * x / width - 1.0) * t * (width / height);
        let sy = (1.0 - 2.0 * y / height) * t;
        (self.camera.forward() + right * sx + up * sy).normalize()
    }

    /// Where world point `p` lands in a `width x height` view (pixels, y down), or `None`
    /// behind the eye: the inverse of [`OrbitCamera::ray_direction`].
    #[must_use]
    pub fn project(&self, p: DVec3, width: f64, height: f64) -> Option<(f64, f64)> {
        let (right, up) = self.basis();
        let d = p - self.camera.position;
        let depth = d.dot(self.camera.forward());
        if depth <= 1e-9 {
            return None;
        }
        let t = (self.camera.fov_y_deg.to_radians() * 0.5).tan();
        let sx = d.dot(right) / depth;
        let sy = d.dot(up) / depth;
        Some(((sx / (t * width / height) + 1.0) * 0.5 * width, (1.0 - sy / t) * 0.5 * height))
    }
}
