//! scratch
use glam::DVec3;
use polylight::polygon::{edge_integral_exact, edge_integral_fast};

#[test]
fn scratch() {
    for t in [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 1.4, 1.57, 2.0, 2.5, 3.0, 3.1, 3.14] {
        let (a, b) = (DVec3::X, DVec3::new(f64::cos(t), f64::sin(t), 0.0));
        println!("{t:e}: {:e}", edge_integral_fast(a, b).z / edge_integral_exact(a, b).z - 1.0);
    }
    let mut w = (0.0f64, 0.0); let n = 100000;
    for k in 1..n { let t = 3.14159 * k as f64 / n as f64; let (a, b) = (DVec3::X, DVec3::new(f64::cos(t), f64::sin(t), 0.0));
      let e = (edge_integral_fast(a, b).z / edge_integral_exact(a, b).z - 1.0).abs(); if e > w.0 && t < 3.1 { w = (e, t); } }
    println!("{w:?}");
}
