//! Isotropic GGX (Trowbridge–Reitz) microfacet BRDF in `f64`, written from
//! the papers and independent of the LTC code of the core crate.
//!
//! All directions are unit vectors in the local shading frame (normal `+z`).
//! `alpha` is the GGX width parameter (`alpha = roughness^2`).
//!
//! References:
//! - \[Walter07\] B. Walter, S. Marschner, H. Li, K. Torrance, "Microfacet Models
//!   for Refraction through Rough Surfaces", EGSR 2007.
//! - \[Heitz14\] E. Heitz, "Understanding the Masking-Shadowing Function in
//!   Microfacet-Based BRDFs", JCGT 3(2), 2014.
//! - \[Heitz18\] E. Heitz, "Sampling the GGX Distribution of Visible Normals",
//!   JCGT 7(4), 2018.
//! - \[Dupuy23\] J. Dupuy, A. Benyoub, "Sampling Visible GGX Normals with
//!   Spherical Caps", HPG / CGF 42(8), 2023.
//! - \[Schlick94\] C. Schlick, "An Inexpensive BRDF Model for Physically-based
//!   Rendering", CGF 13(3), 1994.

use glam::DVec3;
use std::f64::consts::PI;

/// GGX normal distribution \[Walter07, Eq. 33\]:
/// `D(m) = alpha^2 / (pi * (m.z^2 (alpha^2 - 1) + 1)^2)` for `m.z > 0`, else 0.
///
/// `m` need not be normalised: the expression is evaluated in the
/// scale-invariant form `alpha^2 |m|^4 / (pi (m.x^2 + m.y^2 + alpha^2 m.z^2)^2)`,
/// which equals the formula above for unit `m` but avoids the cancellation
/// in `1 - m.z^2` near the pole (matters for `alpha` down to 1e-4).
pub fn ndf(alpha: f64, m: DVec3) -> f64 {
    if m.z <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let len2 = m.length_squared();
    let denom = m.x * m.x + m.y * m.y + a2 * m.z * m.z;
    if denom <= 0.0 || !denom.is_finite() {
        return 0.0;
    }
    let ratio = len2 / denom;
    a2 * ratio * ratio / PI
}

/// Smith Λ for GGX \[Heitz14, Smith Λ of the GGX distribution\]:
/// `Lambda(w) = (-1 + sqrt(1 + alpha^2 tan^2 theta_w)) / 2`.
///
/// Evaluated as `a / (2 (1 + sqrt(1 + a)))` with `a = alpha^2 tan^2 theta`,
/// which is algebraically identical and free of cancellation for small `a`.
/// Returns `+inf` for `w.z <= 0` (fully masked).
pub fn lambda(alpha: f64, w: DVec3) -> f64 {
    if w.z <= 0.0 {
        return f64::INFINITY;
    }
    let a = alpha * alpha * (w.x * w.x + w.y * w.y) / (w.z * w.z);
    a / (2.0 * (1.0 + (1.0 + a).sqrt()))
}

/// Smith masking `G1(w) = 1 / (1 + Lambda(w))` \[Heitz14, Smith masking function\].
pub fn g1(alpha: f64, w: DVec3) -> f64 {
    1.0 / (1.0 + lambda(alpha, w))
}

/// Height-correlated Smith masking-shadowing
/// `G2(V, L) = 1 / (1 + Lambda(V) + Lambda(L))` \[Heitz14, height-correlated
/// masking-shadowing function\]. Zero when either direction is below
/// the horizon.
pub fn g2(alpha: f64, v: DVec3, l: DVec3) -> f64 {
    if v.z <= 0.0 || l.z <= 0.0 {
        return 0.0;
    }
    1.0 / (1.0 + lambda(alpha, v) + lambda(alpha, l))
}

/// Schlick's Fresnel approximation \[Schlick94\]:
/// `F = f0 + (1 - f0) (1 - V.H)^5`, with `V.H` clamped to `[0, 1]`.
pub fn fresnel_schlick(f0: f64, v_dot_h: f64) -> f64 {
    let c = 1.0 - v_dot_h.clamp(0.0, 1.0);
    let c2 = c * c;
    f0 + (1.0 - f0) * c2 * c2 * c
}

/// The GGX specular lobe times the cosine, without Fresnel
/// \[Walter07, Eq. 20 with the height-correlated G2 of Heitz14\]:
/// `f(V, L) cos(theta_L) = D(H) G2(V, L) / (4 V.z)`, `H = normalize(V + L)`,
/// for `L.z > 0` and `V.z > 0`, else 0.
pub fn lobe_cos(alpha: f64, v: DVec3, l: DVec3) -> f64 {
    if v.z <= 0.0 || l.z <= 0.0 {
        return 0.0;
    }
    let h = v + l;
    ndf(alpha, h) * g2(alpha, v, l) / (4.0 * v.z)
}

/// Density of visible normals \[Heitz18, Eq. 1\]:
/// `D_V(H) = G1(V) max(0, V.H) D(H) / V.z` (solid-angle measure on `H`).
/// `h` must be a unit vector.
pub fn vndf_pdf(alpha: f64, v: DVec3, h: DVec3) -> f64 {
    if v.z <= 0.0 {
        return 0.0;
    }
    let vdoth = v.dot(h);
    if vdoth <= 0.0 {
        return 0.0;
    }
    g1(alpha, v) * vdoth * ndf(alpha, h) / v.z
}

