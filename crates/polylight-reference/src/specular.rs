//! Monte Carlo estimators of the specular integral
//! `S = \int_light f_GGX(V, L) cos(theta_L) F(V.H) dL` (unit radiance).
//!
//! Three estimators of the same quantity, all seeded and deterministic
//! (`rand_pcg::Pcg64::seed_from_u64(seed)`):
//! - BRDF sampling: `L = reflect(V, H)`, `H ~ VNDF` \[Heitz18\]; weight
//!   `F G2 / G1` \[Heitz18\] when the ray hits the light.
//! - light sampling: uniform area sampling of the polygon clipped to the
//!   upper hemisphere, converted to solid angle.
//! - MIS: one sample of each per iteration, combined with the balance
//!   heuristic (Veach & Guibas, "Optimally Combining Sampling Techniques for
//!   Monte Carlo Rendering", SIGGRAPH 1995, balance heuristic).
//!
//! The standard error is computed from the `samples` independent
//! per-iteration values.

use crate::estimate::{Accumulator, Estimate};
use crate::ggx;
use crate::light::PreparedLight;
use crate::query::{Query, check_brdf, prepare};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Specular integrand `f cos F` for a direction `l` (zero below the horizon).
fn integrand(alpha: f64, f0: f64, v: DVec3, l: DVec3) -> f64 {
    if l.z.is_nan() || l.z <= 0.0 {
        return 0.0;
    }
    let h = (v + l).normalize();
    ggx::lobe_cos(alpha, v, l) * ggx::fresnel_schlick(f0, v.dot(h))
}

/// One VNDF sample: returns `(L, H)`.
fn brdf_sample(alpha: f64, v: DVec3, rng: &mut Pcg64) -> (DVec3, DVec3) {
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    let h = ggx::sample_vndf(alpha, v, u1, u2);
    (ggx::reflect(v, h), h)
}

/// One light sample: returns `(L, pdf_light(L))`.
fn light_sample(light: &PreparedLight, rng: &mut Pcg64) -> (DVec3, f64) {
    let u0: f64 = rng.random();
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    light.sample(u0, u1, u2)
}

/// BRDF (VNDF) sampling estimator of the specular integral.
///
/// Per sample: `F(V.H) G2(V,L) / G1(V)` if `L.z > 0` and the ray hits the
/// light, else 0 (the `D` and Jacobian factors cancel exactly
/// \[Heitz18\], so no large `D` values are formed even for tiny
/// `alpha`).
pub fn specular_brdf_sampling(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let (l, h) = brdf_sample(p.alpha, p.view, &mut rng);
        let value = if light.pdf(l).is_some() {
            ggx::fresnel_schlick(p.f0, p.view.dot(h)) * ggx::vndf_weight(p.alpha, p.view, l)
        } else {
            0.0
        };
        acc.push(value);
    }
    Ok(acc.estimate())
}

/// Light (uniform area) sampling estimator of the specular integral:
/// `f cos F / pdf_light` per sample.
pub fn specular_light_sampling(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let (l, pdf_l) = light_sample(&light, &mut rng);
        acc.push(integrand(p.alpha, p.f0, p.view, l) / pdf_l);
    }
    Ok(acc.estimate())
}

/// MIS estimator of the specular integral: per iteration one VNDF sample
/// and one light sample, each weighted with the balance heuristic
/// `w_i = p_i / (p_brdf + p_light)` (Veach & Guibas 1995), i.e. the
/// iteration value is
/// `f(L_b) / (p_b(L_b) + p_l(L_b)) + f(L_l) / (p_b(L_l) + p_l(L_l))`.
/// `p_b` is the reflected-VNDF density `G1(V) D(H) / (4 V.z)`
/// \[Heitz18, Eq. 1 with the Jacobian of Walter07, Eq. 14\].
pub fn specular_mis(query: &Query, samples: u32, seed: u64) -> Result<Estimate, crate::ReferenceError> {
    let p = prepare(query, samples)?;
    let Some(light) = p.light else {
        return Ok(Estimate::ZERO);
    };
    let (alpha, v, f0) = (p.alpha, p.view, p.f0);
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        // BRDF sample. Written as (f / p_b) * p_b / (p_b + p_l) so the ratio
        // f / p_b = F G2 / G1 is formed without the D factor.
        let (lb, hb) = brdf_sample(alpha, v, &mut rng);
        let mut value = 0.0;
        if let Some(pl) = light.pdf(lb) {
            let pb = ggx::reflected_pdf(alpha, v, lb);
            if pb > 0.0 {
                let weight = ggx::fresnel_schlick(f0, v.dot(hb)) * ggx::vndf_weight(alpha, v, lb);
                value += weight * (pb / (pb + pl));
            }
        }
        // Light sample.
        let (ll, pl) = light_sample(&light, &mut rng);
        let f = integrand(alpha, f0, v, ll);
        if f > 0.0 {
            let pb = ggx::reflected_pdf(alpha, v, ll);
            value += f / (pb + pl);
        }
        acc.push(value);
    }
    Ok(acc.estimate())
}

/// Directional albedo `\int_{H^2} f(V, L) cos(theta_L) F(V.H) dL` by VNDF
/// sampling (weight `F G2 / G1`, \[Heitz18\]); lies in `(0, 1]` for
/// `f0 = 1`. For white-furnace checks.
pub fn directional_albedo(
    alpha: f64,
    view: DVec3,
    f0: f64,
    samples: u32,
    seed: u64,
) -> Result<Estimate, crate::ReferenceError> {
    let v = check_brdf(alpha, view, f0, samples)?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut acc = Accumulator::default();
    for _ in 0..samples {
        let (l, h) = brdf_sample(alpha, v, &mut rng);
        acc.push(ggx::fresnel_schlick(f0, v.dot(h)) * ggx::vndf_weight(alpha, v, l));
    }
    Ok(acc.estimate())
}
