//! CPU-GPU parity: the default scene and every scene in the repository's `scenes/` folder
//! (shapes.toml: one light of every shape), rendered small by both renderers and compared per
//! pixel, with exact clipping and with the sphere approximation, plus a scene with non-convex
//! lights for the general clipping path, in every specular mode. Skips without a GPU adapter
//! (fails instead with `POLYLIGHT_REQUIRE_GPU=1`).

mod common;

use polylight::{Horizon, LtcTable, ShadingOptions, SpecularMode};
use polylight_gpu::{GpuRender, GpuRenderer};
use polylight_render::cpu::{render_cpu_f64, shade_point};
use polylight_render::{CameraRays, HdrImage, Scene, SceneGeometry};
use std::path::PathBuf;

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// The object index + 1 each CPU ray hits (0: none), by casting against one object at a time
/// and keeping the nearest: the CPU's own intersection code, with the object kept.
fn cpu_objects(scene: &Scene) -> Vec<u32> {
    let rays = CameraRays::new(&scene.camera, WIDTH, HEIGHT);
    let single: Vec<SceneGeometry> = scene
        .objects
        .iter()
        .map(|o| SceneGeometry::new(&Scene { objects: vec![o.clone()], ..scene.clone() }))
        .collect();
    let mut ids = Vec::with_capacity((WIDTH * HEIGHT) as usize);
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let ray = rays.ray(x, y);
            let mut best: Option<(f64, u32)> = None;
            for (i, g) in single.iter().enumerate() {
                if let Some(hit) = g.intersect(&ray)
                    && best.is_none_or(|(t, _)| hit.t < t)
                {
                    best = Some((hit.t, i as u32 + 1));
                }
            }
            ids.push(best.map_or(0, |(_, id)| id));
        }
    }
    ids
}

fn scenes() -> Vec<(String, Scene)> {
    let mut out = vec![("default".to_owned(), Scene::default_scene())];
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        // default.toml is Scene::default_scene(), already in the list.
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && !p.ends_with("default.toml"))
        .collect();
    files.sort();
    for path in files {
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        out.push((path.file_name().unwrap().to_string_lossy().into_owned(), scene));
    }
    out
}

/// Tolerances, per channel, of `|gpu - cpu| / max(|cpu|, 1e-3 x mean of the CPU image)` (the
/// floor keeps near-black pixels from dominating, as `polylight compare` does). The CPU side is
/// the f64 scalar reference `render_cpu_f64` (exact atan2 edge integrals).
///
/// - Median <= 1e-5: f32 rounding (2^-24 = 6e-8) over the ~100 operations per light, plus the
///   rational edge integral's error (<= 1.5e-6 relative per edge, the core crate's test).
///   Measured on llvmpipe: <= 2.3e-6 on every scene.
/// - 99th percentile <= 2e-3: hardware bilinear filtering quantises weights to 8 bits on
///   most GPUs (a host emulation moves the default scene's worst grazing highlight by 1.1e-3;
///   llvmpipe filters in f32), plus f32 conditioning where the contour sum cancels (narrow
///   lobes, small lights: the error grows with distance / size). Measured: <= 3.8e-4.
/// - Every pixel <= 2.5e-2: a light crossing a point's horizon is cut where the f32 and f64
///   horizons differ by rounding; the worst, a 2 cm light (tiny.toml) at the horizon of a
///   sphere point of radiance 3e-4, is 1.1e-2 on llvmpipe.
/// - With the Rgba16Float table fallback every table entry is rounded by up to 2^-11, so the
///   percentile and maximum bounds get 5e-3 more (not exercised on llvmpipe, which has
///   FLOAT32_FILTERABLE).
const MEDIAN_TOLERANCE: f64 = 1e-5;
const P99_TOLERANCE: f64 = 2e-3;
const MAX_TOLERANCE: f64 = 2.5e-2;
const F16_TABLE_EXTRA: f64 = 5e-3;

/// Pixels where the two renderers hit different objects (f32 vs f64 ray tests at silhouettes)
/// are excluded from the comparison; there may be at most 0.5% of them (measured: 0 on every
/// scene at 160x90), and each must be on an object boundary of the CPU image (a 4-neighbour
/// hits something else), i.e. really a silhouette.
const MAX_SILHOUETTE_FRACTION: f64 = 0.005;

