//! Frame times of the CPU renderer.
//!
//! - `shade_1080p/*`: the SIMD shading pass alone over a stored 1920x1080 G-buffer of a floor
//!   that fills the frame (camera 4 m up looking down at 45 degrees, roughness 0.25), with 1,
//!   4, 16 and 64 quad lights, one hexagon and one 16-gon (all above the floor, facing down),
//!   one quad that crosses the floor (the clipping path in every pixel), and one quad facing
//!   away (`quad_facing_away`: the per-pixel set-up and memory traffic, no integral). Rows in
//!   parallel.
//! - `shade_1080p_path/{portable,avx2}`: `shade_1080p/quads_1` on each kernel path this CPU
//!   has (`KernelPath`), for their ratio.
//! - `visibility_1080p/default`: primary visibility alone (the G-buffer of the default scene).
//! - `render_cpu_1080p/default`: the whole `render_cpu` of the default scene (4 lights);
//!   `default_rays_reused`: `render_cpu_reusing` of the same frame with its visibility kept
//!   (a light or material edit in the viewer), for their ratio; `default_image_recycled`: the
//!   whole frame again (geometry and rays forgotten each time) written into the last frame's
//!   image (`VisibilityCache::recycle`) instead of a new zeroed one.
//! - `render_270p/{simd,scalar}`: `render_cpu` and the scalar f64 `render_cpu_f64` of the
//!   default scene at 480x270, for their ratio.
//! - `render_cpu_1080p_one_light/*`: the whole `render_cpu` frame of the floor lit by one light
//!   of each kind, about 1 m across, 2.5 m up, facing down: `quad` (the SIMD kernel),
//!   `tube`, `capped_tube`, `disk`, `ellipse`, `sphere` (the f64 shape-light lanes after the
//!   kernel), `textured_quad` (the scalar f64 core calls per pixel after the kernel), and
//!   `none` (visibility alone), for the cost of each
//!   shape relative to a quad; `quad_scalar_path` is the quad through `render_cpu_f64`.

use criterion::{Criterion, criterion_group, criterion_main};
use polylight::LtcTable;
use polylight_render::camera_ray::{CameraRays, RayRows};
use polylight_render::cpu::{render_cpu_f64, visibility_row};
use polylight_render::intersect::RowScratch;
use polylight_render::simd::{GBuffer, KernelLight, KernelPath, MaterialTables, shade_gbuffer, shade_gbuffer_on};
use polylight_render::{Scene, SceneGeometry, VisibilityCache, render_cpu, render_cpu_reusing};
use rayon::prelude::*;
use std::fmt::Write;
use std::hint::black_box;
use std::time::Duration;

const W: u32 = 1920;
const H: u32 = 1080;

/// A floor filling the frame, and `lights` (TOML `[[light]]` tables).
fn floor_scene(lights: &str) -> Scene {
    let text = format!(
        r#"[camera]
position = [0, 4, 4]
look_at = [0, 0, 0]
fov_y_deg = 40

[[material]]
name = "floor"
base_color = [0.6, 0.6, 0.6]
roughness = 0.25

[[object]]
shape = "plane"
scale = [100, 1, 100]
material = "floor"
{lights}"#
    );
    // Texture paths resolve from the repository's scenes/ folder.
    let scenes = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    Scene::parse_in(&text, "bench.toml", &scenes).expect("the bench scene is valid")
}

/// `count` 1 m x 1 m quads 2.5 m up facing down, on a grid over the visible floor.
fn quads(count: usize) -> String {
    let side = (count as f64).sqrt().ceil() as usize;
    let mut out = String::new();
    for i in 0..count {
        let (gx, gz) = ((i % side) as f64, (i / side) as f64);
        let step = 6.0 / side as f64;
        let (x, z) = (-3.0 + step * (gx + 0.5), -3.5 + step * (gz + 0.5));
        writeln!(
            out,
            "[[light]]\nshape = \"rectangle\"\ntranslation = [{x}, 2.5, {z}]\nrotation_deg = [90, 0, 0]\nscale = [0.5, 0.5, 1]\nintensity = {}\n",
            8.0 / count as f64
        )
        .unwrap();
    }
    out
}

