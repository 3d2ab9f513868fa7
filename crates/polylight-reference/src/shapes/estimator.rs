//! The shape estimators: MIS of a BRDF-side technique (VNDF for GGX, cosine for diffuse) and
//! the shape's light sampling, balance heuristic (Veach and Guibas, "Optimally Combining
//! Sampling Techniques for Monte Carlo Rendering", SIGGRAPH 1995), the same iteration as the
//! polygon estimators (`crate::estimator::mis`).

use super::{Prepared, ReferenceShape};
use crate::diffuse::Cosine;
use crate::error::ReferenceError;
use crate::estimate::Estimate;
use crate::estimator::{Lobe, accumulate};
use crate::query::check_brdf;
use crate::specular::Ggx;
use glam::DVec3;
use rand::Rng;
use rand_pcg::Pcg64;

/// Reference specular and diffuse values for one shape query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeReference {
    /// `\int_light f_GGX cos F dL` (Schlick F).
    pub specular: Estimate,
    /// `(1/pi) \int_light max(0, L.z) dL`.
    pub diffuse: Estimate,
}

/// One MIS iteration: a lobe sample weighted `p_b / (p_b + p_l)` if its ray hits the light,
/// then a light sample `f / (p_b + p_l)` (0 when the sampled point is hidden).
fn mis<L: Lobe>(lobe: &L, light: &Prepared, rng: &mut Pcg64) -> f64 {
    let (lb, aux) = lobe.sample(rng);
    let mut value = 0.0;
    if let Some(pl) = light.pdf(lb) {
        let pb = lobe.pdf(lb);
        if pb > 0.0 {
            value += lobe.weight(lb, &aux) * (pb / (pb + pl));
        }
    }
    let u = [rng.random(), rng.random(), rng.random()];
    if let Some((ll, pl)) = light.sample(u) {
        let f = lobe.integrand(ll);
        if f > 0.0 {
            value += f / (lobe.pdf(ll) + pl);
        }
    }
    value
}

fn run<L: Lobe>(shape: &ReferenceShape, lobe: L, samples: u32, seed: u64) -> Result<Estimate, ReferenceError> {
    let Some(light) = Prepared::new(shape)? else { return Ok(Estimate::ZERO) };
    Ok(accumulate(samples, seed, |rng| mis(&lobe, &light, rng)))
}

/// MIS estimate of the specular integral `\int f_GGX cos F dL` over `shape` for the unit-length
/// or any-length `view` (`view.z > 0`), GGX `alpha` in `[1e-4, 1]`, Schlick `f0`.
pub fn shape_specular(
    shape: &ReferenceShape,
    view: DVec3,
    alpha: f64,
    f0: f64,
    samples: u32,
    seed: u64,
) -> Result<Estimate, ReferenceError> {
    let v = check_brdf(alpha, view, f0, samples)?;
    run(shape, Ggx::from_parts(alpha, v, f0), samples, seed)
}

/// MIS estimate of the diffuse form factor `(1/pi) \int max(0, L.z) dL` over `shape`.
pub fn shape_diffuse(shape: &ReferenceShape, samples: u32, seed: u64) -> Result<Estimate, ReferenceError> {
    if samples == 0 {
        return Err(ReferenceError::ZeroSamples);
    }
    run(shape, Cosine, samples, seed)
}

/// Both terms, as [`crate::reference`] does for polygons (same `samples` and `seed` for each).
pub fn shape_reference(
    shape: &ReferenceShape,
    view: DVec3,
    alpha: f64,
    f0: f64,
    samples: u32,
    seed: u64,
) -> Result<ShapeReference, ReferenceError> {
    Ok(ShapeReference {
        specular: shape_specular(shape, view, alpha, f0, samples, seed)?,
        diffuse: shape_diffuse(shape, samples, seed)?,
    })
}
