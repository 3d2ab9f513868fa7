//! Sphere lights in f64 lanes: `polylight::shape::sphere` four points at a time.

use super::ellipse::{any_orthonormal, ellipse_integrate};
use super::horizon::clipped_cap_form_factor;
use super::lanes64::{D, D3, M3};

/// `polylight::shape::Sphere::integrate` per lane (Heitz and Hill, "Real-Time Line- and
/// Disk-Light Shading with Linearly Transformed Cosines", SIGGRAPH 2017 course): from distance
/// `d > r` the sphere covers exactly the cone over its tangent circle, `sin sigma = r / d`,
/// shaded as that disk scaled by `1 / (d cos sigma)` (centre `cos sigma` along the centre's
/// direction, radius `sin sigma`, facing the point); 1 inside or touching. With `identity`
/// (the diffuse term, `M = I`) the disk's cone is the sphere's own circular cone, whose vector
/// form factor is `sin^2 sigma` along its axis, so its clipped cap is taken directly (what the
/// ellipse method computes for it, without the root find).
#[inline(always)]
#[must_use]
pub fn sphere_integrate(center: D3, radius: f64, m_inv: &M3, identity: bool) -> D {
    let r = D::splat(radius);
    let d = center.length();
    let outside = d.simd_gt(r);
    let d = outside.select(d, D::ONE + r);
    let sin_sigma = r / d;
    // (d - r)(d + r) avoids the cancellation of d^2 - r^2 near the surface.
    let cos_sigma = ((d - r) * (d + r)).sqrt() / d;
    let axis = center.scale(D::ONE / d);
    let value = if identity {
        // The core's disk first returns 0 where the disk lies wholly below the horizon: so
        // does the clipped cap (whole below), in rounding.
        clipped_cap_form_factor(axis.z, sin_sigma * sin_sigma)
    } else {
        let normal = axis.scale(-D::ONE);
        let u = any_orthonormal(normal);
        let v = normal.cross(u);
        ellipse_integrate(axis.scale(cos_sigma), u.scale(sin_sigma), v.scale(sin_sigma), false, m_inv)
    };
    outside.select(value, D::ONE)
}