fn on_boundary(ids: &[u32], i: usize) -> bool {
    let (x, y) = ((i as u32 % WIDTH) as i64, (i as u32 / WIDTH) as i64);
    [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|(dx, dy)| {
        let (nx, ny) = (x + dx, y + dy);
        (0..i64::from(WIDTH)).contains(&nx)
            && (0..i64::from(HEIGHT)).contains(&ny)
            && ids[(nx + ny * i64::from(WIDTH)) as usize] != ids[i]
    })
}

#[test]
fn gpu_matches_cpu_on_every_scene() {
    let Some(gpu) = common::renderer("gpu_matches_cpu_on_every_scene") else { return };
    eprintln!("adapter {} ({:?}), table {:?}", gpu.adapter_name(), gpu.backend(), gpu.table_format());
    let mut all = scenes();
    all.push(("non-convex lights".to_owned(), scene_with_non_convex_lights()));
    for (name, scene) in all {
        let cpu = render_cpu_f64(&scene, WIDTH, HEIGHT, &ShadingOptions::default());
        let g = gpu.render_detailed(&scene, WIDTH, HEIGHT).unwrap_or_else(|e| panic!("{name}: {e}"));
        compare(&name, &gpu, &scene, &cpu.image, &g);
    }
}

/// The polygon lights of every scene by the sphere approximation
/// (`GpuRenderer::set_shading` with `Horizon::SphereApproximation`) against the CPU renderer's f64
/// `shade_point` in the same mode (the core's
/// `SpecularLobe::integrate_with(.., Horizon::SphereApproximation)` and
/// `transformed_sphere_form_factor(.., I)`, with `shade_point`'s early-outs), shape lights
/// and textured quads as `shade_point` shades them. Same method and tolerances as the clipped
/// parity: the shader's sums are the same edge integrals, unclipped, through horizon.wgsl's
/// closed form (tests/shape_functions.rs bounds its f32 error far below these).
#[test]
fn gpu_sphere_approximation_matches_the_core() {
    let Some(mut gpu) = common::renderer("gpu_sphere_approximation_matches_the_core") else { return };
    let options = ShadingOptions::default().with_horizon(Horizon::SphereApproximation);
    gpu.set_shading(&options);
    for (name, scene) in scenes() {
        let rays = CameraRays::new(&scene.camera, WIDTH, HEIGHT);
        let geometry = SceneGeometry::new(&scene);
        let mut cpu = HdrImage::black(WIDTH, HEIGHT);
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let ray = rays.ray(x, y);
                if let Some(hit) = geometry.intersect(&ray) {
                    let rgb = shade_point(&scene, &options, &hit, ray.origin);
                    cpu.pixels[(x + y * WIDTH) as usize] = rgb.as_vec3().to_array();
                }
            }
        }
        let g = gpu.render_detailed(&scene, WIDTH, HEIGHT).unwrap_or_else(|e| panic!("{name}: {e}"));
        compare(&format!("{name} (sphere approximation)"), &gpu, &scene, &cpu, &g);
    }
}

/// `GpuRenderer::set_shading` with another table (the shipped one resampled at 32x32 cells):
/// the GPU uploads and reads it (uv mapping by the table's own size), matching the CPU's f64
/// image with the same table within the clipped parity's tolerances, and its image is not the
/// shipped table's. Setting the shipped options back restores the default image bit for bit.
#[test]
fn gpu_shades_with_the_table_it_is_given() {
    let Some(mut gpu) = common::renderer("gpu_shades_with_the_table_it_is_given") else { return };
    let table = LtcTable::ggx().resampled(32).unwrap();
    let options = ShadingOptions::default().with_table(table).unwrap();
    let scene = Scene::default_scene();
    let default = gpu.render(&scene, WIDTH, HEIGHT).unwrap();
    gpu.set_shading(&options);
    let g = gpu.render_detailed(&scene, WIDTH, HEIGHT).unwrap();
    let cpu = render_cpu_f64(&scene, WIDTH, HEIGHT, &options);
    compare("default scene, 32x32 table", &gpu, &scene, &cpu.image, &g);
    let changed = fraction_beyond(&g.image, &default, 1e-3);
    assert!(changed > 0.05, "the 32x32 table changed only {changed:.3} of the channels by over 0.1%");
    gpu.set_shading(&ShadingOptions::default());
    assert!(gpu.render(&scene, WIDTH, HEIGHT).unwrap() == default, "the shipped table was not restored");
}

