//! The f32 SIMD kernel (`render_cpu`) against the scalar f64 path (`render_cpu_f64`) on a
//! scene: the per-pixel relative error of the red channel over pixels brighter than 1e-3 of
//! the image's peak (median, p99, worst), and the total absolute error over the total.
//!
//! `cargo run --release -p polylight-render --example kernel_accuracy -- [SCENE.toml] [--size WxH]`
//! (default: the built-in scene at 192x108, the goldens' size).

use anyhow::{Context, Result, bail};
use polylight_render::cpu::render_cpu_f64;
use polylight_render::{Scene, render_cpu};

fn main() -> Result<()> {
    let (mut scene_path, mut size) = (None, (192, 108));
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--size" => {
                let value = args.next().context("--size needs WxH")?;
                let (w, h) = value.split_once('x').context("--size needs WxH")?;
                size = (w.parse().context("--size width")?, h.parse().context("--size height")?);
            }
            other if other.starts_with("--") => bail!("unknown option {other}"),
            path => scene_path = Some(path.to_owned()),
        }
    }
    let scene = match &scene_path {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let kernel = render_cpu(&scene, size.0, size.1, &polylight::ShadingOptions::default()).image;
    let scalar = render_cpu_f64(&scene, size.0, size.1, &polylight::ShadingOptions::default()).image;
    let peak = scalar.pixels.iter().map(|p| p[0]).fold(0.0f32, f32::max);
    let (mut relative, mut error, mut total) = (Vec::new(), 0.0f64, 0.0f64);
    for (got, want) in kernel.pixels.iter().zip(&scalar.pixels) {
        let difference = (got[0] - want[0]).abs();
        error += f64::from(difference);
        total += f64::from(want[0]);
        if want[0] > 1e-3 * peak {
            relative.push(difference / want[0]);
        }
    }
    if relative.is_empty() {
        bail!("no lit pixel");
    }
    relative.sort_by(f32::total_cmp);
    let n = relative.len();
    let name = scene_path.as_deref().unwrap_or("the default scene");
    println!(
        "{name} at {}x{}: {n} pixels above 1e-3 of the peak, relative error p50 {:.2e} p99 {:.2e} max {:.2e}; total |error| / total {:.2e}",
        size.0,
        size.1,
        relative[n / 2],
        relative[n * 99 / 100],
        relative[n - 1],
        error / total
    );
    Ok(())
}
