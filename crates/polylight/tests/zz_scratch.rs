//! scratch
mod common;
use common::*;
use glam::{DMat3, DVec3};
use polylight::brdf::Ggx;
use std::f64::consts::*;

fn d_fixed(alpha: f64, m: DVec3) -> f64 { if m.z <= 0.0 { return 0.0; } let a2 = alpha*alpha; let t = (m.x*m.x + m.y*m.y) + m.z*m.z*a2; a2/(PI*t*t) }

#[test]
fn scratch() {
    let rule = composite(&(0..=32).map(|k| FRAC_PI_2 * f64::from(k) / 32.0).collect::<Vec<_>>(), &gauss_legendre(16));
    for alpha in [1e-4, 1e-3, 0.01, 0.05, 0.3, 1.0] {
        let mut sum = 0.0;
        for &(beta, w) in &rule {
            let (sb, cb) = beta.sin_cos();
            let theta = (alpha * sb).atan2(cb);
            let dtheta = alpha / (cb * cb + alpha * alpha * sb * sb);
            let m = DVec3::new(theta.sin(), 0.0, theta.cos());
            sum += w * TAU * d_fixed(alpha, m) * m.z * theta.sin() * dtheta;
        }
        println!("fixed D alpha {alpha}: {:e}", sum - 1.0);
    }
    for alpha in [1e-4, 1e-3] {
        let g = Ggx::new(alpha);
        for deg in [0.0f64, 45.0, 80.0] {
            let t = deg.to_radians(); let v = DVec3::new(t.sin(), 0.0, t.cos());
            let pdf_l = |l: DVec3| { let h = (v + l).normalize(); if v.dot(h) <= 0.0 {0.0} else { g.g1(v) * d_fixed(alpha, h) / (4.0 * v.z) } };
            let vz = v.z; let (s_theta, s_phi) = (alpha / 4.0, alpha * vz.max(0.05) / 4.0);
            let thetas = graded_breaks(0.0, PI, 16, &[(t, s_theta), (PI - t, 1e-6)], &[(-vz).acos()]);
            let phis = graded_breaks(0.0, TAU, 32, &[(PI, s_phi.min(1e-6))], &[]);
            let s = integrate_sphere(&DMat3::IDENTITY, &thetas, &phis, 12, pdf_l);
            let s2 = integrate_sphere(&DMat3::IDENTITY, &thetas, &phis, 12, |l| g.pdf_l(v, l));
            println!("pdf_l fixed alpha {alpha} view {deg}: {:e}  (library {:e})", s - 1.0, s2 - 1.0);
        }
    }
}