/// The default scene with two non-convex lights: the general clipping path (`integrate_light`,
/// star terms), which no light of `scenes/` takes (all are convex). A one-sided L behind the
/// spheres crosses their horizons and the floor's. A two-sided U through the floor between the
/// camera and the objects lights the floor from the viewer's side, where M^-1 takes the
/// horizon-clipped contour below z = 0 again, so the second clip's closing terms carry most of
/// its light (measured on llvmpipe: without them the p99 error is 5.4e-3, the maximum 0.19).
fn scene_with_non_convex_lights() -> Scene {
    let mut toml = std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.toml"))
        .unwrap_or_else(|e| panic!("default.toml: {e}"));
    toml.push_str(
        "\n[[light]]\nvertices = [[-0.6, -0.3, 0.8], [0.6, -0.3, 0.8], [0.6, 0.1, 0.8], [-0.2, 0.1, 0.8], \
         [-0.2, 0.9, 0.8], [-0.6, 0.9, 0.8]]\ncolor = [1.0, 0.8, 0.6]\nintensity = 4.0\n\
         \n[[light]]\nvertices = [[-2.8, -0.3, 2.5], [-1.2, -0.3, 2.5], [-1.2, 1.0, 2.5], [-1.7, 1.0, 2.5], \
         [-1.7, 0.3, 2.5], [-2.3, 0.3, 2.5], [-2.3, 1.0, 2.5], [-2.8, 1.0, 2.5]]\ncolor = [0.6, 0.8, 1.0]\n\
         intensity = 4.0\ntwo_sided = true\n",
    );
    let scene = Scene::parse(&toml, "non-convex").unwrap_or_else(|e| panic!("{e}"));
    for light in &scene.lights[scene.lights.len() - 2..] {
        assert!(
            !polylight_gpu::gpu_types::is_convex(&light.vertices, light.normal()),
            "the added lights must be non-convex"
        );
    }
    scene
}

/// The fraction of channels whose relative difference (the floor of [`compare`]) exceeds `bound`.
fn fraction_beyond(a: &HdrImage, b: &HdrImage, bound: f64) -> f64 {
    let mean: f64 = b.pixels.iter().flatten().map(|&c| f64::from(c)).sum::<f64>() / (3 * b.pixels.len()) as f64;
    let values = a.pixels.iter().flatten().zip(b.pixels.iter().flatten());
    let beyond =
        values.filter(|(x, y)| (f64::from(**x) - f64::from(**y)).abs() > bound * f64::from(y.abs()).max(1e-3 * mean));
    beyond.count() as f64 / (3 * a.pixels.len()) as f64
}

