//! One shading point, one light, one iteration: the multiple-importance-sampled estimate of the
//! direct light it reflects toward the eye.
//!
//! The integrand at a point with diffuse colour `c_d`, Schlick `f0` (per channel) and GGX
//! `alpha`, for a light of radiance `L_e` (for a textured quad `L_e` times the unfiltered
//! texture where the direction meets it) is
//! `L_e (c_d max(0, L.z) / pi + D G2 / (4 V.z) F(V.H)) V(L)` over the light's solid angle, with
//! `V(L)` the visibility (1 without shadows). Each term is estimated the way
//! `polylight_reference` estimates it for one polygon (its `diffuse_mis` and `specular_mis`):
//! one sample of the BRDF-side technique (cosine for the diffuse term, visible normals for the
//! specular one) and one uniform area sample of the light clipped to the horizon (for shape
//! lights the light technique of `polylight_reference::shapes`), combined by
//! the balance heuristic `w_i = p_i / (p_brdf + p_light)` (Veach & Guibas, "Optimally Combining
//! Sampling Techniques for Monte Carlo Rendering", SIGGRAPH 1995). The light sample is shared
//! by both terms; the sum of two unbiased estimators is unbiased whatever their correlation.
//! All BRDF factors come from [`polylight_reference::ggx`], not from the core crate, so the
//! reference is independent of the LTC code it checks.

use super::Terms;
use glam::DVec3;
use polylight_reference::ggx;
use polylight_reference::shapes::Prepared;
use polylight_reference::{PreparedLight, QuadMap, ReferenceShape, TextureImage, TexturedError};
use rand::Rng;
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_1_PI, TAU};
use std::sync::Arc;

/// A shading point in its local frame (normal `+z`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShadingPoint {
    /// World position.
    pub position: DVec3,
    /// Local frame axes in world space: `x`, `y` tangents and the normal `z`.
    pub axes: [DVec3; 3],
    /// Unit view in the local frame, `z > 0`.
    pub view: DVec3,
    /// GGX width.
    pub alpha: f64,
    /// Schlick reflectance at normal incidence, per channel.
    pub f0: DVec3,
    /// Lambertian albedo per channel.
    pub diffuse_color: DVec3,
}

impl ShadingPoint {
    /// The frame at `position` with unit `normal`, seen from `eye`; `None` when the eye is at
    /// or below the horizon (shaded black, as the LTC renderer does). Any tangents do: the
    /// lobe is isotropic and the reference's GGX takes views of any azimuth.
    pub(crate) fn new(
        position: DVec3,
        normal: DVec3,
        eye: DVec3,
        alpha: f64,
        f0: DVec3,
        diffuse_color: DVec3,
    ) -> Option<Self> {
        let view = (eye - position).try_normalize()?;
        let (t1, t2) = normal.any_orthonormal_pair();
        let axes = [t1, t2, normal];
        let local = DVec3::new(view.dot(t1), view.dot(t2), view.dot(normal));
        (local.z > 0.0).then_some(Self { position, axes, view: local, alpha, f0, diffuse_color })
    }

    /// A world vector in local coordinates.
    pub(crate) fn local(&self, w: DVec3) -> DVec3 {
        DVec3::new(w.dot(self.axes[0]), w.dot(self.axes[1]), w.dot(self.axes[2]))
    }

    /// A local vector in world coordinates.
    pub(crate) fn world(&self, l: DVec3) -> DVec3 {
        self.axes[0] * l.x + self.axes[1] * l.y + self.axes[2] * l.z
    }

    /// Schlick's Fresnel per channel (\[Schlick94\] through `ggx::fresnel_schlick`).
    fn fresnel(&self, v_dot_h: f64) -> DVec3 {
        DVec3::new(
            ggx::fresnel_schlick(self.f0.x, v_dot_h),
            ggx::fresnel_schlick(self.f0.y, v_dot_h),
            ggx::fresnel_schlick(self.f0.z, v_dot_h),
        )
    }
}

