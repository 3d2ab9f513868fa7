//! The table's `norm` and `fresnel` terms, integrated to convergence.

use crate::brdf::{schlick_weight, Ggx};
use glam::{DVec2, DVec3};

/// `norm = ∫ f cos dL` and `fresnel = ∫ f cos (1 - V.H)^5 dL` of the GGX lobe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeAlbedo {
    /// Directional albedo with F = 1.
    pub norm: f64,
    /// Schlick-weighted albedo.
    pub fresnel: f64,
}

/// Integrates the albedo terms with a `n x n` midpoint rule over the square of random numbers
/// of VNDF sampling, where the estimator's weight is `f cos / pdf = G2(V, L) / G1(V)`.
///
/// The weight lies in [0, 1] and is continuous (G2 falls to 0 at the horizon), so the rule
/// converges like O(n^-2) instead of the O(n^-1/2) of the 32x32 random estimate behind the
/// published tables, which misses the grazing tails (its norm is up to 0.066 low).
#[must_use]
pub fn lobe_albedo(ggx: Ggx, view: DVec3, n: usize) -> LobeAlbedo {
    let g1_v = ggx.g1(view);
    let (mut norm, mut fresnel) = (0.0, 0.0);
    let step = 1.0 / n as f64;
    for j in 0..n {
        for i in 0..n {
            let u = DVec2::new((i as f64 + 0.5) * step, (j as f64 + 0.5) * step);
            let m = ggx.sample_wm(view, u);
            let v_dot_m = view.dot(m);
            let l = 2.0 * v_dot_m * m - view;
            if l.z <= 0.0 {
                continue;
            }
            let weight = ggx.g2(view, l) / g1_v;
            norm += weight;
            fresnel += weight * schlick_weight(v_dot_m);
        }
    }
    let scale = step * step;
    LobeAlbedo { norm: norm * scale, fresnel: fresnel * scale }
}
