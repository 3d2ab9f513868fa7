//! Prints how the table's albedo terms converge with the midpoint grid size.
use glam::DVec3;
use polylight::brdf::Ggx;
use polylight::fit::lobe_albedo;

fn main() {
    for alpha in [1e-4, 0.01, 0.05, 0.2, 0.5, 1.0] {
        for cos in [1.0, 0.5, 0.1, 0.01, 1e-3] {
            let v = DVec3::new((1.0f64 - cos * cos).sqrt(), 0.0, cos);
            let g = Ggx::new(alpha);
            let r: Vec<_> = [32, 64, 128, 256, 2048].iter().map(|&n| lobe_albedo(g, v, n)).collect();
            let best = r[4];
            println!(
                "alpha {alpha:6} cos {cos:6}: norm {:.6} | err32 {:.1e} err64 {:.1e} err128 {:.1e} err256 {:.1e} | fresnel {:.6} err128 {:.1e}",
                best.norm,
                (r[0].norm - best.norm).abs(),
                (r[1].norm - best.norm).abs(),
                (r[2].norm - best.norm).abs(),
                (r[3].norm - best.norm).abs(),
                best.fresnel,
                (r[2].fresnel - best.fresnel).abs()
            );
        }
    }
}
