//! The ground-truth renderer: Monte Carlo direct lighting from every light (polygons, textured
//! quads and shape lights), against which the LTC renderers are measured.
//!
//! - **Same pixels as the LTC renderer.** One primary ray per pixel through its centre
//!   ([`CameraRays`], [`SceneGeometry::intersect`]), so every hit point, normal and material is
//!   the one [`crate::render_cpu`] shades; only the light integral differs.
//! - **Same materials,** computed independently: Lambert `c_d / pi` plus GGX
//!   `D G2 F / (4 V.z L.z)` with the height-correlated Smith `G2` and Schlick's Fresnel per
//!   channel, all from [`polylight_reference::ggx`] (not the core crate's GGX), and each light
//!   clipped to the point's horizon, triangulated and area-sampled by
//!   [`polylight_reference::PreparedLight`]. Emission is `color * intensity`, one- or two-sided
//!   as the scene says. A textured quad's emission is that times its original image, unfiltered
//!   (bilinear between texel centres, [`polylight_reference::TextureImage`]), where the sample's
//!   direction meets it. Shape lights (tubes, disks, ellipses, spheres) are sampled and hit by
//!   [`polylight_reference::shapes::Prepared`] (area or cone sampling, ray-shape hits).
//! - **Estimator.** Per pixel, per light, per sample: a cosine sample, a visible-normal sample
//!   and a light sample combined by the balance heuristic (`estimator.rs` has the details).
//!   The pixel's sample is the sum over lights.
//! - **Visibility.** Without [`ReferenceSettings::shadows`] (the default) lights are never
//!   occluded, which is what LTC computes: the difference to an LTC render is then the LTC
//!   approximation alone. With it, every light sample casts a shadow ray
//!   ([`SceneGeometry::intersect`]) and counts only if nothing is hit before the light.
//! - **Progressive and deterministic.** [`ReferenceRenderer::pass`] adds samples to every
//!   pixel's running mean and variance (Welford per channel); the output carries the mean and
//!   the variance of the mean. Each pixel of each pass has its own generator seeded from
//!   `(seed, pass index, pixel index)`, so an image depends on the seed and the pass sizes,
//!   never on the thread count. Rows run in parallel (rayon).

mod accumulator;
mod estimator;
mod exr_file;

pub use exr_file::{VARIANCE_PREFIX, write_reference_exr};

use crate::camera_ray::{CameraRays, Ray};
use crate::hdr_image::HdrImage;
use crate::intersect::SceneGeometry;
use crate::{Hit, Scene};
use accumulator::RgbAccumulator;
use estimator::{LocalLight, ShadingPoint, iteration};
use glam::{DMat3, DVec3};
use polylight_reference::shapes::Prepared;
use polylight_reference::{PreparedLight, TextureImage};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use rayon::prelude::*;
use std::sync::Arc;

/// Which part of the reflected light to estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Terms {
    /// Diffuse plus specular: what the renderers draw.
    #[default]
    All,
    /// The Lambertian term only.
    Diffuse,
    /// The GGX term only.
    Specular,
}

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReferenceSettings {
    /// Image width in pixels (at least 1).
    pub width: u32,
    /// Image height in pixels (at least 1).
    pub height: u32,
    /// Samples per pixel in all (at least 2, for a variance). One sample is one MIS iteration
    /// per light.
    pub samples_per_pixel: u32,
    /// Samples per pixel of each pass of [`render_reference`] (the last pass takes the rest).
    pub samples_per_pass: u32,
    /// Cast shadow rays (default false: no occlusion, like LTC).
    pub shadows: bool,
    /// Seed of every pixel's generator.
    pub seed: u64,
    /// The terms to estimate.
    pub terms: Terms,
}

impl Default for ReferenceSettings {
    /// 1280x720 like `polylight render`, 256 samples per pixel in passes of 16, no shadows,
    /// seed 0, all terms.
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            samples_per_pixel: 256,
            samples_per_pass: 16,
            shadows: false,
            seed: 0,
            terms: Terms::All,
        }
    }
}

/// Why a reference render could not start.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceRenderError {
    /// Width or height is 0.
    #[error("the image must be at least 1x1 pixels, got {width}x{height}")]
    EmptyImage {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// Fewer than 2 samples per pixel: no variance can be estimated.
    #[error("samples per pixel must be at least 2 (for a variance), got {0}")]
    TooFewSamples(u32),
    /// A pass of 0 samples.
    #[error("samples per pass must be at least 1")]
    EmptyPass,
    /// The reference crate rejected a light's polygon.
    #[error("light[{index}]: {source}")]
    Light {
        /// Index into [`Scene::lights`].
        index: usize,
        /// The reference crate's reason.
        source: polylight_reference::ReferenceError,
    },
    /// The reference crate rejected a shape light.
    #[error("shape light {index}: {source}")]
    ShapeLight {
        /// Index into [`Scene::shape_lights`].
        index: usize,
        /// The reference crate's reason.
        source: polylight_reference::ReferenceError,
    },
    /// The reference crate rejected a textured light's image.
    #[error("light[{index}].texture: {message}")]
    Texture {
        /// Index into [`Scene::lights`].
        index: usize,
        /// The reference crate's reason.
        message: String,
    },
}

