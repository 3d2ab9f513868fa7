//! Monte Carlo estimators of the diffuse form factor
//! `E = (1/pi) \int_light max(0, L.z) dL` (unit radiance).
//!
//! - cosine sampling: Malley's method (`pdf = L.z / pi`), the estimator is
//!   the hit indicator;
//! - light sampling: uniform area sampling converted to solid angle;
//! - MIS: one sample of each per iteration, balance heuristic (Veach &
//!   Guibas 1995).
//!
//! Seeded (`Pcg64::seed_from_u64(seed)`) and deterministic. The view, alpha
//! and f0 of the query do not enter, but the whole query is validated.

use crate::estimate::{Accumulator, Estimate};
use crate::light::PreparedLight;
use crate::query::{Query, prepare};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_1_PI, PI};

/// Cosine-weighted hemisphere direction (Malley's method: uniform disk
/// point lifted to the hemisphere; Pharr, Jakob, Humphreys, "Physically
/// Based Rendering", section "Cosine-Weighted Hemisphere Sampling").
/// Density `L.z / pi`; `L.z > 0` since `u1 < 1`.
fn cosine_sample(rng: &mut Pcg64) -> DVec3 {
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    let r = u1.sqrt();
    let phi = 2.0 * PI * u2;
    DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u1).sqrt())
}

fn light_sample(light: &PreparedLight, rng: &mut Pcg64) -> (DVec3, f64) {
    let u0: f64 = rng.random();
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    light.sample(u0, u1, u2)
}

/// Cosine-sampling estimator: 1 per sample whose ray hits the light.
pub fn diffuse_cosine_sampling(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let l = cosine_sample(&mut rng);
        acc.push(if light.pdf(l).is_some() { 1.0 } else { 0.0 });
    }
    Ok(acc.estimate())
}

/// Light-sampling estimator: `(L.z / pi) / pdf_light(L)` per sample.
pub fn diffuse_light_sampling(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let (l, pl) = light_sample(&light, &mut rng);
        acc.push(l.z.max(0.0) * FRAC_1_PI / pl);
    }
    Ok(acc.estimate())
}

/// MIS estimator (balance heuristic): per iteration
/// `p_c(L_c) / (p_c(L_c) + p_l(L_c)) [hit] + (L_l.z/pi) / (p_c(L_l) + p_l(L_l))`.
pub fn diffuse_mis(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let mut value = 0.0;
        let lc = cosine_sample(&mut rng);
        if let Some(pl) = light.pdf(lc) {
            let pc = lc.z * FRAC_1_PI;
            value += pc / (pc + pl);
        }
        let (ll, pl) = light_sample(&light, &mut rng);
        let pc = ll.z.max(0.0) * FRAC_1_PI;
        if pc > 0.0 {
            value += pc / (pc + pl);
        }
        acc.push(value);
    }
    Ok(acc.estimate())
}
