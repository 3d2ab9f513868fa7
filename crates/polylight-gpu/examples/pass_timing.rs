//! Where the time of a 1080p frame goes, pass by pass (each submitted alone, fastest of 12
//! runs): the benchmark's floor under one quad light, and with no lights; then the shading pass
//! under 8 lights of each kind (quad, quad by the sphere approximation, tube, capped tube, disk,
//! ellipse, sphere, textured quad) over the same floor, with the lights' cost (the shading pass
//! minus the 0-light one) relative to the quads'; then the sphere approximation's closed form
//! against a 64x64 `SphereTable` texture fetch in a compute kernel (time and error).
//!
//! `XDG_RUNTIME_DIR=$(mktemp -d) cargo run --release -p polylight-gpu --example pass_timing [-- KIND...]`
//!
//! With KINDs (`tube`, `capped tube`, `disk`, `ellipse`, `sphere`, `textured quad`, or `none`)
//! only those are timed beside the quads and the 0-light pass, and the sphere table is skipped:
//! a quicker A/B of two builds.

use polylight::Horizon;
use polylight::horizon::{SphereTable, sphere_form_factor};
use polylight_gpu::shaders::SHAPE_FUNCTIONS_WGSL;
use polylight_gpu::{GpuRenderer, Pass};
use polylight_render::Scene;
use std::path::Path;
use std::time::Instant;
use wgpu::util::DeviceExt;

/// The benchmark's floor (`benches/frame.rs`), without its light.
const FLOOR: &str = "[camera]\nposition = [0, 3, 6]\nlook_at = [0, 0, 0]\nfov_y_deg = 50\n\n\
    [[material]]\nname = \"floor\"\nbase_color = [0.5, 0.5, 0.5]\nroughness = 0.3\n\n\
    [[object]]\nshape = \"plane\"\nscale = [20, 1, 20]\nmaterial = \"floor\"\n";

/// The benchmark's quad: 2.5 m up, facing down.
const QUAD: &str = "[[light]]\nshape = \"rectangle\"\ntranslation = [0, 2.5, -1]\nrotation_deg = [90, 0, 0]\n\
    scale = [0.3, 0.3, 1]\nintensity = 20\n";

/// Lights per kind in the per-shape timing: enough that the lights, not the rest of the pass,
/// dominate its time, so `pass - 0-light pass` is well above the machine's noise.
const PER_KIND: usize = 8;

/// `PER_KIND` lights of one kind (`quad`, `tube`, `capped tube`, `disk`, `ellipse`, `sphere`,
/// `textured quad`), each about the benchmark quad's size, 2.5 m up in the benchmark's grid.
fn lights_of(kind: &str) -> String {
    let side = (PER_KIND as f64).sqrt().ceil() as usize;
    let mut toml = String::new();
    for i in 0..PER_KIND {
        let x = ((i % side) as f64 - (side - 1) as f64 / 2.0) * 1.2;
        let z = ((i / side) as f64 - (side - 1) as f64 / 2.0) * 1.2 - 1.0;
        let intensity = 20.0 / PER_KIND as f64;
        let light = match kind {
            "quad" => format!(
                "shape = \"rectangle\"\ntranslation = [{x}, 2.5, {z}]\nrotation_deg = [90, 0, 0]\nscale = [0.3, 0.3, 1]"
            ),
            "tube" | "capped tube" => format!(
                "shape = \"tube\"\np0 = [{}, 2.5, {z}]\np1 = [{}, 2.5, {z}]\nradius = 0.05\ncaps = {}",
                x - 0.3,
                x + 0.3,
                kind == "capped tube"
            ),
            "disk" => format!("shape = \"disk\"\ncenter = [{x}, 2.5, {z}]\nnormal = [0, -1, 0]\nradius = 0.17"),
            "ellipse" => {
                format!("shape = \"ellipse\"\ncenter = [{x}, 2.5, {z}]\naxis_u = [0.3, 0, 0]\naxis_v = [0, 0, 0.1]")
            }
            "sphere" => format!("shape = \"sphere\"\ncenter = [{x}, 2.5, {z}]\nradius = 0.15"),
            _ => format!(
                "vertices = [[{}, 2.5, {}], [{}, 2.5, {}], [{}, 2.5, {}], [{}, 2.5, {}]]\ntexture = \"assets/stained_glass.png\"",
                x - 0.3,
                z - 0.3,
                x + 0.3,
                z - 0.3,
                x + 0.3,
                z + 0.3,
                x - 0.3,
                z + 0.3
            ),
        };
        toml.push_str(&format!("\n[[light]]\n{light}\nintensity = {intensity}\n"));
    }
    toml
}

/// CPU seconds of this process so far (all threads; llvmpipe's rasteriser threads included),
/// from `/proc/self/stat` (utime + stime, 100 ticks a second on Linux). CPU time is steadier
/// than wall time on a machine shared with other work.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesised command name: state is field 3, utime 14, stime 15.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = rest.split_whitespace().map(|x| x.parse().unwrap_or(0.0)).collect();
    if f.len() > 12 { (f[11] + f[12]) / 100.0 } else { f64::NAN }
}