/// One regular `sides`-gon of radius 0.7, 2.5 m up, facing down.
fn polygon_light(sides: usize) -> String {
    format!(
        "[[light]]\nshape = \"polygon\"\nsides = {sides}\ntranslation = [0, 2.5, -1]\nrotation_deg = [90, 0, 0]\nscale = [0.7, 0.7, 1]\nintensity = 5\n"
    )
}

/// A 2 m x 2 m quad standing on the floor, half of it below: every floor pixel clips it.
const CROSSING: &str = "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 0, -2]\nrotation_deg = [0, 0, 0]\nscale = [1, 1, 1]\nintensity = 5\ntwo_sided = true\n";

/// The G-buffer rows of `scene` at W x H.
fn gbuffer_rows(scene: &Scene) -> Vec<GBuffer> {
    let rays = RayRows::new(CameraRays::new(&scene.camera, W, H));
    let geometry = SceneGeometry::new(scene);
    (0..H)
        .into_par_iter()
        .map_init(RowScratch::default, |scratch, y| {
            let mut g = GBuffer::with_capacity(W as usize);
            visibility_row(&geometry, &rays, scene.camera.position, y, W, &mut g, scratch);
            g
        })
        .collect()
}

fn shade_rows(rows: &[GBuffer], tables: &MaterialTables, lights: &[KernelLight], out: &mut [[f32; 3]]) -> usize {
    rows.par_iter().zip(out.par_chunks_mut(W as usize)).map(|(g, row)| shade_gbuffer(g, tables, lights, row)).sum()
}

/// One light of each kind over the floor, about 1 m across, 2.5 m up, facing down.
fn one_light_cases() -> Vec<(&'static str, String)> {
    let quad = "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 2.5, -1]\nrotation_deg = [90, 0, 0]\nscale = [0.5, 0.5, 1]\nintensity = 5\n";
    let tube =
        "[[light]]\nshape = \"tube\"\np0 = [-0.5, 2.5, -1]\np1 = [0.5, 2.5, -1]\nradius = 0.05\nintensity = 50\n";
    vec![
        ("none", String::new()),
        ("quad", quad.to_owned()),
        ("tube", tube.to_owned()),
        ("capped_tube", format!("{tube}caps = true\n")),
        ("disk", "[[light]]\nshape = \"disk\"\ncenter = [0, 2.5, -1]\nnormal = [0, -1, 0]\nradius = 0.56\nintensity = 5\n".to_owned()),
        (
            "ellipse",
            "[[light]]\nshape = \"ellipse\"\ncenter = [0, 2.5, -1]\naxis_u = [0.7, 0, 0]\naxis_v = [0, 0, 0.45]\nintensity = 5\n"
                .to_owned(),
        ),
        ("sphere", "[[light]]\nshape = \"sphere\"\ncenter = [0, 2.5, -1]\nradius = 0.3\nintensity = 5\n".to_owned()),
        ("textured_quad", format!("{quad}texture = \"assets/stained_glass.png\"\n")),
    ]
}