/// A finished (or partial) reference render.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceRender {
    /// Mean linear radiance per pixel.
    pub mean: HdrImage,
    /// Per-pixel, per-channel variance of [`Self::mean`] (`s^2 / n`): its standard error
    /// squared.
    pub variance: HdrImage,
    /// Samples every pixel holds.
    pub samples_per_pixel: u32,
    /// Samples whose value was not finite, counted as 0 (expected: none).
    pub non_finite_samples: u64,
    /// Pixel-light pairs the reference crate could not prepare, skipped (expected: none; the
    /// lights were validated when the renderer was made).
    pub light_failures: u64,
}

impl ReferenceRender {
    /// The mean relative standard error: over the pixels whose luminance exceeds
    /// `SIGNIFICANT_FRACTION` (1%) of the image's mean luminance, the mean over R, G, B of
    /// `stderr / max(mean, eps)` with `eps = 1e-3 x` the mean luminance (the floor
    /// `polylight compare` uses). 0 for a black image.
    #[must_use]
    pub fn mean_relative_stderr(&self) -> f64 {
        let average = mean_luminance(&self.mean);
        let eps = 1e-3 * average;
        let (sum, count) = self
            .mean
            .pixels
            .iter()
            .zip(&self.variance.pixels)
            .filter(|(m, _)| luminance(m) > SIGNIFICANT_FRACTION * average && average > 0.0)
            .map(|(m, v)| (0..3).map(|c| f64::from(v[c]).sqrt() / f64::from(m[c]).max(eps)).sum::<f64>() / 3.0)
            .fold((0.0, 0usize), |(s, n), r| (s + r, n + 1));
        if count == 0 { 0.0 } else { sum / count as f64 }
    }
}

/// Pixels below this fraction of the mean luminance are left out of
/// [`ReferenceRender::mean_relative_stderr`]: relative errors of nearly black pixels say
/// nothing about the image.
pub const SIGNIFICANT_FRACTION: f64 = 0.01;

/// Rec. 709 luminance of linear RGB.
#[must_use]
pub fn luminance(rgb: &[f32; 3]) -> f64 {
    0.2126 * f64::from(rgb[0]) + 0.7152 * f64::from(rgb[1]) + 0.0722 * f64::from(rgb[2])
}

/// Mean [`luminance`] of an image (0 when empty).
#[must_use]
pub fn mean_luminance(image: &HdrImage) -> f64 {
    image.pixels.iter().map(luminance).sum::<f64>() / image.pixels.len().max(1) as f64
}

/// Progress after a pass, for [`render_reference`]'s callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PassProgress {
    /// Passes done (1 after the first).
    pub pass: u32,
    /// Passes in all.
    pub passes: u32,
    /// Samples per pixel done.
    pub samples_per_pixel: u32,
    /// Samples per pixel in all.
    pub total_samples_per_pixel: u32,
}

/// Renders `settings.samples_per_pixel` samples per pixel in passes of
/// `settings.samples_per_pass`, calling `progress` after each pass.
pub fn render_reference(
    scene: &Scene,
    settings: &ReferenceSettings,
    mut progress: impl FnMut(&PassProgress),
) -> Result<ReferenceRender, ReferenceRenderError> {
    let mut renderer = ReferenceRenderer::new(scene, settings)?;
    let total = settings.samples_per_pixel;
    let per_pass = settings.samples_per_pass;
    let passes = total.div_ceil(per_pass);
    for pass in 1..=passes {
        renderer.pass(per_pass.min(total - renderer.samples_per_pixel()));
        progress(&PassProgress {
            pass,
            passes,
            samples_per_pixel: renderer.samples_per_pixel(),
            total_samples_per_pixel: total,
        });
    }
    Ok(renderer.result())
}

/// The progressive renderer: a running mean and variance per pixel, refined pass by pass.
#[derive(Debug)]
pub struct ReferenceRenderer<'a> {
    scene: &'a Scene,
    settings: ReferenceSettings,
    geometry: SceneGeometry,
    rays: CameraRays,
    pixels: Vec<RgbAccumulator>,
    /// Each polygon light's unfiltered texture (textured quads), by index.
    textures: Vec<Option<Arc<TextureImage>>>,
    passes: u64,
    samples: u32,
    non_finite_samples: u64,
    light_failures: u64,
}

