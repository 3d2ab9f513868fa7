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

use crate::Scene;
use crate::camera_ray::CameraRays;
use crate::hdr_image::HdrImage;
use crate::intersect::{Hit, SceneGeometry};
use crate::simd::{GBuffer, KernelLight, MaterialTables, shade_gbuffer};
use glam::DVec3;
use polylight::polygon::form_factor;
use polylight::{LtcTable, ShadingFrame, Sides, SpecularLobe};
use rayon::prelude::*;

/// A CPU-rendered image and what went wrong while making it.
#[derive(Clone, Debug, PartialEq)]
pub struct CpuRender {
    /// Linear HDR radiance.
    pub image: HdrImage,
    /// Pixels whose radiance was not finite, written as 0 (expected: none).
    pub non_finite_pixels: usize,
}

/// Renders `scene` at `width x height` with the shipped GGX table, rows in parallel (rayon):
/// each row's primary visibility fills a G-buffer ([`visibility_row`]), which the f32 SIMD
/// kernel ([`crate::simd::shade_gbuffer`]) shades while it is still in cache. The kernel
/// computes [`shade_point`] in f32 (see [`crate::simd`] for how close it is).
#[must_use]
pub fn render_cpu(scene: &Scene, width: u32, height: u32) -> CpuRender {
    let rays = CameraRays::new(&scene.camera, width, height);
    let geometry = SceneGeometry::new(scene);
    let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
    let lights: Vec<KernelLight> = scene.lights.iter().map(|l| KernelLight::new(l, scene.camera.position)).collect();
    let mut image = HdrImage::black(width, height);
    let row_len = width.max(1) as usize;
    let non_finite_pixels = image
        .pixels
        .par_chunks_mut(row_len)
        .enumerate()
        .map_init(
            || GBuffer::with_capacity(row_len),
            |gbuffer, (y, row)| {
                visibility_row(&geometry, &rays, scene.camera.position, y as u32, row.len() as u32, gbuffer);
                shade_gbuffer(gbuffer, &tables, &lights, row)
            },
        )
        .sum();
    CpuRender { image, non_finite_pixels }
}

/// Primary visibility of image row `y` (pixels `0..width`): casts the pixel-centre rays and
/// writes the hits, relative to `eye`, into `gbuffer` (cleared first, padded after).
pub fn visibility_row(
    geometry: &SceneGeometry,
    rays: &CameraRays,
    eye: DVec3,
    y: u32,
    width: u32,
    gbuffer: &mut GBuffer,
) {
    gbuffer.clear();
    for x in 0..width {
        let ray = rays.ray(x, y);
        gbuffer.push(geometry.intersect(&ray).as_ref(), eye);
    }
    gbuffer.pad();
}

/// The scalar f64 renderer: [`shade_point`] at every pixel, rows in parallel. The reference
/// that [`render_cpu`]'s kernel is tested against, and the baseline of its benchmark.
#[must_use]
pub fn render_cpu_scalar(scene: &Scene, width: u32, height: u32) -> CpuRender {
    let rays = CameraRays::new(&scene.camera, width, height);
    let geometry = SceneGeometry::new(scene);
    let table = LtcTable::ggx();
    let mut image = HdrImage::black(width, height);
    let non_finite_pixels = image
        .pixels
        .par_chunks_mut(width.max(1) as usize)
        .enumerate()
        .map(|(y, row)| {
            let mut non_finite = 0;
            for (x, pixel) in row.iter_mut().enumerate() {
                let ray = rays.ray(x as u32, y as u32);
                let Some(hit) = geometry.intersect(&ray) else { continue };
                let rgb = shade_point(scene, table, &hit, ray.origin).as_vec3().to_array();
                if rgb.iter().all(|c| c.is_finite()) {
                    *pixel = rgb;
                } else {
                    non_finite += 1;
                }
            }
            non_finite
        })
        .sum();
    CpuRender { image, non_finite_pixels }
}

/// Linear RGB radiance toward `eye` at `hit` from every light of `scene` (see the
/// [module docs](self)).
#[must_use]
pub fn shade_point(scene: &Scene, table: &LtcTable, hit: &Hit, eye: DVec3) -> DVec3 {
    let mut radiance = DVec3::ZERO;
    let Ok(frame) = ShadingFrame::new(hit.normal, eye - hit.position) else { return radiance };
    let material = &scene.materials[hit.material];
    // The lobe depends on the view and material only: one lookup per point, whose `norm` and
    // `fresnel` give the specular albedo per colour channel.
    let (lobe, entry) = SpecularLobe::unit(table, material.alpha(), frame.local_view());
    let (norm, fresnel) = (f64::from(entry.norm), f64::from(entry.fresnel));
    let f0 = material.f0();
    let specular_albedo = f0 * norm + (DVec3::ONE - f0) * fresnel;
    let diffuse_color = material.diffuse_color();
    let to_local = frame.to_local_matrix();
    for light in &scene.lights {
        let sides = if light.two_sided { Sides::Two } else { Sides::One };
        // One-sided and seen from behind or edge-on: exactly 0, as polylight gives.
        if sides == Sides::One && (hit.position - light.vertices[0]).dot(light.normal()) <= 0.0 {
            continue;
        }
        let polygon = light.polygon.relative_to(hit.position, to_local);
        // Entirely below the horizon: exactly 0 too.
        if polygon.vertices().iter().all(|v| v.z <= 0.0) {
            continue;
        }
        let integral = lobe.integrate(&polygon, sides);
        let diffuse = form_factor(&polygon, sides);
        radiance += light.radiance() * (diffuse_color * diffuse + specular_albedo * integral);
    }
    radiance
}
