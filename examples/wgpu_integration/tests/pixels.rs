//! Renders the example on the GPU (lavapipe in CI) and checks its pixels against polylight's
//! f64 shading of the same points: each pixel's camera ray is intersected with the floor and
//! the box on the host in f64, and the hit is shaded by `polylight::shade` (the quad) and
//! `polylight::shade_shape` (the tube) with the same material and radiance. Skips without a
//! GPU adapter (fails instead with `POLYLIGHT_REQUIRE_GPU=1`).

use glam::{DVec3, DVec4};
use polylight::{LtcTable, Polygon, ShadingFrame, Sides, shade, shade_shape};
use wgpu_integration::*;

const WIDTH: u32 = 96;
const HEIGHT: u32 = 54;

/// Tolerances, per channel, of `|gpu - cpu| / max(|cpu|, 1e-3 x mean of the CPU values)`, as
/// `crates/polylight-gpu/tests/parity.rs` (whose reasons carry over: the same modules and table):
///
/// - Median <= 1e-5: f32 rounding over the ~100 operations per light plus the rational edge
///   integral's error (<= 1.5e-6 relative per edge).
/// - 99th percentile <= 2e-3: GPU bilinear filtering of the table (8-bit weights on most GPUs;
///   llvmpipe filters in f32) and f32 conditioning where a contour sum cancels.
/// - Every pixel <= 2.5e-2: a light crossing a point's horizon is cut where the f32 and f64
///   horizons differ by rounding.
///
/// Here the GPU's shading point is also the rasteriser's interpolated position, not the f64
/// ray hit (a difference of f32 rounding, ~1e-7 of the distance to the camera). Pixels whose
/// ray or any neighbour's hits another face are silhouettes (the f32 and f64 hits may differ)
/// and are skipped. The f16 table fallback adds 5e-3 to the p99 and maximum bounds.
const MEDIAN_TOLERANCE: f64 = 1e-5;
const P99_TOLERANCE: f64 = 2e-3;
const MAX_TOLERANCE: f64 = 2.5e-2;

/// The nearest hit of the ray `o + t d`: `(face, point, normal)`, face 0 the floor, 1..=6 the
/// box's faces.
fn hit(o: DVec3, d: DVec3) -> Option<(u32, DVec3, DVec3)> {
    let mut best: Option<(f64, u32, DVec3)> = None;
    let t = -o.y / d.y;
    let p = o + d * t;
    if t > 0.0 && p.x.abs() <= FLOOR && p.z.abs() <= FLOOR {
        best = Some((t, 0, DVec3::Y));
    }
    // The box by slabs: the entry is the largest of the three near planes.
    let (t0, t1) = ((BOX[0] - o) / d, (BOX[1] - o) / d);
    let (near, far) = (t0.min(t1), t0.max(t1));
    let (enter, exit) = (near.max_element(), far.min_element());
    if enter <= exit && enter > 0.0 && best.is_none_or(|b| enter < b.0) {
        let axis = (0..3).find(|&i| near[i] == enter).expect("the entry plane");
        let mut n = DVec3::ZERO;
        n[axis] = -d[axis].signum();
        best = Some((enter, 1 + 2 * axis as u32 + u32::from(n[axis] > 0.0), n));
    }
    best.map(|(t, face, n)| (face, o + d * t, n))
}

/// The camera ray through `(x, y)` in pixels from the top left (pixel centres at +0.5).
fn ray(x: f64, y: f64) -> (DVec3, DVec3) {
    let inv = view_proj(WIDTH, HEIGHT).inverse();
    let ndc = |z| {
        let p = inv * DVec4::new(2.0 * x / f64::from(WIDTH) - 1.0, 1.0 - 2.0 * y / f64::from(HEIGHT), z, 1.0);
        p.truncate() / p.w
    };
    (CAMERA.0, (ndc(1.0) - ndc(0.0)).normalize())
}

