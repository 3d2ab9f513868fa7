//! The table's `norm` and `fresnel` terms, integrated to convergence.

use crate::brdf::{Ggx, schlick_weight};
use glam::{DVec2, DVec3};

/// `norm = ∫ f cos dL` and `fresnel = ∫ f cos (1 - V.H)^5 dL` of the GGX lobe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeAlbedo {
    /// Directional albedo with F = 1.
    pub norm: f64,
    /// Schlick-weighted albedo.
    pub fresnel: f64,
}

/// Integrates the albedo terms over the square of random numbers `(u1, u2)` of VNDF sampling,
/// where the estimator's weight is `f cos / pdf = G2(V, L) / G1(V)` (in [0, 1]).
///
/// The weight is smooth and periodic in the azimuth `u1` (the midpoint rule converges
/// spectrally). Along `eps = 1 - u2` it is smooth except where the reflected direction crosses
/// the horizon (`eps*`, found per azimuth by bisection; below it the weight is 0, above it G2
/// rises from 0 with a finite slope) and it varies on a scale of about `alpha^2` just above
/// `eps*`, where GGX's tails are squeezed. So each azimuth line integrates `[eps*, 1]` only:
/// a quarter of its cells on a geometric grid over `eps - eps* in [1e-8 d, d]`,
/// `d = 4 alpha^2` (clamped), the rest uniform in the polar angle of the spherical-cap point
/// (uniform in eps would meet its sqrt singularity at the pole), each cell integrated by
/// two-point Gauss-Legendre. Measured against a converged rule (`cargo run --release -p
/// polylight --example albedo_convergence`, and the fit tests), `n = 128` is within 1e-5 for
/// most cells and within 2e-4 everywhere (worst: alpha 0.01 to 0.1 at grazing views, where
/// the horizon crossing moves fast with the azimuth): below the 4.9e-4 step of the half
/// floats tables ship in. The uniform 32x32 random estimate behind the published tables is up
/// to 0.066 low there.
#[must_use]
pub fn lobe_albedo(ggx: Ggx, view: DVec3, n: usize) -> LobeAlbedo {
    lobe_albedo_grid(ggx, view, n, n)
}

/// [`lobe_albedo`] with `azimuths` lines of `n` nodes.
#[must_use]
pub fn lobe_albedo_grid(ggx: Ggx, view: DVec3, azimuths: usize, n: usize) -> LobeAlbedo {
    let g1_v = ggx.g1(view);
    let vh_z = DVec3::new(ggx.alpha() * view.x, ggx.alpha() * view.y, view.z).normalize().z;
    let reflect_at = |u: DVec2| {
        let m = ggx.sample_wm(view, u);
        let v_dot_m = view.dot(m);
        (2.0 * v_dot_m * m - view, v_dot_m)
    };
    // n / 2 cells of two nodes each along eps, half of them on the tail.
    let tail_rows = (n / 4).max(1);
    let body_rows = (n / 2).saturating_sub(tail_rows).max(1);
    let log_span = 1e-8f64.ln();
    // The lobe is mirror-symmetric about the plane of incidence (u1 -> 1 - u1): integrate
    // half the azimuths at twice the density and double.
    let azimuth_step = 0.5 / azimuths as f64;
    let (mut norm, mut fresnel) = (0.0, 0.0);
    for i in 0..azimuths {
        let u1 = (i as f64 + 0.5) * azimuth_step;
        let lz = |eps: f64| reflect_at(DVec2::new(u1, 1.0 - eps)).0.z;
        if lz(1.0) <= 0.0 {
            continue;
        }
        let horizon = horizon_crossing(lz);
        let span = 1.0 - horizon;
        let d = (4.0 * ggx.alpha() * ggx.alpha()).clamp(1e-6, 0.25) * span;
        // Cell edges in eps: geometric above the crossing, then uniform in the polar angle of
        // the sampled spherical-cap point (uniform in eps would meet its sqrt singularity at
        // the pole, eps = 1).
        let eps_of_cap_angle = |theta: f64| (theta.cos() + vh_z) / (1.0 + vh_z);
        let cap_angle_b = ((horizon + d) * (1.0 + vh_z) - vh_z).clamp(-1.0, 1.0).acos();
        let edge = |j: usize| -> f64 {
            if j <= tail_rows {
                horizon + d * ((1.0 - j as f64 / tail_rows as f64) * log_span).exp()
            } else {
                eps_of_cap_angle(cap_angle_b * (1.0 - (j - tail_rows) as f64 / body_rows as f64))
            }
        };
        let (mut line_norm, mut line_fresnel) = (0.0, 0.0);
        for j in 0..tail_rows + body_rows {
            let (lo, hi) = (edge(j), edge(j + 1));
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            // Two-point Gauss-Legendre per cell: fourth order where the weight is smooth.
            for node in [-GAUSS_NODE, GAUSS_NODE] {
                let (l, v_dot_m) = reflect_at(DVec2::new(u1, 1.0 - (mid + node * half)));
                if l.z <= 0.0 {
                    continue;
                }
                let weight = ggx.g2(view, l) / g1_v * half;
                line_norm += weight;
                line_fresnel += weight * schlick_weight(v_dot_m);
            }
        }
        norm += 2.0 * line_norm * azimuth_step;
        fresnel += 2.0 * line_fresnel * azimuth_step;
    }
    LobeAlbedo { norm, fresnel }
}

/// Node of two-point Gauss-Legendre on [-1, 1]: 1/sqrt(3).
const GAUSS_NODE: f64 = 0.577_350_269_189_625_8;

/// The largest `eps` in `[0, 1]` with `lz(eps) <= 0`, by bisection, given `lz(1) > 0` (at
/// `eps = 0` the microfacet normal is horizontal and the reflection is below the horizon).
fn horizon_crossing(lz: impl Fn(f64) -> f64) -> f64 {
    let (mut below, mut above) = (0.0, 1.0);
    for _ in 0..36 {
        let mid = 0.5 * (below + above);
        if lz(mid) > 0.0 {
            above = mid;
        } else {
            below = mid;
        }
    }
    below
}