impl<'a> ReferenceRenderer<'a> {
    /// Checks the settings and every light (with the reference crate's own polygon
    /// validation) and prepares a black image.
    pub fn new(scene: &'a Scene, settings: &ReferenceSettings) -> Result<Self, ReferenceRenderError> {
        let (width, height) = (settings.width, settings.height);
        if width == 0 || height == 0 {
            return Err(ReferenceRenderError::EmptyImage { width, height });
        }
        if settings.samples_per_pixel < 2 {
            return Err(ReferenceRenderError::TooFewSamples(settings.samples_per_pixel));
        }
        if settings.samples_per_pass == 0 {
            return Err(ReferenceRenderError::EmptyPass);
        }
        for (index, light) in scene.lights.iter().enumerate() {
            // Seen from a point off its plane, two-sided, so that only an invalid polygon fails.
            let centre = light.vertices.iter().sum::<DVec3>() / light.vertices.len() as f64;
            let size = light.vertices.iter().map(|v| (*v - centre).length()).fold(0.0, f64::max);
            let eye = centre + light.normal() * size.max(1.0);
            let local: Vec<DVec3> = light.vertices.iter().map(|v| *v - eye).collect();
            PreparedLight::new(&local, true).map_err(|source| ReferenceRenderError::Light { index, source })?;
        }
        let textures = scene
            .lights
            .iter()
            .enumerate()
            .map(|(index, light)| {
                let Some(texture) = &light.texture else { return Ok(None) };
                let (w, h, texels) = texture.unfiltered();
                let image = TextureImage::new(w, h, texels)
                    .map_err(|e| ReferenceRenderError::Texture { index, message: e.to_string() })?;
                Ok(Some(Arc::new(image)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (index, light) in scene.shape_lights.iter().enumerate() {
            // Seen from a point far from it, so that only an invalid shape fails.
            let shape = reference_shape(&light.shape, DVec3::splat(1e3), DMat3::IDENTITY);
            Prepared::new(&shape).map_err(|source| ReferenceRenderError::ShapeLight { index, source })?;
        }
        Ok(Self {
            textures,
            scene,
            settings: *settings,
            geometry: SceneGeometry::new(scene),
            rays: CameraRays::new(&scene.camera, width, height),
            pixels: vec![RgbAccumulator::default(); width as usize * height as usize],
            passes: 0,
            samples: 0,
            non_finite_samples: 0,
            light_failures: 0,
        })
    }

    /// Samples per pixel so far.
    #[must_use]
    pub fn samples_per_pixel(&self) -> u32 {
        self.samples
    }

    /// Adds `samples` samples to every pixel (rows in parallel).
    pub fn pass(&mut self, samples: u32) {
        if samples == 0 {
            return;
        }
        let width = self.settings.width as usize;
        let pass = self.passes;
        // Taken out for the pass so the rows can borrow the rest of `self`.
        let mut pixels = std::mem::take(&mut self.pixels);
        let this = &*self;
        let (non_finite, failures) = pixels
            .par_chunks_mut(width)
            .enumerate()
            .map(|(y, row)| {
                let mut counts = (0, 0);
                for (x, pixel) in row.iter_mut().enumerate() {
                    let index = (x + y * width) as u64;
                    let c = this.pixel(x as u32, y as u32, pixel_seed(this.settings.seed, pass, index), samples, pixel);
                    counts = (counts.0 + c.0, counts.1 + c.1);
                }
                counts
            })
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        self.pixels = pixels;
        self.non_finite_samples += non_finite;
        self.light_failures += failures;
        self.passes += 1;
        self.samples += samples;
    }

    /// Adds `samples` samples to pixel `(x, y)`; returns (non-finite samples, light failures).
    fn pixel(&self, x: u32, y: u32, seed: u64, samples: u32, acc: &mut RgbAccumulator) -> (u64, u64) {
        let ray = self.rays.ray(x, y);
        let Some(hit) = self.geometry.intersect(&ray) else {
            acc.push_zeros(u64::from(samples));
            return (0, 0);
        };
        let Some(point) = self.shading_point(&hit, ray.origin) else {
            acc.push_zeros(u64::from(samples));
            return (0, 0);
        };
        let mut failures = 0;
        let mut lights = Vec::with_capacity(self.scene.lights.len() + self.scene.shape_lights.len());
        for (light, texture) in self.scene.lights.iter().zip(&self.textures) {
            let local: Vec<DVec3> = light.vertices.iter().map(|v| point.local(*v - point.position)).collect();
            match PreparedLight::new(&local, light.two_sided) {
                Ok(Some(prepared)) => {
                    let normal = point.local(light.normal());
                    match LocalLight::polygon(prepared, &local, normal, light.radiance(), texture.clone()) {
                        Ok(local_light) => lights.push(local_light),
                        Err(_) => failures += 1,
                    }
                }
                Ok(None) => {}
                Err(_) => failures += 1,
            }
        }
        let rotation = DMat3::from_cols(point.axes[0], point.axes[1], point.axes[2]).transpose();
        for light in &self.scene.shape_lights {
            let shape = reference_shape(&light.shape, point.position, rotation);
            match Prepared::new(&shape) {
                Ok(Some(prepared)) => lights.push(LocalLight::shape(prepared, shape, light.radiance())),
                Ok(None) => {}
                Err(_) => failures += 1,
            }
        }
        if lights.is_empty() {
            acc.push_zeros(u64::from(samples));
            return (0, failures);
        }
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut non_finite = 0;
        let terms = self.settings.terms;
        for _ in 0..samples {
            let mut value = DVec3::ZERO;
            for light in &lights {
                let c = if self.settings.shadows {
                    iteration(&point, light, terms, &mut rng, &|l, d| self.unoccluded(&point, l, d))
                } else {
                    iteration(&point, light, terms, &mut rng, &|_, _| true)
                };
                value += c.diffuse + c.specular;
            }
            if value.is_finite() {
                acc.push(value);
            } else {
                non_finite += 1;
                acc.push(DVec3::ZERO);
            }
        }
        (non_finite, failures)
    }

    /// The local frame and material at `hit`, seen from `eye`.
    fn shading_point(&self, hit: &Hit, eye: DVec3) -> Option<ShadingPoint> {
        let material = &self.scene.materials[hit.material];
        ShadingPoint::new(hit.position, hit.normal, eye, material.alpha(), material.f0(), material.diffuse_color())
    }

    /// Whether nothing lies between `point` and the light at `distance` along the local
    /// direction `l`. The ray starts a hair above the surface (its direction is above the
    /// horizon) so the surface itself is not hit, and hits within a relative hair of the
    /// light's plane do not count (a light resting on a surface is not occluded by it).
    fn unoccluded(&self, point: &ShadingPoint, l: DVec3, distance: f64) -> bool {
        let scale = 1.0 + point.position.abs().max_element();
        let origin = point.position + point.axes[2] * (SHADOW_OFFSET * scale);
        let ray = Ray { origin, dir: point.world(l) };
        self.geometry.intersect(&ray).is_none_or(|h| h.t >= distance * (1.0 - SHADOW_OFFSET) - SHADOW_OFFSET * scale)
    }

    /// The image so far.
    #[must_use]
    pub fn result(&self) -> ReferenceRender {
        let (w, h) = (self.settings.width, self.settings.height);
        let to_f32 = |v: DVec3| v.as_vec3().to_array();
        ReferenceRender {
            mean: HdrImage { width: w, height: h, pixels: self.pixels.iter().map(|p| to_f32(p.mean())).collect() },
            variance: HdrImage {
                width: w,
                height: h,
                pixels: self.pixels.iter().map(|p| to_f32(p.variance_of_mean())).collect(),
            },
            samples_per_pixel: self.samples,
            non_finite_samples: self.non_finite_samples,
            light_failures: self.light_failures,
        }
    }
}

/// The reference crate's description of a scene's shape light (the same surface, only its
/// parameters copied), after the rigid motion `p -> rotation (p - origin)`.
fn reference_shape(
    shape: &polylight::shape::Shape,
    origin: DVec3,
    rotation: DMat3,
) -> polylight_reference::ReferenceShape {
    use polylight::shape::Shape as Core;
    use polylight_reference::ReferenceShape as Ref;
    let point = |p: DVec3| rotation * (p - origin);
    match shape {
        Core::Tube(t) => Ref::Tube { p0: point(t.p0()), p1: point(t.p1()), radius: t.radius(), caps: t.caps() },
        Core::Ellipse(e) => Ref::Ellipse {
            center: point(e.center()),
            axis_u: rotation * e.axis_u(),
            axis_v: rotation * e.axis_v(),
            two_sided: e.sides() == polylight::Sides::Two,
        },
        Core::Sphere(s) => Ref::Sphere { center: point(s.center()), radius: s.radius() },
    }
}

/// Shadow-ray offsets, relative to the scene's scale: far above f64 rounding of positions
/// (1e-16 relative) and far below any feature of a scene.
const SHADOW_OFFSET: f64 = 1e-7;

/// The generator seed of pixel `index` in pass `pass`: SplitMix64's finaliser (Steele, Lea,
/// Flood, "Fast Splittable Pseudorandom Number Generators", OOPSLA 2014) applied in turn, so
/// nearby pixels and passes get unrelated streams.
fn pixel_seed(seed: u64, pass: u64, index: u64) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    mix(mix(mix(seed) ^ pass) ^ index)
}
