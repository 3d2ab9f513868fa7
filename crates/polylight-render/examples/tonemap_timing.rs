//! Times the PNG tonemap of a 1280x720 default-scene frame: the formula per channel against
//! the table-driven bytes, one thread and all threads. `cargo run --release --example tonemap_timing`.

use polylight_render::tonemap_table::{TonemapTable, tonemap_byte_exact};
use polylight_render::{Scene, render_cpu};
use rayon::prelude::*;
use std::time::Instant;

fn fastest(mut f: impl FnMut() -> u64) -> f64 {
    (0..15)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let image = render_cpu(&Scene::default_scene(), 1280, 720, &polylight::ShadingOptions::default()).image;
    let table = TonemapTable::new(0.0);
    let formula = |p: &[f32; 3]| p.map(|x| tonemap_byte_exact(x, 1.0));
    let sum = |b: [u8; 3]| u64::from(b[0]) + u64::from(b[1]) + u64::from(b[2]);
    let a = fastest(|| image.pixels.iter().map(|p| sum(formula(p))).sum());
    let b = fastest(|| image.pixels.iter().map(|&p| sum(table.pixel(p))).sum());
    let c = fastest(|| image.pixels.par_iter().map(|&p| sum(table.pixel(p))).sum());
    println!(
        "1280x720 tonemap, fastest of 15: formula {a:.2} ms, table {b:.2} ms (one thread), table {c:.2} ms (all threads)"
    );
}