/// (fastest wall ms, mean CPU ms) of `f` over 12 runs after one warm-up.
fn time_ms(mut f: impl FnMut()) -> (f64, f64) {
    f();
    let runs = 12;
    let cpu = cpu_seconds();
    let mut fastest = f64::INFINITY;
    for _ in 0..runs {
        let s = Instant::now();
        f();
        fastest = fastest.min(s.elapsed().as_secs_f64() * 1e3);
    }
    (fastest, (cpu_seconds() - cpu) * 1e3 / f64::from(runs))
}

fn show((wall, cpu): (f64, f64)) -> String {
    format!("{wall:.1} ms (CPU {cpu:.0} ms)")
}

fn main() {
    let gpu = GpuRenderer::new().expect("an adapter");
    println!("{} ({:?})", gpu.adapter_name(), gpu.backend());
    let one = Scene::parse(&format!("{FLOOR}\n{QUAD}"), "pass_timing").expect("valid scene");
    let mut none = one.clone();
    none.lights.clear();
    let (w, h) = (1920, 1080);
    for (name, scene) in [("1 quad", &one), ("0 lights", &none)] {
        let frame = gpu.prepare(scene, w, h).expect("prepare");
        let pass = |p| time_ms(|| frame.draw_pass(p).expect("draw"));
        let (clears, visibility) = (pass(Pass::Clears), pass(Pass::Visibility));
        let shade = pass(Pass::Shade);
        let whole = time_ms(|| frame.draw().expect("draw"));
        println!(
            "{name} at {w}x{h}: clears {}, visibility with clears {}, shade {}, whole frame {}",
            show(clears),
            show(visibility),
            show(shade),
            show(whole)
        );
    }
    let kinds: Vec<String> = std::env::args().skip(1).collect();
    per_shape(&gpu, &none, w, h, &kinds);
    if kinds.is_empty() {
        sphere_table_vs_closed_form(&gpu);
    }
}

/// The shading pass under `PER_KIND` lights of each kind (`only` those, if any are named), and
/// their cost relative to quads'.
/// The cases are timed interleaved, one pass each per round, keeping each case's fastest over
/// `ROUNDS` rounds: on a machine shared with other work, load spikes then hit every case alike.
fn per_shape(gpu: &GpuRenderer, none: &Scene, w: u32, h: u32, only: &[String]) {
    const ROUNDS: usize = 5;
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let scene = |kind: &str| {
        Scene::parse_in(&format!("{FLOOR}{}", lights_of(kind)), kind, &assets).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut cases: Vec<(String, Scene, Horizon)> = vec![
        ("0 lights".into(), none.clone(), Horizon::Clip),
        ("quad".into(), scene("quad"), Horizon::Clip),
        ("quad, sphere approx.".into(), scene("quad"), Horizon::SphereApproximation),
    ];
    let all = ["tube", "capped tube", "disk", "ellipse", "sphere", "textured quad"];
    for kind in all.into_iter().filter(|k| only.is_empty() || only.iter().any(|o| o == k)) {
        cases.push((kind.into(), scene(kind), Horizon::Clip));
    }
    let frames: Vec<_> = cases
        .iter()
        .map(|(_, scene, horizon)| {
            let mut frame = gpu.prepare(scene, w, h).expect("prepare");
            frame.set_horizon(*horizon);
            frame.draw_pass(Pass::Shade).expect("draw");
            frame
        })
        .collect();
    let mut fastest = vec![f64::INFINITY; frames.len()];
    let mut cpu = vec![0.0; frames.len()];
    for _ in 0..ROUNDS {
        for ((frame, best), cpu) in frames.iter().zip(&mut fastest).zip(&mut cpu) {
            let (s, c) = (Instant::now(), cpu_seconds());
            frame.draw_pass(Pass::Shade).expect("draw");
            *best = best.min(s.elapsed().as_secs_f64() * 1e3);
            *cpu += (cpu_seconds() - c) * 1e3 / ROUNDS as f64;
        }
    }
    let (base, quad_cost) = (fastest[0], fastest[1] - fastest[0]);
    let (base_cpu, quad_cpu) = (cpu[0], cpu[1] - cpu[0]);
    println!(
        "shading pass at {w}x{h}, {PER_KIND} lights of one kind, fastest wall time of {ROUNDS} interleaved rounds and mean CPU time \
         (light cost = pass - 0-light pass):"
    );
    for (((name, _, _), ms), cpu) in cases.iter().zip(&fastest).zip(&cpu) {
        println!(
            "  {name:<22} pass {ms:7.1} ms = {:.2}x the quad pass, light cost {:6.1} ms = {:.2}x the quad's; \
             CPU {cpu:6.0} ms, light cost {:.2}x the quad's",
            ms / fastest[1],
            ms - base,
            (ms - base) / quad_cost,
            (cpu - base_cpu) / quad_cpu
        );
    }
}

/// The compute kernel of the closed-form vs table comparison: for each vector form factor,
/// `sphere_form_factor` (mode 0) or the 64x64 table's bilinear fetch times |F| (mode 1).
const KERNEL: &str = r"
@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<f32>;
@group(0) @binding(2) var table: texture_2d<f32>;
@group(0) @binding(3) var table_sampler: sampler;
struct Params { mode: u32, repeats: u32, pad0: u32, pad1: u32 }
@group(0) @binding(4) var<uniform> params: Params;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&inputs) {
        return;
    }
    var f = inputs[i].xyz;
    var sum = 0.0;
    // Several dependent evaluations per invocation, so the kernel's cost is the function's.
    for (var k = 0u; k < params.repeats; k++) {
        var v = 0.0;
        if params.mode == 0u {
            v = sphere_form_factor(f);
        } else {
            let len = length(f);
            let n = 64.0;
            let uv = vec2<f32>(f.z / len * 0.5 + 0.5, min(len, 1.0)) * (n - 1.0) / n + 0.5 / n;
            v = len * textureSampleLevel(table, table_sampler, uv, 0.0).x;
        }
        sum += v;
        f = f * (1.0 + 1e-7 * v);
    }
    outputs[i] = sum;
}
";