/// A light prepared for one shading point: a polygon (clipped to its horizon and triangulated
/// by [`PreparedLight`], with its plane for the distance a shadow ray must travel, and for a
/// textured quad the texture read where a direction meets it) or a shape
/// ([`polylight_reference::shapes::Prepared`]).
pub(crate) struct LocalLight {
    technique: Technique,
    /// Emitted radiance `color * intensity` (times the texel for a textured quad).
    radiance: DVec3,
}

enum Technique {
    Polygon {
        prepared: PreparedLight,
        /// Unit plane normal, local frame.
        plane_normal: DVec3,
        /// `plane_normal . q` for any point `q` of the plane (local, relative to the point).
        plane_offset: f64,
        /// A textured quad's texture coordinates and unfiltered image.
        texture: Option<(QuadMap, Arc<TextureImage>)>,
    },
    Shape {
        prepared: Prepared,
        shape: ReferenceShape,
    },
}

impl LocalLight {
    /// Wraps `prepared` (built from `vertices`, local and relative to the point, of unit
    /// Newell normal `plane_normal`); `texture` for a textured quad (`vertices` in
    /// texture-coordinate order), an error if they are not a convex quad.
    pub(crate) fn polygon(
        prepared: PreparedLight,
        vertices: &[DVec3],
        plane_normal: DVec3,
        radiance: DVec3,
        texture: Option<Arc<TextureImage>>,
    ) -> Result<Self, TexturedError> {
        let texture = texture.map(|t| Ok::<_, TexturedError>((QuadMap::new(vertices, &prepared)?, t))).transpose()?;
        let plane_offset = plane_normal.dot(vertices[0]);
        Ok(Self { technique: Technique::Polygon { prepared, plane_normal, plane_offset, texture }, radiance })
    }

    /// A shape light (local, relative to the point), prepared.
    pub(crate) fn shape(prepared: Prepared, shape: ReferenceShape, radiance: DVec3) -> Self {
        Self { technique: Technique::Shape { prepared, shape }, radiance }
    }

    /// The light technique's solid-angle density along the unit local direction `l` if that
    /// ray hits the light.
    fn pdf(&self, l: DVec3) -> Option<f64> {
        match &self.technique {
            Technique::Polygon { prepared, .. } => prepared.pdf(l),
            Technique::Shape { prepared, .. } => prepared.pdf(l),
        }
    }

    /// One light sample from three uniforms: direction and density, `None` when it cannot
    /// contribute (hidden, below the horizon or degenerate).
    fn sample(&self, u: [f64; 3]) -> Option<(DVec3, f64)> {
        let (l, pl) = match &self.technique {
            Technique::Polygon { prepared, .. } => prepared.sample(u[0], u[1], u[2]),
            Technique::Shape { prepared, .. } => prepared.sample(u)?,
        };
        (l.z > 0.0 && pl.is_finite() && pl > 0.0).then_some((l, pl))
    }

    /// Distance from the point to the light along the unit local direction `l` (which hits it).
    fn distance(&self, l: DVec3) -> f64 {
        match &self.technique {
            Technique::Polygon { plane_normal, plane_offset, .. } => plane_offset / plane_normal.dot(l),
            Technique::Shape { prepared, shape } => shape_distance(prepared, shape, l),
        }
    }

    /// The radiance the light emits toward the point along `l` (which hits it): uniform, or
    /// the unfiltered texture at the hit for a textured quad.
    fn emitted(&self, l: DVec3) -> DVec3 {
        match &self.technique {
            Technique::Polygon { texture: Some((map, image)), .. } => {
                self.radiance * image.bilinear(map.uv(l * self.distance(l)))
            }
            _ => self.radiance,
        }
    }
}

