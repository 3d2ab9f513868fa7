//! Shading by a textured quad: the LTC integral times the prefiltered texture fetched under
//! the lobe (Heitz et al. 2016, section 5.2, eq. 14).

use super::{PrefilteredTexture, TextureFetch, TexturedQuad};
use crate::polygon::{Contour, Sides, clip_to_upper_hemisphere, vector_form_factor};
use crate::shade::SpecularLobe;
use crate::table::LtcTable;
use glam::{DMat3, DVec3};

/// Specular and diffuse response of a point to a textured light (linear RGB).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexturedShading {
    /// The LTC specular integral times the texture under the specular lobe.
    pub specular: DVec3,
    /// The clipped form factor times the texture under the cosine lobe.
    pub diffuse: DVec3,
}

/// `transformed_form_factor(quad, sides, m_inv, clip_horizon_first)` (eq. 10 of the paper) and
/// the fetch for its lobe, from one clipping: the same operations in the same order as
/// [`crate::polygon::transformed_form_factor`], so the integral is bit for bit the untextured
/// one; `None` for the fetch when the integral is 0.
fn integral_and_fetch(
    quad: &TexturedQuad,
    sides: Sides,
    m_inv: DMat3,
    clip_horizon_first: bool,
) -> (f64, Option<TextureFetch>) {
    let polygon = quad.polygon();
    let vertices = polygon.vertices();
    let centroid = vertices.iter().copied().sum::<DVec3>() / vertices.len() as f64;
    let side = -centroid.dot(polygon.normal());
    if side == 0.0 || (sides == Sides::One && side < 0.0) {
        return (0.0, None);
    }
    let mut image = Contour::new();
    if clip_horizon_first {
        let mut horizon = Contour::new();
        clip_to_upper_hemisphere(vertices, &mut horizon);
        for p in horizon.points() {
            image.push(m_inv * *p);
        }
    } else {
        for p in vertices {
            image.push(m_inv * *p);
        }
    }
    if image.len() < 3 {
        return (0.0, None);
    }
    let mut clipped = Contour::new();
    clip_to_upper_hemisphere(image.points(), &mut clipped);
    if clipped.len() < 3 {
        return (0.0, None);
    }
    let orientation = if side > 0.0 { -1.0 } else { 1.0 };
    let direction = orientation * vector_form_factor(clipped.points());
    let integral = direction.z.max(0.0);
    if integral == 0.0 {
        return (0.0, None);
    }
    let transformed = quad.vertices().map(|v| m_inv * v);
    (integral, Some(TextureFetch::new(&transformed, direction)))
}

/// The LTC integral of the light under `m_inv` times the texture under that lobe: the textured
/// [`crate::polygon::transformed_form_factor`] (with `M = I` and no horizon pre-clip, the
/// textured diffuse form factor).
#[must_use]
pub fn textured_form_factor(
    quad: &TexturedQuad,
    sides: Sides,
    m_inv: DMat3,
    clip_horizon_first: bool,
    texture: &PrefilteredTexture,
) -> DVec3 {
    match integral_and_fetch(quad, sides, m_inv, clip_horizon_first) {
        (integral, Some(fetch)) => integral * texture.sample(fetch.uv, fetch.sigma),
        _ => DVec3::ZERO,
    }
}

/// [`SpecularLobe::integrate`] for a textured light: `albedo * integral * colour`, the first
/// product being exactly the untextured specular.
#[must_use]
pub fn textured_specular(
    lobe: &SpecularLobe,
    quad: &TexturedQuad,
    sides: Sides,
    texture: &PrefilteredTexture,
) -> DVec3 {
    match integral_and_fetch(quad, sides, lobe.m_inv, true) {
        (integral, Some(fetch)) => (lobe.albedo * integral) * texture.sample(fetch.uv, fetch.sigma),
        _ => DVec3::ZERO,
    }
}

/// [`crate::shade()`] for a textured quad: specular and diffuse, each with its own fetch.
#[must_use]
pub fn shade_textured(
    table: &LtcTable,
    alpha: f64,
    f0: f64,
    view: DVec3,
    quad: &TexturedQuad,
    sides: Sides,
    texture: &PrefilteredTexture,
) -> TexturedShading {
    let lobe = SpecularLobe::new(table, alpha, f0, view);
    TexturedShading {
        specular: textured_specular(&lobe, quad, sides, texture),
        diffuse: textured_form_factor(quad, sides, DMat3::IDENTITY, false, texture),
    }
}
