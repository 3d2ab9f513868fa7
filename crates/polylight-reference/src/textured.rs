//! Ground truth for textured quad lights: the same MIS estimators as the untextured polygon
//! (one BRDF-side sample and one light-area sample per iteration, balance heuristic, Veach and
//! Guibas 1995), each sample weighted by the radiance of the texture at the point it hits,
//! read from the original image, *unfiltered*: bilinear between texel centres, clamp to edge.
//!
//! Texture coordinates: `(0, 0)` at vertex 0, `(1, 0)` at vertex 1, `(1, 1)` at vertex 2,
//! `(0, 1)` at vertex 3, interpolated bilinearly; `v = 0` is the image's first (top) row and
//! texel `(i, j)` of a `W x H` image is centred at `((i + 0.5) / W, (j + 0.5) / H)`. A point of
//! the light is mapped back to `(u, v)` by Newton's method on the bilinear map (written here,
//! independently of the core crate's closed form).

use crate::diffuse::Cosine;
use crate::error::ReferenceError;
use crate::estimate::{Accumulator, Estimate};
use crate::estimator::Lobe;
use crate::light::PreparedLight;
use crate::polygon::orient;
use crate::query::{Query, prepare};
use crate::specular::Ggx;
use glam::{DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Why a textured query or texture was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TexturedError {
    /// The untextured part of the query is invalid.
    #[error(transparent)]
    Query(#[from] ReferenceError),
    /// A textured light must be a quad.
    #[error("a textured light needs a quad of 4 vertices, this polygon has {0}")]
    NotQuad(usize),
    /// A textured quad must be convex (its bilinear map would fold).
    #[error("a textured quad must be convex; the corner at vertex {0} turns the other way")]
    NotConvex(usize),
    /// The image is empty, its texel count does not match, or a texel is not a finite
    /// non-negative colour.
    #[error("texture: {0}")]
    Texture(String),
}

/// A linear RGB image sampled bilinearly (the unfiltered radiance of a textured light).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureImage {
    width: usize,
    height: usize,
    texels: Vec<[f32; 3]>,
}

impl TextureImage {
    /// A `width x height` image, rows from the top, every colour finite and non-negative.
    pub fn new(width: usize, height: usize, texels: Vec<[f32; 3]>) -> Result<Self, TexturedError> {
        if width == 0 || height == 0 || texels.len() != width.saturating_mul(height) {
            return Err(TexturedError::Texture(format!("{width}x{height} with {} texels", texels.len())));
        }
        if let Some(i) = texels.iter().position(|t| t.iter().any(|c| !(c.is_finite() && *c >= 0.0))) {
            return Err(TexturedError::Texture(format!("texel ({}, {}) is {:?}", i % width, i / width, texels[i])));
        }
        Ok(Self { width, height, texels })
    }

    fn texel(&self, x: usize, y: usize) -> DVec3 {
        let t = self.texels[x + y * self.width];
        DVec3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2]))
    }

    /// The radiance at `(u, v)`: bilinear between texel centres, clamped to the edge texels.
    #[must_use]
    pub fn bilinear(&self, uv: DVec2) -> DVec3 {
        let axis = |s: f64, n: usize| {
            let x = (s * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
            let i = (x as usize).min(n - 1);
            (i, (i + 1).min(n - 1), x - i as f64)
        };
        let (x0, x1, fx) = axis(uv.x, self.width);
        let (y0, y1, fy) = axis(uv.y, self.height);
        let top = self.texel(x0, y0) * (1.0 - fx) + self.texel(x1, y0) * fx;
        let bottom = self.texel(x0, y1) * (1.0 - fx) + self.texel(x1, y1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// Reference values for a textured light, per colour channel (R, G, B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexturedReference {
    /// `\int_light f_GGX cos F L_tex dL`.
    pub specular: [Estimate; 3],
    /// `(1/pi) \int_light max(0, L.z) L_tex dL`.
    pub diffuse: [Estimate; 3],
}

/// A textured quad's bilinear map `p(u, v) = (1-u)(1-v) p0 + u(1-v) p1 + u v p2 + (1-u) v p3`,
/// inverted: the texture coordinates of a point of the quad.
#[derive(Clone, Debug)]
pub struct QuadMap {
    /// The light's plane frame: a point of the plane and its in-plane axes.
    center: DVec3,
    axes: [DVec3; 2],
    /// The vertices in the plane frame, texture-coordinate order.
    corners: [DVec2; 4],
}

impl QuadMap {
    /// The map of the quad `vertices` (texture-coordinate order) of the prepared `light` (built
    /// from the same vertices; its plane frame is reused). Errors: not 4 vertices, or not
    /// convex (the bilinear map would fold).
    pub fn new(vertices: &[DVec3], light: &PreparedLight) -> Result<Self, TexturedError> {
        if vertices.len() != 4 {
            return Err(TexturedError::NotQuad(vertices.len()));
        }
        let plane = &light.polygon;
        let corners = [0, 1, 2, 3].map(|i| plane.to_plane(vertices[i]));
        // The plane frame makes the polygon counter-clockwise, so a convex corner turns left.
        let scale = (corners[2] - corners[0]).length_squared().max((corners[3] - corners[1]).length_squared());
        for i in 0..4 {
            if orient(corners[(i + 3) % 4], corners[i], corners[(i + 1) % 4]) < -1e-12 * scale {
                return Err(TexturedError::NotConvex(i));
            }
        }
        Ok(Self { center: plane.center, axes: [plane.u, plane.w], corners })
    }

    fn point(&self, uv: DVec2) -> DVec2 {
        let [a, b, c, d] = self.corners;
        a * ((1.0 - uv.x) * (1.0 - uv.y)) + b * (uv.x * (1.0 - uv.y)) + c * (uv.x * uv.y) + d * ((1.0 - uv.x) * uv.y)
    }

    /// `(u, v)` of the point `p` of the quad's plane by Newton's method on the bilinear map,
    /// from the centre (quadratic convergence for a convex quad; 1e-13 of the quad's size in a
    /// handful of steps, 32 at most), clamped to the unit square.
    #[must_use]
    pub fn uv(&self, p: DVec3) -> DVec2 {
        let offset = p - self.center;
        let target = DVec2::new(offset.dot(self.axes[0]), offset.dot(self.axes[1]));
        let [a, b, c, d] = self.corners;
        let size = (c - a).length().max((d - b).length());
        let mut uv = DVec2::splat(0.5);
        for _ in 0..32 {
            let residual = target - self.point(uv);
            // A NaN residual stops too.
            if residual.length().partial_cmp(&(1e-13 * size)) != Some(std::cmp::Ordering::Greater) {
                break;
            }
            let du = (b - a) * (1.0 - uv.y) + (c - d) * uv.y;
            let dv = (d - a) * (1.0 - uv.x) + (c - b) * uv.x;
            let det = du.perp_dot(dv);
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let step = DVec2::new(residual.perp_dot(dv), du.perp_dot(residual)) / det;
            uv = (uv + step).clamp(DVec2::splat(-0.5), DVec2::splat(1.5));
        }
        uv.clamp(DVec2::ZERO, DVec2::ONE)
    }
}

/// The radiance seen along the unit direction `l`, which hits the light's plane.
fn radiance(light: &PreparedLight, map: &QuadMap, texture: &TextureImage, l: DVec3) -> DVec3 {
    let plane = &light.polygon;
    let t = plane.offset / plane.normal.dot(l);
    texture.bilinear(map.uv(l * t))
}

/// One MIS iteration with textured radiance: as the untextured estimator, each term times the
/// texture at its sample's hit point.
fn mis_rgb<L: Lobe>(lobe: &L, light: &PreparedLight, map: &QuadMap, texture: &TextureImage, rng: &mut Pcg64) -> DVec3 {
    let mut value = DVec3::ZERO;
    let (lb, aux) = lobe.sample(rng);
    if let Some(pl) = light.pdf(lb) {
        let pb = lobe.pdf(lb);
        if pb > 0.0 {
            value += lobe.weight(lb, &aux) * (pb / (pb + pl)) * radiance(light, map, texture, lb);
        }
    }
    let (u0, u1, u2): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let (ll, pl) = light.sample(u0, u1, u2);
    let f = lobe.integrand(ll);
    if f > 0.0 {
        let pb = lobe.pdf(ll);
        value += f / (pb + pl) * radiance(light, map, texture, ll);
    }
    value
}

fn estimate_rgb<L: Lobe>(
    lobe: &L,
    light: &PreparedLight,
    map: &QuadMap,
    texture: &TextureImage,
    samples: u32,
    seed: u64,
) -> [Estimate; 3] {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut channels = [Accumulator::default(); 3];
    for _ in 0..samples {
        let v = mis_rgb(lobe, light, map, texture, &mut rng);
        for (acc, x) in channels.iter_mut().zip(v.to_array()) {
            acc.push(x);
        }
    }
    channels.map(|acc| acc.estimate())
}

/// MIS ground truth of a textured quad (`query.vertices` in texture-coordinate order),
/// `samples` per technique: specular (VNDF + light sampling) and diffuse (cosine + light
/// sampling), per channel, seeded and deterministic. Exactly zero when the untextured light
/// contributes nothing.
pub fn textured_reference(
    query: &Query,
    texture: &TextureImage,
    samples: u32,
    seed: u64,
) -> Result<TexturedReference, TexturedError> {
    if query.vertices.len() != 4 {
        return Err(TexturedError::NotQuad(query.vertices.len()));
    }
    let p = prepare(query, samples)?;
    let Some(light) = &p.light else {
        return Ok(TexturedReference { specular: [Estimate::ZERO; 3], diffuse: [Estimate::ZERO; 3] });
    };
    let map = QuadMap::new(&query.vertices, light)?;
    let ggx = Ggx::new(&p);
    Ok(TexturedReference {
        specular: estimate_rgb(&ggx, light, &map, texture, samples, seed),
        diffuse: estimate_rgb(&Cosine, light, &map, texture, samples, seed),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_inverts_a_skewed_quad_in_3d() {
        let vertices = [
            DVec3::new(-1.0, -0.8, 2.0),
            DVec3::new(1.3, -1.0, 2.5),
            DVec3::new(0.9, 1.2, 2.4),
            DVec3::new(-0.7, 0.6, 1.9),
        ];
        // Make it planar (in a tilted plane): project vertex 3 onto the plane of the first three.
        let n = (vertices[1] - vertices[0]).cross(vertices[2] - vertices[0]).normalize();
        let q = [vertices[0], vertices[1], vertices[2], vertices[3] - n * (vertices[3] - vertices[0]).dot(n)];
        let light = PreparedLight::new(&q, true).unwrap().unwrap();
        let map = QuadMap::new(&q, &light).unwrap();
        for (u, v) in [(0.0, 0.0), (0.3, 0.7), (0.9, 0.1), (1.0, 1.0), (0.5, 0.5)] {
            let p = q[0] * ((1.0 - u) * (1.0 - v)) + q[1] * (u * (1.0 - v)) + q[2] * (u * v) + q[3] * ((1.0 - u) * v);
            let back = map.uv(p);
            assert!((back - DVec2::new(u, v)).length() < 1e-12, "({u}, {v}) -> {back}");
        }
        assert_eq!(QuadMap::new(&q[..3], &light).unwrap_err(), TexturedError::NotQuad(3));
    }

    #[test]
    fn bilinear_hits_texel_centres_and_clamps() {
        let texture = TextureImage::new(2, 1, vec![[0.0, 1.0, 2.0], [4.0, 5.0, 6.0]]).unwrap();
        assert_eq!(texture.bilinear(DVec2::new(0.25, 0.5)), DVec3::new(0.0, 1.0, 2.0));
        assert_eq!(texture.bilinear(DVec2::new(0.5, 0.5)), DVec3::new(2.0, 3.0, 4.0));
        assert_eq!(texture.bilinear(DVec2::new(1.0, 0.0)), DVec3::new(4.0, 5.0, 6.0));
        assert!(TextureImage::new(1, 1, vec![[f32::NAN, 0.0, 0.0]]).is_err());
        assert!(TextureImage::new(2, 2, vec![[0.0; 3]]).is_err());
    }
}
