//! GPU frame time at 1920x1080: a floor under 1, 4, 16 and 64 quad lights and one 8-gon,
//! timing submit + `device.poll(Wait)` (both passes, no readback), plus one case with the
//! readback of the Rgba32Float image; and `gpu_frame_1080p_specular`: 1 and 4 quads with the
//! table's specular and per light (`GpuFrame::set_specular`), for the ratio of the two in one
//! run. Prints a skip message without a GPU adapter.
//!
//! `XDG_RUNTIME_DIR=$(mktemp -d) cargo bench -p polylight-gpu --bench frame`

use criterion::{Criterion, criterion_group, criterion_main};
use polylight::SpecularMode;
use polylight_gpu::{GpuError, GpuRenderer};
use polylight_render::Scene;
use std::fmt::Write;
use std::time::Duration;

const WIDTH: u32 = 1920;
const HEIGHT: u32 = 1080;

/// A glossy floor filling the view, under `count` lights of `sides` vertices (4: rectangles)
/// in a square grid 2.5 m up, facing down.
fn scene(count: usize, sides: usize) -> Scene {
    let mut toml = String::from(
        "[camera]\nposition = [0, 3, 6]\nlook_at = [0, 0, 0]\nfov_y_deg = 50\n\n\
         [[material]]\nname = \"floor\"\nbase_color = [0.5, 0.5, 0.5]\nroughness = 0.3\n\n\
         [[object]]\nshape = \"plane\"\nscale = [20, 1, 20]\nmaterial = \"floor\"\n",
    );
    let side = (count as f64).sqrt().ceil() as usize;
    for i in 0..count {
        let (x, z) = ((i % side) as f64 - (side - 1) as f64 / 2.0, (i / side) as f64 - (side - 1) as f64 / 2.0);
        let shape = if sides == 4 {
            "shape = \"rectangle\"".to_owned()
        } else {
            format!("shape = \"polygon\"\nsides = {sides}")
        };
        write!(
            toml,
            "\n[[light]]\n{shape}\ntranslation = [{}, 2.5, {}]\nrotation_deg = [90, 0, 0]\nscale = [0.3, 0.3, 1]\nintensity = {}\n",
            x * 1.2,
            z * 1.2 - 1.0,
            20.0 / count as f64
        )
        .unwrap();
    }
    Scene::parse(&toml, "bench").expect("bench scene is valid")
}

fn frame(c: &mut Criterion) {
    let gpu = match GpuRenderer::new() {
        Ok(gpu) => gpu,
        Err(GpuError::NoAdapter(why)) => {
            eprintln!("frame bench: skipped, no GPU adapter ({why})");
            return;
        }
        Err(e) => panic!("{e}"),
    };
    eprintln!("frame bench on {} ({:?}), table {:?}", gpu.adapter_name(), gpu.backend(), gpu.table_format());
    let mut group = c.benchmark_group("gpu_frame_1080p");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    for (count, sides) in [(1, 4), (4, 4), (16, 4), (64, 4), (1, 8)] {
        let scene = scene(count, sides);
        let frame = gpu.prepare(&scene, WIDTH, HEIGHT).expect("prepare");
        let name = if sides == 4 { format!("{count}_quads") } else { format!("{count}_{sides}gon") };
        group.bench_function(name, |b| b.iter(|| frame.draw().expect("draw")));
    }
    let frame = gpu.prepare(&scene(1, 4), WIDTH, HEIGHT).expect("prepare");
    group.bench_function("1_quads_with_readback", |b| b.iter(|| frame.draw_and_read_back().expect("draw")));
    // Where the time goes: the visibility pass alone is the 0-light frame.
    let empty = scene_without_lights();
    let frame = gpu.prepare(&empty, WIDTH, HEIGHT).expect("prepare");
    group.bench_function("0_lights", |b| b.iter(|| frame.draw().expect("draw")));
    group.finish();
    // The per-light specular's cost against the table's, the same frames alternated.
    let mut group = c.benchmark_group("gpu_frame_1080p_specular");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    for count in [1, 4] {
        let mut frame = gpu.prepare(&scene(count, 4), WIDTH, HEIGHT).expect("prepare");
        for mode in [SpecularMode::TABLE, SpecularMode::PER_LIGHT] {
            frame.set_specular(mode);
            frame.draw().expect("draw (compiles the variant outside the timing)");
            group.bench_function(format!("{count}_quads_{mode}"), |b| b.iter(|| frame.draw().expect("draw")));
        }
    }
    group.finish();
}

fn scene_without_lights() -> Scene {
    let mut s = scene(1, 4);
    s.lights.clear();
    s
}

criterion_group!(benches, frame);
criterion_main!(benches);
