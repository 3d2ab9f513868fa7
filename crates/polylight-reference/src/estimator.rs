//! The Monte Carlo estimators shared by the specular and diffuse terms,
//! generic over the BRDF-side sampling technique (a [`Lobe`]):
//! - lobe sampling: `f / p_lobe` when the ray hits the light, else 0;
//! - light sampling: uniform area sampling converted to solid angle,
//!   `f / p_light`;
//! - MIS: one sample of each per iteration, combined with the balance
//!   heuristic `w_i = p_i / (p_lobe + p_light)` (Veach & Guibas,
//!   "Optimally Combining Sampling Techniques for Monte Carlo Rendering",
//!   SIGGRAPH 1995).
//!
//! Every estimate is seeded (`Pcg64::seed_from_u64(seed)`), deterministic,
//! and the mean / standard error of `samples` independent per-iteration
//! values.

use crate::error::ReferenceError;
use crate::estimate::{Accumulator, Estimate};
use crate::light::PreparedLight;
use crate::query::{Prepared, Query, prepare};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A BRDF-side sampling technique together with the integrand `f` it is
/// matched to.
pub(crate) trait Lobe {
    /// What a sample carries besides its direction (e.g. the half vector).
    type Aux;
    /// Draws a direction `L` (and its auxiliary data) from the lobe's density.
    fn sample(&self, rng: &mut Pcg64) -> (DVec3, Self::Aux);
    /// `f(L) / pdf(L)` for a direction drawn by [`Self::sample`] (zero
    /// below the horizon).
    fn weight(&self, l: DVec3, aux: &Self::Aux) -> f64;
    /// Solid-angle density of [`Self::sample`] in the direction `l`.
    fn pdf(&self, l: DVec3) -> f64;
    /// The integrand `f(L)` (zero below the horizon).
    fn integrand(&self, l: DVec3) -> f64;
}

/// Runs `samples` independent iterations `value(rng)` on a generator seeded
/// with `seed` and returns their mean and standard error.
pub(crate) fn accumulate(samples: u32, seed: u64, mut value: impl FnMut(&mut Pcg64) -> f64) -> Estimate {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        acc.push(value(&mut rng));
    }
    acc.estimate()
}

/// Validates `query`, builds its lobe and runs `iteration` `samples` times;
/// exactly zero when the light contributes nothing.
pub(crate) fn estimate<L: Lobe>(
    query: &Query,
    samples: u32,
    seed: u64,
    lobe: impl FnOnce(&Prepared) -> L,
    iteration: impl Fn(&L, &PreparedLight, &mut Pcg64) -> f64,
) -> Result<Estimate, ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = &p.light else {
        return Ok(Estimate::ZERO);
    };
    let lobe = lobe(&p);
    Ok(accumulate(samples, seed, |rng| iteration(&lobe, light, rng)))
}

/// One light sample: returns `(L, pdf_light(L))`.
fn light_sample(light: &PreparedLight, rng: &mut Pcg64) -> (DVec3, f64) {
    let u0: f64 = rng.random();
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    light.sample(u0, u1, u2)
}

/// One lobe-sampling iteration: the sample's weight if its ray hits the
/// light, else 0.
pub(crate) fn lobe_sampling<L: Lobe>(lobe: &L, light: &PreparedLight, rng: &mut Pcg64) -> f64 {
    let (l, aux) = lobe.sample(rng);
    if light.pdf(l).is_some() { lobe.weight(l, &aux) } else { 0.0 }
}

/// One light-sampling iteration: `f(L) / pdf_light(L)`.
pub(crate) fn light_sampling<L: Lobe>(lobe: &L, light: &PreparedLight, rng: &mut Pcg64) -> f64 {
    let (l, pdf_l) = light_sample(light, rng);
    lobe.integrand(l) / pdf_l
}

/// One MIS iteration (balance heuristic): one lobe sample, then one light
/// sample,
/// `f(L_b) / (p_b(L_b) + p_l(L_b)) + f(L_l) / (p_b(L_l) + p_l(L_l))`.
pub(crate) fn mis<L: Lobe>(lobe: &L, light: &PreparedLight, rng: &mut Pcg64) -> f64 {
    // Lobe sample, written as (f / p_b) * p_b / (p_b + p_l) so the ratio
    // f / p_b comes from `weight` (for GGX without the D factor).
    let (lb, aux) = lobe.sample(rng);
    let mut value = 0.0;
    if let Some(pl) = light.pdf(lb) {
        let pb = lobe.pdf(lb);
        if pb > 0.0 {
            value += lobe.weight(lb, &aux) * (pb / (pb + pl));
        }
    }
    // Light sample.
    let (ll, pl) = light_sample(light, rng);
    let f = lobe.integrand(ll);
    if f > 0.0 {
        let pb = lobe.pdf(ll);
        value += f / (pb + pl);
    }
    value
}