/// Times the closed form against the table on the adapter, and compares both with the f64
/// closed form on the host.
fn sphere_table_vs_closed_form(gpu: &GpuRenderer) {
    let (device, queue) = (gpu.device(), gpu.queue());
    // Vector form factors of caps around the horizon: |F| in (0, 1], direction anywhere above
    // cos theta = -0.6 (the straddling and just-above cases the closed form branches on).
    let count = 1 << 20;
    let mut seed = 0x1234_5678_u64;
    let mut next = || {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let inputs: Vec<[f32; 4]> = (0..count)
        .map(|_| {
            let len = next().max(1e-4);
            let z = -0.6 + 1.6 * next();
            let phi = std::f64::consts::TAU * next();
            let s = (1.0 - z * z).sqrt();
            [(len * s * phi.cos()) as f32, (len * s * phi.sin()) as f32, (len * z) as f32, 0.0]
        })
        .collect();
    let sphere_table = SphereTable::new(64);
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("sphere table"),
            size: wgpu::Extent3d { width: 64, height: 64, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(sphere_table.cells()),
    );
    let filterable = device.features().contains(wgpu::Features::FLOAT32_FILTERABLE);
    if !filterable {
        println!("sphere table vs closed form: skipped (no FLOAT32_FILTERABLE)");
        return;
    }
    let view = texture.create_view(&Default::default());
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("sphere table vs closed form"),
        source: wgpu::ShaderSource::Wgsl(format!("{SHAPE_FUNCTIONS_WGSL}{KERNEL}").into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: bytemuck::cast_slice(&inputs),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (count * 4) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let run = |mode: u32, repeats: u32, read: bool| -> Vec<f32> {
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&[mode, repeats, 0, 0]),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(&sampler) },
                wgpu::BindGroupEntry { binding: 4, resource: params.as_entire_binding() },
            ],
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups((count as u32).div_ceil(64), 1, 1);
        }
        if read {
            encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
        }
        queue.submit([encoder.finish()]);
        if !read {
            device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
            return Vec::new();
        }
        let slice = readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map"));
        device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
        let out = bytemuck::pod_collect_to_vec(&slice.get_mapped_range().expect("mapped"));
        readback.unmap();
        out
    };
    let repeats = 16;
    let closed = time_ms(|| {
        run(0, repeats, false);
    });
    let fetched = time_ms(|| {
        run(1, repeats, false);
    });
    let per = |ms: f64| ms * 1e6 / (count as f64 * f64::from(repeats));
    println!(
        "sphere form factor, {count} x {repeats} evaluations: closed form {} ({:.2} ns each), 64x64 table fetch {} ({:.2} ns each): closed form / table = {:.2}",
        show(closed),
        per(closed.0),
        show(fetched),
        per(fetched.0),
        closed.0 / fetched.0
    );
    let (gpu_closed, gpu_table) = (run(0, 1, true), run(1, 1, true));
    let mut errors = [Vec::new(), Vec::new(), Vec::new()];
    for (i, f) in inputs.iter().enumerate() {
        let f64v = glam::DVec3::new(f64::from(f[0]), f64::from(f[1]), f64::from(f[2]));
        let truth = sphere_form_factor(f64v);
        errors[0].push((f64::from(gpu_closed[i]) - truth).abs());
        errors[1].push((f64::from(gpu_table[i]) - truth).abs());
        errors[2].push((sphere_table.form_factor(f64v) - truth).abs());
    }
    for (name, e) in ["GPU closed form", "GPU table fetch", "host table (f64 bilinear)"].iter().zip(&mut errors) {
        e.sort_by(f64::total_cmp);
        let q = |p: f64| e[((e.len() - 1) as f64 * p) as usize];
        println!("  {name:<26} absolute error vs f64: median {:.1e}, p99 {:.1e}, max {:.1e}", q(0.5), q(0.99), q(1.0));
    }
}
