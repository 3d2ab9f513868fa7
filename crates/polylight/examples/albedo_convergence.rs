//! How far the table's albedo rule (`lobe_albedo` at the fitter's default resolution) is from
//! convergence, over a grid of (alpha, cos theta): compares with a rule 32x finer in azimuth
//! and 2x finer in the polar direction. `cargo run --release -p polylight --example albedo_convergence`
use glam::DVec3;
use polylight::brdf::Ggx;
use polylight::fit::{CellFitSettings, lobe_albedo, lobe_albedo_grid};

fn main() {
    let n = CellFitSettings::default().albedo_samples_per_axis;
    let mut worst = (0.0f64, 0.0, 0.0);
    for i in 0..16 {
        let alpha = Ggx::new((i as f64 / 15.0).powi(2)).alpha();
        for j in 0..16 {
            let v_axis = j as f64 / 15.0;
            let cos = (1.0 - v_axis * v_axis).max(1e-3);
            let v = DVec3::new((1.0f64 - cos * cos).sqrt(), 0.0, cos);
            let g = Ggx::new(alpha);
            let coarse = lobe_albedo(g, v, n);
            let fine = lobe_albedo_grid(g, v, 4096, 256);
            let err = (coarse.norm - fine.norm).abs().max((coarse.fresnel - fine.fresnel).abs());
            if err > worst.0 {
                worst = (err, alpha, cos);
            }
        }
    }
    println!(
        "worst |difference| of norm or fresnel at n = {n}: {:.2e} (alpha {:.4}, cos theta {:.4})",
        worst.0, worst.1, worst.2
    );
}