/// Distance to the first hit of a shape along the unit direction `l` from the origin: the
/// tube's own first hit, the ellipse's plane, the sphere's near (outside) or far (inside) root.
fn shape_distance(prepared: &Prepared, shape: &ReferenceShape, l: DVec3) -> f64 {
    match (prepared, shape) {
        (Prepared::Tube(tube), _) => tube.first_hit(l).map_or(f64::INFINITY, |(t, _)| t),
        (_, ReferenceShape::Ellipse { center, axis_u, axis_v, .. }) => {
            let n = axis_u.cross(*axis_v);
            n.dot(*center) / n.dot(l)
        }
        (_, ReferenceShape::Sphere { center, radius }) => {
            let b = l.dot(*center);
            let c = (center.length() - radius) * (center.length() + radius);
            let root = (b * b - c).max(0.0).sqrt();
            if c > 0.0 { b - root } else { b + root }
        }
        _ => f64::INFINITY,
    }
}

/// One iteration's value: diffuse and specular radiance toward the eye from `light`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Contribution {
    /// `c_d`-weighted diffuse part.
    pub diffuse: DVec3,
    /// Fresnel-weighted specular part.
    pub specular: DVec3,
}

/// One MIS iteration for `light` at `point` (see the [module docs](self)): a cosine sample, a
/// visible-normal sample and one light sample. `visible(l, d)` says whether the light at
/// distance `d` along the local direction `l` is unoccluded (always true without shadows); it
/// is asked only for samples that reach the light above the horizon.
pub(crate) fn iteration(
    point: &ShadingPoint,
    light: &LocalLight,
    terms: Terms,
    rng: &mut Pcg64,
    visible: &impl Fn(DVec3, f64) -> bool,
) -> Contribution {
    let (alpha, v) = (point.alpha, point.view);
    let mut out = Contribution::default();
    let diffuse = terms != Terms::Specular;
    let specular = terms != Terms::Diffuse;

    // Cosine sample (Malley's method, pdf L.z / pi; Pharr, Jakob, Humphreys, "Physically Based
    // Rendering", "Cosine-Weighted Hemisphere Sampling"): integrand / pdf = c_d L_e, weighted by
    // p_c / (p_c + p_l) where it hits the light.
    let (u1, u2): (f64, f64) = (rng.random(), rng.random());
    if diffuse {
        let r = u1.sqrt();
        let phi = TAU * u2;
        let l = DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u1).sqrt());
        if let Some(pl) = light.pdf(l) {
            let pc = l.z * FRAC_1_PI;
            if pc > 0.0 && visible(l, light.distance(l)) {
                out.diffuse += point.diffuse_color * light.emitted(l) * (pc / (pc + pl));
            }
        }
    }

    // Visible-normal sample \[Heitz18, Dupuy23\]: f cos F / p_b = F G2 / G1, weighted by
    // p_b / (p_b + p_l) where it hits the light.
    let (u3, u4): (f64, f64) = (rng.random(), rng.random());
    if specular {
        let h = ggx::sample_vndf(alpha, v, u3, u4);
        let l = ggx::reflect(v, h);
        if let Some(pl) = light.pdf(l) {
            let pb = ggx::reflected_pdf(alpha, v, l);
            if pb > 0.0 && visible(l, light.distance(l)) {
                let weight = ggx::vndf_weight(alpha, v, l) * (pb / (pb + pl));
                out.specular += point.fresnel(v.dot(h)) * light.emitted(l) * weight;
            }
        }
    }

    // Light sample: uniform on the light (its area above the horizon for polygons, the shape's
    // own technique otherwise), pdf p_l in solid angle; each term adds f / (p_brdf + p_l).
    let (u5, u6, u7): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    if let Some((l, pl)) = light.sample([u5, u6, u7])
        && visible(l, light.distance(l))
    {
        let emitted = light.emitted(l);
        if diffuse {
            let pc = l.z * FRAC_1_PI;
            out.diffuse += point.diffuse_color * emitted * (pc / (pc + pl));
        }
        if specular {
            let f = ggx::lobe_cos(alpha, v, l);
            if f > 0.0 {
                let h = (v + l).normalize();
                let pb = ggx::reflected_pdf(alpha, v, l);
                out.specular += point.fresnel(v.dot(h)) * emitted * (f / (pb + pl));
            }
        }
    }
    out
}