fn bench(c: &mut Criterion) {
    let mut out = vec![[0.0f32; 3]; (W * H) as usize];
    let mut group = c.benchmark_group("shade_1080p");
    group.sample_size(10);
    let cases: Vec<(String, String)> = [1, 4, 16, 64]
        .iter()
        .map(|&n| (format!("quads_{n}"), quads(n)))
        .chain([("hexagon".into(), polygon_light(6)), ("16gon".into(), polygon_light(16))])
        .chain([("quad_crossing".into(), CROSSING.to_owned())])
        .chain([("quad_facing_away".into(), quads(1).replace("rotation_deg = [90,", "rotation_deg = [-90,"))])
        .collect();
    let base = floor_scene("");
    let rows = gbuffer_rows(&base);
    for (name, lights) in &cases {
        let scene = floor_scene(lights);
        let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
        let lights: Vec<_> = scene.lights.iter().map(|l| KernelLight::new(l, scene.camera.position)).collect();
        group.bench_function(name.as_str(), |b| b.iter(|| black_box(shade_rows(&rows, &tables, &lights, &mut out))));
    }
    group.finish();

    let mut group = c.benchmark_group("shade_1080p_path");
    group.sample_size(10);
    let scene = floor_scene(&quads(1));
    let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
    let lights: Vec<_> = scene.lights.iter().map(|l| KernelLight::new(l, scene.camera.position)).collect();
    for (name, path) in [("portable", KernelPath::Portable), ("avx2", KernelPath::Avx2)] {
        if !path.available() {
            eprintln!("{name}: not on this CPU");
            continue;
        }
        let shade = |(g, row): (&GBuffer, &mut [[f32; 3]])| shade_gbuffer_on(path, g, &tables, &lights, row);
        group.bench_function(name, |b| {
            b.iter(|| black_box(rows.par_iter().zip(out.par_chunks_mut(W as usize)).map(shade).sum::<usize>()))
        });
    }
    group.finish();

    let scene = Scene::default_scene();
    let mut group = c.benchmark_group("visibility_1080p");
    group.sample_size(10);
    group.bench_function("default", |b| b.iter(|| black_box(gbuffer_rows(&scene))));
    group.finish();

    let mut group = c.benchmark_group("shade_1080p_default_scene");
    group.sample_size(10);
    let rows = gbuffer_rows(&scene);
    let tables = MaterialTables::new(LtcTable::ggx(), &scene.materials);
    let lights: Vec<_> = scene.lights.iter().map(|l| KernelLight::new(l, scene.camera.position)).collect();
    group.bench_function("4_lights", |b| b.iter(|| black_box(shade_rows(&rows, &tables, &lights, &mut out))));
    group.finish();

    let mut group = c.benchmark_group("render_cpu_1080p");
    group.sample_size(10);
    group.bench_function("default", |b| {
        b.iter(|| black_box(render_cpu(&scene, W, H, &polylight::ShadingOptions::default())))
    });
    let mut cache = VisibilityCache::new();
    group.bench_function("default_rays_reused", |b| {
        b.iter(|| black_box(render_cpu_reusing(&scene, W, H, &polylight::ShadingOptions::default(), &mut cache)));
    });
    let mut cache = VisibilityCache::new();
    group.bench_function("default_image_recycled", |b| {
        b.iter(|| {
            cache.forget();
            let render = render_cpu_reusing(&scene, W, H, &polylight::ShadingOptions::default(), &mut cache);
            cache.recycle(black_box(render).image);
        });
    });
    group.finish();

    let mut group = c.benchmark_group("render_cpu_1080p_one_light");
    group.sample_size(10);
    for (name, light) in one_light_cases() {
        let scene = floor_scene(&light);
        group.bench_function(name, |b| {
            b.iter(|| black_box(render_cpu(&scene, W, H, &polylight::ShadingOptions::default())))
        });
    }
    // The quad through the scalar f64 path (as the shapes go), for scale.
    let scene = floor_scene(&one_light_cases()[1].1);
    group.bench_function("quad_scalar_path", |b| {
        b.iter(|| black_box(render_cpu_f64(&scene, W, H, &polylight::ShadingOptions::default())))
    });
    group.finish();

    let mut group = c.benchmark_group("render_270p");
    group.sample_size(10);
    group.bench_function("simd", |b| {
        b.iter(|| black_box(render_cpu(&scene, 480, 270, &polylight::ShadingOptions::default())))
    });
    group.bench_function("scalar", |b| {
        b.iter(|| black_box(render_cpu_f64(&scene, 480, 270, &polylight::ShadingOptions::default())))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