/// Every scene, and one with non-convex lights, with per-light specular in each per-light
/// mode (`GpuRenderer::set_specular`, shaders/per_light.wgsl) against the CPU's f64
/// `render_cpu_f64(.., mode)` (`polylight::PerLightLobe` per light), by the same method
/// and tolerances: the shader's direction is the same vector form factor summed in f32, and
/// the GGX and LTC densities are the core's formulas. A run that ignored the mode, or swapped
/// two modes, fails: on the default scene the CPU images of any two modes (the table's
/// included) differ by more than the p99 bound in over 2% of channels (checked first).
#[test]
fn gpu_per_light_matches_the_core() {
    let Some(mut gpu) = common::renderer("gpu_per_light_matches_the_core") else { return };
    let modes = [SpecularMode::PER_LIGHT, SpecularMode::PER_LIGHT_FRESNEL, SpecularMode::PER_LIGHT_LOBE];
    let scene = Scene::default_scene();
    let images: Vec<HdrImage> = [SpecularMode::TABLE]
        .iter()
        .chain(&modes)
        .map(|&mode| {
            render_cpu_f64(&scene, WIDTH, HEIGHT, &ShadingOptions::default().with_specular(mode).unwrap()).image
        })
        .collect();
    for i in 0..images.len() {
        for j in 0..i {
            let fraction = fraction_beyond(&images[i], &images[j], P99_TOLERANCE);
            assert!(fraction > 0.02, "modes {i} and {j} differ beyond the p99 bound in only {fraction:.4} of channels");
        }
    }
    let non_convex = scene_with_non_convex_lights();
    let lit = fraction_beyond(
        &render_cpu_f64(&non_convex, WIDTH, HEIGHT, &ShadingOptions::default().with_specular(modes[0]).unwrap()).image,
        &images[1],
        0.01,
    );
    assert!(lit > 0.05, "the non-convex lights move only {lit:.4} of the channels by 1%");
    let mut all = scenes();
    all.push(("non-convex lights".to_owned(), non_convex));
    for mode in modes {
        gpu.set_shading(&ShadingOptions::default().with_specular(mode).unwrap());
        for (name, scene) in &all {
            let cpu = render_cpu_f64(scene, WIDTH, HEIGHT, &ShadingOptions::default().with_specular(mode).unwrap());
            let g = gpu.render_detailed(scene, WIDTH, HEIGHT).unwrap_or_else(|e| panic!("{name}: {e}"));
            compare(&format!("{name} ({mode})"), &gpu, scene, &cpu.image, &g);
        }
    }
}

/// Compares a GPU render with the CPU's f64 image of the same scene by the method and
/// tolerances above (pixels hitting different objects excluded, at silhouettes only).
fn compare(name: &str, gpu: &GpuRenderer, scene: &Scene, cpu: &HdrImage, g: &GpuRender) {
    let extra = if gpu.table_format() == polylight_gpu::TableFormat::Rgba16Float { F16_TABLE_EXTRA } else { 0.0 };
    let ids = cpu_objects(scene);
    assert_eq!(g.non_finite_pixels, 0, "{name}: non-finite GPU pixels");
    assert!(g.image.pixels.iter().flatten().all(|c| c.is_finite()), "{name}: NaN in the GPU image");
    let mean: f64 = cpu.pixels.iter().flatten().map(|&c| f64::from(c)).sum::<f64>() / (3 * cpu.pixels.len()) as f64;
    let mut silhouettes = 0;
    let mut errors: Vec<f64> = Vec::new();
    let mut worst = (0.0f64, 0usize);
    for (i, (c, gp)) in cpu.pixels.iter().zip(&g.image.pixels).enumerate() {
        if ids[i] != g.objects[i] {
            assert!(
                on_boundary(&ids, i),
                "{name}: pixel {i} hits object {} on the GPU, {} on the CPU, away from any silhouette",
                g.objects[i],
                ids[i]
            );
            silhouettes += 1;
            continue;
        }
        for k in 0..3 {
            let (c, gv) = (f64::from(c[k]), f64::from(gp[k]));
            let rel = (gv - c).abs() / c.abs().max(1e-3 * mean);
            errors.push(rel);
            if rel > worst.0 {
                worst = (rel, i);
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let q = |f: f64| errors[((errors.len() - 1) as f64 * f) as usize];
    let (wx, wy) = (worst.1 as u32 % WIDTH, worst.1 as u32 / WIDTH);
    eprintln!(
        "{name}: silhouette pixels {silhouettes}, relative error median {:.2e} p99 {:.2e} max {:.2e} at ({wx}, {wy}): cpu {:?} gpu {:?}",
        q(0.5),
        q(0.99),
        worst.0,
        cpu.pixels[worst.1],
        g.image.pixels[worst.1]
    );
    let fraction = f64::from(silhouettes) / f64::from(WIDTH * HEIGHT);
    assert!(fraction <= MAX_SILHOUETTE_FRACTION, "{name}: {silhouettes} silhouette pixels");
    assert!(q(0.5) <= MEDIAN_TOLERANCE, "{name}: median relative error {:.3e}", q(0.5));
    assert!(q(0.99) <= P99_TOLERANCE + extra, "{name}: p99 relative error {:.3e}", q(0.99));
    assert!(worst.0 <= MAX_TOLERANCE + extra, "{name}: max relative error {:.3e} at ({wx}, {wy})", worst.0);
}