/// The f64 shading of the hit `p` (normal `n`, diffuse `colour`), seen from the eye.
fn shade_f64(p: DVec3, n: DVec3, colour: [f32; 3]) -> [f64; 3] {
    let table = LtcTable::ggx();
    let ((alpha, f0), view) = (MATERIAL, CAMERA.0 - p);
    let frame = ShadingFrame::new(n, view).expect("a visible point faces the camera");
    let ((corners, _, quad_radiance), (tube, tube_radiance)) = (quad_light(), tube_light());
    let quad = Polygon::new(&corners.map(|c| frame.to_local(c - p))).expect("a valid quad");
    let q = shade(table, alpha, f0, frame.local_view(), &quad, Sides::One);
    let t = shade_shape(table, alpha, f0, frame.local_view(), &tube.relative_to(p, frame.to_local_matrix()));
    [0, 1, 2].map(|k| {
        let kd = f64::from(colour[k]);
        quad_radiance[k] * (kd * q.diffuse + q.specular) + tube_radiance[k] * (kd * t.diffuse + t.specular)
    })
}

/// Whether `render`'s adapter gets the f16 table (no `FLOAT32_FILTERABLE`).
fn table_is_f16() -> bool {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default())).expect("the adapter render used");
    !adapter.features().contains(wgpu::Features::FLOAT32_FILTERABLE)
}

#[test]
fn pixels_match_polylight_in_f64() {
    let pixels = match render(WIDTH, HEIGHT) {
        Ok(pixels) => pixels,
        Err(e) if e.downcast_ref::<wgpu::RequestAdapterError>().is_some() => {
            assert!(std::env::var("POLYLIGHT_REQUIRE_GPU").as_deref() != Ok("1"), "POLYLIGHT_REQUIRE_GPU=1: {e:#}");
            eprintln!("\n*** pixels_match_polylight_in_f64: SKIPPED, {e:#} ***\n");
            return;
        }
        Err(e) => panic!("{e:#}"),
    };
    let face = |x: f64, y: f64| {
        let (o, d) = ray(x, y);
        hit(o, d).map(|h| h.0)
    };
    let (mut cpu, mut gpu, mut silhouettes, mut background) = (Vec::new(), Vec::new(), 0, 0);
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let g = pixels[(y * WIDTH + x) as usize];
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let (o, d) = ray(cx, cy);
            let here = hit(o, d);
            let neighbours = [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)].map(|(dx, dy)| face(cx + dx, cy + dy));
            if neighbours.iter().any(|f| *f != here.map(|h| h.0)) {
                silhouettes += 1;
                continue;
            }
            let Some((face, p, n)) = here else {
                assert_eq!(g[3], 0.0, "pixel ({x}, {y}): the GPU drew where the host ray misses");
                background += 1;
                continue;
            };
            assert_eq!(g[3], 1.0, "pixel ({x}, {y}): the host ray hits face {face}, the GPU drew nothing");
            cpu.push(shade_f64(p, n, COLOURS[usize::from(face > 0)]));
            gpu.push([g[0], g[1], g[2]].map(f64::from));
        }
    }
    let mean = cpu.iter().flatten().sum::<f64>() / (3 * cpu.len()) as f64;
    let mut errors: Vec<(f64, usize)> = Vec::new();
    for (i, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        assert!(g.iter().all(|v| v.is_finite()), "non-finite GPU pixel {g:?}");
        errors.extend((0..3).map(|k| ((g[k] - c[k]).abs() / c[k].abs().max(1e-3 * mean), i)));
    }
    errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    let q = |f: f64| errors[((errors.len() - 1) as f64 * f) as usize].0;
    let (max, worst) = *errors.last().expect("pixels compared");
    eprintln!(
        "pixels compared {} (silhouettes skipped {silhouettes}, background {background}), mean {mean:.3e}; relative \
         error median {:.2e} p99 {:.2e} max {max:.2e} (cpu {:?} gpu {:?})",
        cpu.len(),
        q(0.5),
        q(0.99),
        cpu[worst],
        gpu[worst]
    );
    assert!(cpu.len() > (WIDTH * HEIGHT / 3) as usize, "only {} pixels hit the scene", cpu.len());
    let extra = if table_is_f16() { 5e-3 } else { 0.0 };
    assert!(q(0.5) <= MEDIAN_TOLERANCE, "median relative error {:.3e}", q(0.5));
    assert!(q(0.99) <= P99_TOLERANCE + extra, "p99 relative error {:.3e}", q(0.99));
    assert!(max <= MAX_TOLERANCE + extra, "max relative error {max:.3e}");
}
