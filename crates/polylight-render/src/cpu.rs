//! The CPU renderer: primary visibility by ray casting, then LTC shading of every light at the
//! hit point (no shadows: LTC integrates each whole light).
//!
//! At a hit with position `p`, unit normal `n` and material (diffuse colour `c_d`, Schlick
//! `f0`, GGX `alpha`), the view is `v = normalize(eye - p)` and the radiance toward the eye is
//!
//! `L = sum_lights L_e (c_d E + S)`, with
//! - `E = (1/pi) ∫_light max(0, L.z) dL`, the clipped form factor: the Lambertian BRDF `c_d/pi`
//!   integrated against the cosine gives `c_d E` for unit emitted radiance `L_e`;
//! - `S = I (f0 norm + (1 - f0) fresnel)` per channel, `I` the LTC integral of the table's lobe
//!   (light clipped to the horizon first) and `norm`, `fresnel` the table's albedo terms: the
//!   specular of [`polylight::shade()`], with the integral computed once for all three channels.
//!
//! Both are evaluated in the local frame `polylight::ShadingFrame::new(n, v)`, the light's
//! world vertices taken relative to `p`. A view at or below the horizon (`n.v <= 0`) shades to
//! black, as does a ray that hits nothing.

use crate::camera_ray::CameraRays;
use crate::hdr_image::HdrImage;
use crate::intersect::{Hit, SceneGeometry};
use crate::{Light, Scene};
use glam::DVec3;
use polylight::polygon::{MAX_VERTICES, form_factor};
use polylight::{LtcTable, Polygon, PolygonError, ShadingFrame, Sides, SpecularLobe};
use rayon::prelude::*;

/// A CPU-rendered image and what went wrong while making it.
#[derive(Clone, Debug, PartialEq)]
pub struct CpuRender {
    /// Linear HDR radiance.
    pub image: HdrImage,
    /// Pixels whose radiance was not finite, written as 0 (expected: none).
    pub non_finite_pixels: usize,
    /// (pixel, light) pairs whose light polygon failed [`Polygon::new`] relative to the shading
    /// point and so contributed 0 (expected: none; the scene validated every light).
    pub rejected_polygons: usize,
}

/// Radiance toward the eye at one hit point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointShading {
    /// Linear RGB radiance.
    pub radiance: DVec3,
    /// Lights skipped because their polygon failed [`Polygon::new`].
    pub rejected_polygons: usize,
}

/// Renders `scene` at `width x height` with the shipped GGX table, rows in parallel (rayon).
#[must_use]
pub fn render_cpu(scene: &Scene, width: u32, height: u32) -> CpuRender {
    let rays = CameraRays::new(&scene.camera, width, height);
    let geometry = SceneGeometry::new(scene);
    let table = LtcTable::ggx();
    let mut image = HdrImage::black(width, height);
    let (non_finite_pixels, rejected_polygons) = image
        .pixels
        .par_chunks_mut(width.max(1) as usize)
        .enumerate()
        .map(|(y, row)| {
            let mut counts = (0, 0);
            for (x, pixel) in row.iter_mut().enumerate() {
                let ray = rays.ray(x as u32, y as u32);
                let Some(hit) = geometry.intersect(&ray) else { continue };
                let shaded = shade_point(scene, table, &hit, ray.origin);
                counts.1 += shaded.rejected_polygons;
                let rgb = shaded.radiance.as_vec3().to_array();
                if rgb.iter().all(|c| c.is_finite()) {
                    *pixel = rgb;
                } else {
                    counts.0 += 1;
                }
            }
            counts
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    CpuRender { image, non_finite_pixels, rejected_polygons }
}

/// Shades `hit` as seen from `eye` by every light of `scene` (see the [module docs](self)).
#[must_use]
pub fn shade_point(scene: &Scene, table: &LtcTable, hit: &Hit, eye: DVec3) -> PointShading {
    let mut out = PointShading::default();
    let Ok(frame) = ShadingFrame::new(hit.normal, eye - hit.position) else { return out };
    let material = &scene.materials[hit.material];
    let (alpha, view) = (material.alpha(), frame.local_view());
    // The lobe depends on the view and material only: look it up once per point. `norm` and
    // `fresnel` are the albedos at f0 = 1 and f0 = 0.
    let lobe = SpecularLobe::new(table, alpha, 1.0, view);
    let (norm, fresnel) = (lobe.albedo, SpecularLobe::new(table, alpha, 0.0, view).albedo);
    let unit_lobe = SpecularLobe { albedo: 1.0, ..lobe };
    let f0 = material.f0();
    let specular_albedo = f0 * norm + (DVec3::ONE - f0) * fresnel;
    let diffuse_color = material.diffuse_color();
    for light in &scene.lights {
        match light_polygon(light, &frame, hit.position) {
            None => {}
            Some(Err(_)) => out.rejected_polygons += 1,
            Some(Ok((polygon, sides))) => {
                let integral = unit_lobe.integrate(&polygon, sides);
                let diffuse = form_factor(&polygon, sides);
                out.radiance += light.radiance() * (diffuse_color * diffuse + specular_albedo * integral);
            }
        }
    }
    out
}

/// `light` in the local frame of the shading point `position`: `None` where it contributes
/// exactly 0 without building the polygon (one-sided and seen from behind or edge-on, or
/// entirely below the horizon: the results `polylight` gives for these), else what
/// [`Polygon::new`] says (it may refuse, e.g. when rounding makes the polygon degenerate).
fn light_polygon(
    light: &Light,
    frame: &ShadingFrame,
    position: DVec3,
) -> Option<Result<(Polygon, Sides), PolygonError>> {
    let sides = if light.two_sided { Sides::Two } else { Sides::One };
    let mut local = [DVec3::ZERO; MAX_VERTICES];
    let n = light.vertices.len().min(MAX_VERTICES);
    for (l, v) in local.iter_mut().zip(&light.vertices) {
        *l = frame.to_local(*v - position);
    }
    let local = &local[..n];
    if local.iter().all(|v| v.z <= 0.0) {
        return None;
    }
    if sides == Sides::One && (position - light.vertices[0]).dot(light.normal()) <= 0.0 {
        return None;
    }
    Some(Polygon::new(local).map(|p| (p, sides)))
}
