//! Primary rays of the scene's pinhole camera.

use crate::Camera;
use glam::DVec3;

/// A ray `origin + t dir`, `dir` of unit length, `t >= 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where it starts (world space).
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

impl Ray {
    /// The point at distance `t` along the ray.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// The rays of a pinhole camera through the centres of a `width x height` image.
///
/// With `f = forward`, `r = normalize(f x up)` and `u = r x f` (y-up world, right-handed), the
/// ray through pixel `(x, y)` (column from the left, row from the top) has direction
/// `normalize(f + sx r + sy u)`, where
/// `sx = (2 (x + 1/2) / width - 1) tan(fov_y / 2) width / height` and
/// `sy = (1 - 2 (y + 1/2) / height) tan(fov_y / 2)`: the vertical field of view spans the
/// image height and square pixels give the horizontal one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRays {
    origin: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    /// `tan(fov_y / 2)`.
    tan_half_fov: f64,
    width: u32,
    height: u32,
}

impl CameraRays {
    /// The rays of `camera` for a `width x height` image (both at least 1).
    #[must_use]
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let forward = camera.forward();
        // The scene validated that `up` is not parallel to the view direction.
        let right = forward.cross(camera.up).normalize();
        let up = right.cross(forward);
        let tan_half_fov = (camera.fov_y_deg.to_radians() * 0.5).tan();
        Self { origin: camera.position, forward, right, up, tan_half_fov, width: width.max(1), height: height.max(1) }
    }

    /// The ray through the centre of pixel `(x, y)`, row `y` counted from the top.
    #[must_use]
    pub fn ray(&self, x: u32, y: u32) -> Ray {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let sx = (2.0 * (f64::from(x) + 0.5) / w - 1.0) * self.tan_half_fov * (w / h);
        let sy = (1.0 - 2.0 * (f64::from(y) + 0.5) / h) * self.tan_half_fov;
        Ray { origin: self.origin, dir: (self.forward + self.right * sx + self.up * sy).normalize() }
    }

    /// The camera's origin (every ray starts there).
    #[must_use]
    pub fn origin(&self) -> DVec3 {
        self.origin
    }
}

/// [`CameraRays`] a row at a time: the directions of a whole image row as three f64 arrays,
/// bit for bit those of [`CameraRays::ray`] (the same operations in the same order) but with
/// the per-column part `forward + right sx` computed once per image instead of once per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct RayRows {
    rays: CameraRays,
    /// `forward + right sx` per column, x, y, z.
    columns: [Vec<f64>; 3],
}

impl RayRows {
    /// The rows of `rays`.
    #[must_use]
    pub fn new(rays: CameraRays) -> Self {
        let (w, h) = (f64::from(rays.width), f64::from(rays.height));
        let mut columns = [(); 3].map(|()| Vec::with_capacity(rays.width as usize));
        for x in 0..rays.width {
            let sx = (2.0 * (f64::from(x) + 0.5) / w - 1.0) * rays.tan_half_fov * (w / h);
            let c = rays.forward + rays.right * sx;
            for (column, c) in columns.iter_mut().zip(c.to_array()) {
                column.push(c);
            }
        }
        Self { rays, columns }
    }

    /// The rays' origin and camera.
    #[must_use]
    pub fn rays(&self) -> &CameraRays {
        &self.rays
    }

    /// The unit directions of pixels `0..width` of row `y` (`width` at most the image's) into
    /// `dir` (x, y, z; resized to `width`).
    #[inline(always)]
    pub fn row(&self, y: u32, width: u32, dir: &mut [Vec<f64>; 3]) {
        let h = f64::from(self.rays.height);
        let sy = (1.0 - 2.0 * (f64::from(y) + 0.5) / h) * self.rays.tan_half_fov;
        let up = self.rays.up * sy;
        let n = (width.min(self.rays.width)) as usize;
        for d in dir.iter_mut() {
            d.resize(n, 0.0);
        }
        let [cx, cy, cz] = &self.columns;
        let [dx, dy, dz] = dir;
        // Branch-free and in slices of one length, so the compiler vectorises it.
        let (cx, cy, cz, dx, dy, dz) = (&cx[..n], &cy[..n], &cz[..n], &mut dx[..n], &mut dy[..n], &mut dz[..n]);
        for i in 0..n {
            // `DVec3::normalize`: `v * (1 / sqrt(v . v))`, the dot as `(x x + y y) + z z`.
            let (x, y, z) = (cx[i] + up.x, cy[i] + up.y, cz[i] + up.z);
            let recip = 1.0 / (x * x + y * y + z * z).sqrt();
            (dx[i], dy[i], dz[i]) = (x * recip, y * recip, z * recip);
        }
    }
}
