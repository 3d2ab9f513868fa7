//! The fastest of N whole `render_cpu` frames of a scene: a quick way to compare two builds on
//! a shared machine (run them alternately; the fastest frame is the least disturbed one), and
//! a short, repeatable run to profile (`perf record`, or `valgrind --tool=callgrind` with
//! `FRAMES=1 RAYON_NUM_THREADS=1`, whose instruction counts do not depend on the load).
//!
//! `cargo run --release -p polylight-render --example render_timing -- [SCENE.toml] [--size WxH] [--frames N]
//! [--horizon clip|sphere]` (default: the built-in scene, 1280x720, 30 frames, exact clipping). `POLYLIGHT_CPU_PORTABLE=1` times the
//! portable kernel path.

use anyhow::{Context, Result, bail};
use polylight::Horizon;
use polylight_render::{Scene, render_cpu};
use std::time::Instant;

fn main() -> Result<()> {
    let (mut scene_path, mut size, mut frames, mut horizon) = (None, (1280, 720), 30usize, Horizon::Clip);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--size" => {
                let value = args.next().context("--size needs WxH")?;
                let (w, h) = value.split_once('x').context("--size needs WxH")?;
                size = (w.parse().context("--size width")?, h.parse().context("--size height")?);
            }
            "--frames" => frames = args.next().context("--frames needs N")?.parse().context("--frames")?,
            "--horizon" => {
                horizon = match args.next().as_deref() {
                    Some("clip") => Horizon::Clip,
                    Some("sphere") => Horizon::SphereApproximation,
                    other => bail!("--horizon needs clip or sphere, got {other:?}"),
                }
            }
            other if other.starts_with("--") => bail!("unknown option {other}"),
            path => scene_path = Some(path.to_owned()),
        }
    }
    if frames == 0 || size.0 == 0 || size.1 == 0 {
        bail!("--frames and --size must be positive");
    }
    let scene = match &scene_path {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    };
    let mut best = f64::INFINITY;
    for _ in 0..frames {
        let start = Instant::now();
        std::hint::black_box(render_cpu(
            &scene,
            size.0,
            size.1,
            &polylight::ShadingOptions::default().with_horizon(horizon),
        ));
        best = best.min(start.elapsed().as_secs_f64() * 1e3);
    }
    let name = scene_path.as_deref().unwrap_or("the default scene");
    println!("{name} at {}x{} ({horizon:?}): fastest of {frames} frames {best:.2} ms", size.0, size.1);
    Ok(())
}