/// Solid-angle density of `L = reflect(-V, H)` when `H` is drawn from the
/// VNDF: `pdf(L) = D_V(H) / (4 V.H)` (reflection Jacobian, \[Walter07, Eq. 14\])
/// `= G1(V) D(H) / (4 V.z)` for `V.H > 0`.
///
/// Defined on the whole sphere of `L` (directions below the horizon carry the
/// probability of samples that the estimators discard); integrates to 1.
pub fn reflected_pdf(alpha: f64, v: DVec3, l: DVec3) -> f64 {
    if v.z <= 0.0 {
        return 0.0;
    }
    let h = v + l;
    let len = h.length();
    if len <= 0.0 || !len.is_finite() {
        return 0.0;
    }
    let h = h / len;
    if v.dot(h) <= 0.0 {
        return 0.0;
    }
    g1(alpha, v) * ndf(alpha, h) / (4.0 * v.z)
}

/// Draws a visible normal `H ~ D_V(H)` with the spherical-cap method
/// \[Dupuy23\], equivalent in distribution to the sampler of \[Heitz18\]
/// (stretch, sample the visible hemisphere, unstretch).
///
/// `u1, u2` are uniform in `[0, 1)`; `v` is a unit vector with `v.z > 0`.
/// Returns a unit vector with `H.z >= 0`.
pub fn sample_vndf(alpha: f64, v: DVec3, u1: f64, u2: f64) -> DVec3 {
    // Warp to the hemisphere configuration (alpha = 1) [Heitz18].
    let vh = DVec3::new(alpha * v.x, alpha * v.y, v.z).normalize();
    // Sample the spherical cap z in (-vh.z, 1] uniformly [Dupuy23].
    let phi = 2.0 * PI * u1;
    let z = (1.0 - u2) * (1.0 + vh.z) - vh.z;
    let sin_theta = (1.0 - z * z).max(0.0).sqrt();
    let c = DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), z);
    // Halfway direction in the hemisphere configuration, then unwarp.
    let hh = c + vh;
    let h = DVec3::new(alpha * hh.x, alpha * hh.y, hh.z.max(0.0));
    let len = h.length();
    if len > 0.0 && len.is_finite() { h / len } else { DVec3::Z }
}

/// Mirror reflection of `v` about the unit normal `h`: `2 (V.H) H - V`.
pub fn reflect(v: DVec3, h: DVec3) -> DVec3 {
    2.0 * v.dot(h) * h - v
}

/// `G2(V, L) / G1(V)`: the weight `f cos / pdf` of a VNDF sample
/// \[Heitz18\] (Fresnel excluded); zero when `L.z <= 0`.
pub fn vndf_weight(alpha: f64, v: DVec3, l: DVec3) -> f64 {
    if l.z <= 0.0 || v.z <= 0.0 {
        return 0.0;
    }
    let lv = lambda(alpha, v);
    let ll = lambda(alpha, l);
    (1.0 + lv) / (1.0 + lv + ll)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ndf_matches_textbook_form_for_unit_vectors() {
        for &alpha in &[1e-2, 0.3, 1.0] {
            for &t in &[0.0f64, 0.1, 0.7, 1.4] {
                let m = DVec3::new(t.sin(), 0.0, t.cos());
                let a2 = alpha * alpha;
                let k = m.z * m.z * (a2 - 1.0) + 1.0;
                let textbook = a2 / (PI * k * k);
                let ours = ndf(alpha, m);
                assert!((ours - textbook).abs() <= 1e-12 * textbook, "alpha {alpha} theta {t}: {ours} vs {textbook}");
                // Scale invariance for non-normalised m.
                let scaled = ndf(alpha, 3.7 * m);
                assert!((scaled - ours).abs() <= 1e-12 * ours);
            }
        }
    }

    #[test]
    fn lambda_matches_textbook_form() {
        let alpha: f64 = 0.4;
        let t: f64 = 1.1;
        let w = DVec3::new(t.sin(), 0.0, t.cos());
        let textbook = (-1.0 + (1.0 + alpha * alpha * t.tan() * t.tan()).sqrt()) / 2.0;
        let ours = lambda(alpha, w);
        assert!((ours - textbook).abs() < 1e-14, "{ours} vs {textbook}");
        assert_eq!(lambda(alpha, DVec3::Z), 0.0);
    }

    #[test]
    fn vndf_sample_is_unit_and_reflection_is_consistent() {
        let v = DVec3::new(0.6, 0.0, 0.8);
        for i in 0..100 {
            let u1 = (i as f64 + 0.5) / 100.0;
            let h = sample_vndf(0.3, v, u1, 1.0 - u1 * u1);
            assert!((h.length() - 1.0).abs() < 1e-14);
            assert!(v.dot(h) >= -1e-15, "V.H = {}", v.dot(h));
            let l = reflect(v, h);
            let p = reflected_pdf(0.3, v, l);
            let expected = vndf_pdf(0.3, v, h) / (4.0 * v.dot(h));
            assert!((p - expected).abs() <= 1e-9 * expected, "{p} vs {expected}");
        }
    }
}
