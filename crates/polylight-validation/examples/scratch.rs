use polylight_validation::*;
use polylight_reference::*;
use std::time::Instant;
fn main() {
    let configs = generate_configs(270, 1);
    let t = Instant::now();
    let mut worst = (0.0, 0);
    for c in &configs { let t1 = Instant::now(); let _ = diffuse_quadrature(&c.vertices, c.two_sided).unwrap(); let e = t1.elapsed().as_secs_f64(); if e > worst.0 { worst = (e, c.index); } }
    println!("quadrature total {:.3}s worst {:?}", t.elapsed().as_secs_f64(), worst);
    let t = Instant::now();
    for c in configs.iter().take(60) { let _ = specular_mis(&c.query(), 65536, 1).unwrap(); }
    let e = t.elapsed().as_secs_f64();
    println!("mis: {:.1} ns/iter", e / (60.0 * 65536.0) * 1e9);
    let t = Instant::now();
    for c in configs.iter().take(60) { let _ = directional_albedo(c.alpha, c.view, c.f0, 65536, 1).unwrap(); }
    println!("albedo: {:.1} ns/iter", t.elapsed().as_secs_f64() / (60.0 * 65536.0) * 1e9);
}
