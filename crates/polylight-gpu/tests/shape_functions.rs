//! The WGSL shape-light functions (`shaders/{horizon,line,ellipse,shapes}.wgsl`) against the
//! core's f64 `polylight::shape` and `polylight::horizon` on many random configurations: a
//! compute kernel evaluates each case in f32 on the adapter, the host compares with the f64
//! result for the same (f32-rounded) inputs. Skips without a GPU adapter (fails instead with
//! `POLYLIGHT_REQUIRE_GPU=1`).

mod common;

use bytemuck::{Pod, Zeroable};
use common::Rng;
use glam::{DMat3, DVec3};
use polylight::horizon::clipped_cap_form_factor;
use polylight::shape::{Ellipse, Shape, Sphere, Tube, line::line_integral};
use polylight::{LtcTable, Sides};
use polylight_gpu::shaders::SHAPE_FUNCTIONS_WGSL;
use wgpu::util::DeviceExt;

/// Kernel-only kinds next to `shape_integrate`'s 0..=2: the line integral alone, the
/// clipped-cap closed form alone, and one edge of the vector form factor (`edge_vector_from`,
/// what the polygons' sphere approximation sums) projected on an axis.
const KIND_LINE: u32 = 10;
const KIND_CAP: u32 = 11;
const KIND_EDGE: u32 = 12;

const KERNEL: &str = r"
struct Case {
    kind: u32,
    flags: u32,
    radius: f32,
    pad: u32,
    a: vec4<f32>,
    b: vec4<f32>,
    c: vec4<f32>,
    m0: vec4<f32>,
    m1: vec4<f32>,
    m2: vec4<f32>,
}
@group(0) @binding(0) var<storage, read> cases: array<Case>;
@group(0) @binding(1) var<storage, read_write> results: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&cases) {
        return;
    }
    let c = cases[i];
    let m = mat3x3<f32>(c.m0.xyz, c.m1.xyz, c.m2.xyz);
    var r = 0.0;
    if c.kind == 10u {
        r = line_integral(c.a.xyz, c.b.xyz, m);
    } else if c.kind == 12u {
        r = dot(edge_vector_from(c.a.xyz, c.b.xyz), c.c.xyz);
    } else if c.kind == 11u {
        r = clipped_cap_form_factor(c.a.x, c.a.y);
    } else {
        r = shape_integrate(c.kind, c.a.xyz, c.radius, c.b.xyz, c.c.xyz, c.flags, m);
    }
    results[i] = r;
}
";

/// The kernel's `Case` (112 bytes, 16-aligned like the WGSL struct).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct Case {
    kind: u32,
    flags: u32,
    radius: f32,
    pad: u32,
    a: [f32; 4],
    b: [f32; 4],
    c: [f32; 4],
    m: [[f32; 4]; 3],
}

/// f32 rounding, back in f64: both sides then see the same inputs.
fn r(v: DVec3) -> DVec3 {
    v.as_vec3().as_dvec3()
}

fn vec4(v: DVec3) -> [f32; 4] {
    let v = v.as_vec3();
    [v.x, v.y, v.z, 0.0]
}

/// A lobe's `M^-1` from the shipped table (any roughness, views from grazing to normal), or the
/// identity (the diffuse term), rounded to f32.
fn matrix(rng: &mut Rng) -> DMat3 {
    if rng.next() < 0.3 {
        return DMat3::IDENTITY;
    }
    let entry = LtcTable::ggx().lookup(rng.next() as f32, rng.range(0.02, 1.0) as f32);
    entry.m_inv_matrix()
}

/// One random case: the kernel input and the f64 truth.
fn case(rng: &mut Rng) -> (Case, f64, &'static str) {
    let m = matrix(rng);
    let mut c = Case { m: [m.x_axis, m.y_axis, m.z_axis].map(vec4), ..Default::default() };
    let pick = rng.next();
    let distance = rng.range(0.3, 6.0);
    if pick < 0.3 {
        // Tube: the shading point outside it (the thin-tube form's domain).
        loop {
            let p0 = r(rng.upper_direction() * distance);
            let p1 = r(p0 + rng.direction() * rng.range(0.05, 4.0));
            let radius = rng.range(0.005, 0.4) as f32;
            let axis = p1 - p0;
            let s = (-p0.dot(axis) / axis.length_squared()).clamp(0.0, 1.0);
            if (p0 + axis * s).length() < 2.0 * f64::from(radius) {
                continue;
            }
            // Capped or open: the core shades both alike, and the GPU is not told which.
            let caps = rng.next() < 0.5;
            let tube = Tube::new(p0, p1, f64::from(radius), caps).unwrap();
            c.kind = 0;
            c.radius = radius;
            c.a = vec4(p0);
            c.b = vec4(p1);
            return (c, Shape::Tube(tube).integrate(m), "tube");
        }
    } else if pick < 0.45 {
        let p0 = r(rng.upper_direction() * distance);
        let p1 = r(p0 + rng.direction() * rng.range(0.05, 4.0));
        c.kind = KIND_LINE;
        c.a = vec4(p0);
        c.b = vec4(p1);
        return (c, line_integral(p0, p1, m), "line");
    } else if pick < 0.75 {
        // Ellipses and disks (a disk is an ellipse with orthogonal equal semi-axes).
        let center = r(rng.upper_direction() * distance);
        let two_sided = rng.next() < 0.5;
        let sides = if two_sided { Sides::Two } else { Sides::One };
        let (u, v, what) = if rng.next() < 0.4 {
            let disk = Ellipse::disk(center, rng.direction(), rng.range(0.02, 1.5), sides).unwrap();
            (r(disk.axis_u()), r(disk.axis_v()), "disk")
        } else {
            let u = r(rng.direction() * rng.range(0.02, 1.5));
            let mut v = r(rng.direction() * rng.range(0.02, 1.5));
            // Keep them clearly non-parallel (thin ellipses have their own limit test in the core).
            while u.normalize().cross(v.normalize()).length() < 0.05 {
                v = r(rng.direction() * rng.range(0.02, 1.5));
            }
            (u, v, "ellipse")
        };
        let ellipse = Ellipse::new(center, u, v, sides).unwrap();
        c.kind = 1;
        c.flags = u32::from(two_sided);
        c.a = vec4(center);
        c.b = vec4(u);
        c.c = vec4(v);
        return (c, Shape::Ellipse(ellipse).integrate(m), what);
    } else if pick < 0.9 {
        let center = r(rng.upper_direction() * distance);
        let radius = (distance * rng.range(0.01, 0.95)) as f32;
        let sphere = Sphere::new(center, f64::from(radius)).unwrap();
        c.kind = 2;
        c.radius = radius;
        c.a = vec4(center);
        return (c, Shape::Sphere(sphere).integrate(m), "sphere");
    }
    if pick < 0.95 {
        // One edge of a vector form factor, projected on a random axis.
        let a = r(rng.direction() * rng.range(0.1, 10.0));
        let e = if rng.next() < 0.3 {
            // Nearly opposite vertices: b = -a turned by a small angle.
            let turn = rng.direction().cross(a).normalize() * a.length() * rng.range(1e-3, 0.3);
            r(-a * rng.range(0.5, 2.0) + turn - a)
        } else {
            r(rng.direction() * rng.range(1e-4, 3.0) * a.length())
        };
        let (ua, ub) = (a.normalize(), (a + e).normalize());
        let cross = ua.cross(ub);
        let s = cross.length();
        let v = if s > 0.0 { cross * (s.atan2(ua.dot(ub)) / s / std::f64::consts::TAU) } else { DVec3::ZERO };
        // An axis at most 80 degrees from the edge's vector (a random axis can be nearly
        // orthogonal to it, and the projection then measures only its f32 direction error
        // relative to a near-zero value).
        let axis = r((v.normalize_or_zero() * 0.8 + rng.direction() * 0.6).normalize_or_zero());
        let truth = v.dot(axis);
        c.kind = KIND_EDGE;
        c.a = vec4(a);
        c.b = vec4(e);
        c.c = vec4(axis);
        return (c, truth, "edge");
    }
    let cos_theta = rng.range(-1.0, 1.0) as f32;
    let sin2_sigma = rng.next() as f32;
    c.kind = KIND_CAP;
    c.a = [cos_theta, sin2_sigma, 0.0, 0.0];
    (c, clipped_cap_form_factor(f64::from(cos_theta), f64::from(sin2_sigma)), "cap")
}

/// Runs the kernel over `cases` on the renderer's device.
fn run_kernel(device: &wgpu::Device, queue: &wgpu::Queue, cases: &[Case]) -> Vec<f32> {
    let source = format!("{SHAPE_FUNCTIONS_WGSL}{KERNEL}");
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shape functions"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("shape functions"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("cases"),
        contents: bytemuck::cast_slice(cases),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (cases.len() * 4) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shape functions"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.expect("map"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
    let bytes = slice.get_mapped_range().expect("mapped").to_vec();
    bytemuck::pod_collect_to_vec(&bytes)
}

/// Number of random cases (about 0.1 s on llvmpipe with the f64 side).
const CASES: usize = 20_000;

/// Per case `|gpu - f64| <= REL_TOL |f64| + ABS_TOL`.
///
/// - `REL_TOL`: f32 carries 6e-8 relative; the closed forms lose up to a few hundred ulps where
///   their terms cancel (segments nearly through the point's image, spheres seen from close,
///   thin transformed cones from narrow lobes, nearly opposite edge vertices). Measured on
///   llvmpipe over values >= 1e-2: p99 <= 2.2e-5, max <= 2.3e-4 (a line integral). 1e-3 leaves
///   4x.
/// - `ABS_TOL`: values near 0 (lights mostly below the horizon: the clipped-cap form cancels
///   terms of size ~0.3 down to them) are compared absolutely: measured <= 8.6e-6 absolute
///   overall, on large values; the worst case against the whole tolerance uses 0.72 of it.
///   2e-6 of the largest possible value (1) is far below a visible difference. (With WGSL's own `acos`, which llvmpipe computes to 1.6e-4, and a
///   trigonometric Jacobi rotation, the errors were 30x larger: hence horizon_atan_ratio and
///   the rotation from tan(phi).)
const REL_TOL: f64 = 1e-3;
const ABS_TOL: f64 = 2e-6;

#[test]
fn wgsl_shape_functions_match_the_core() {
    let Some(gpu) = common::renderer("wgsl_shape_functions_match_the_core") else { return };
    let mut rng = Rng(0x5eed_0006);
    let (cases, truth): (Vec<_>, Vec<_>) = (0..CASES)
        .map(|_| {
            let (c, t, what) = case(&mut rng);
            (c, (t, what))
        })
        .unzip();
    let results = run_kernel(gpu.device(), gpu.queue(), &cases);
    let mut by_kind: std::collections::BTreeMap<&str, Stats> = Default::default();
    for (i, ((t, what), g)) in truth.iter().zip(&results).enumerate() {
        let g = f64::from(*g);
        assert!(g.is_finite(), "case {i} ({what}): GPU gave {g}");
        by_kind.entry(what).or_default().add(i, *t, g);
    }
    let mut failures = Vec::new();
    for (what, stats) in &mut by_kind {
        eprintln!("{what}: {}", stats.summary());
        let (excess, i) = stats.worst_excess;
        if excess > 1.0 {
            failures.push(format!("{what}: case {i}: f64 {:.6e} gpu {:.6e}, {:?}", truth[i].0, results[i], cases[i]));
        }
    }
    assert!(failures.is_empty(), "beyond |gpu - f64| <= {REL_TOL} |f64| + {ABS_TOL}:\n{}", failures.join("\n"));
}

/// Scales at which the unscaled f32 line integral left the f32 range (`qq ~ |p|^8` overflows
/// above ~1e9, its products flush to zero below ~1e-5): micrometre tubes and lines 1e8 units
/// away.
const SCALES: [f64; 2] = [1e-6, 1e8];

/// Random tube and line cases of `case`, shrunk and grown by [`SCALES`]: the line integral has
/// units 1 / length, so it is compared times the scale (the same tolerances as at scale 1); a
/// tube's integral is dimensionless.
#[test]
fn wgsl_line_and_tube_integrals_hold_at_any_scale() {
    let Some(gpu) = common::renderer("wgsl_line_and_tube_integrals_hold_at_any_scale") else { return };
    let mut rng = Rng(0x5eed_0007);
    let (mut cases, mut truth) = (Vec::new(), Vec::new());
    while cases.len() < 4000 {
        let (base, _, _) = case(&mut rng);
        if base.kind != 0 && base.kind != KIND_LINE {
            continue;
        }
        let point = |v: [f32; 4]| DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
        let m = DMat3::from_cols(point(base.m[0]), point(base.m[1]), point(base.m[2]));
        for scale in SCALES {
            let (p0, p1) = (r(point(base.a) * scale), r(point(base.b) * scale));
            let mut c = base;
            c.a = vec4(p0);
            c.b = vec4(p1);
            let (t, what) = if base.kind == KIND_LINE {
                (line_integral(p0, p1, m) * scale, if scale < 1.0 { "line 1e-6" } else { "line 1e8" })
            } else {
                c.radius = (f64::from(base.radius) * scale) as f32;
                // Open (the core shades caps alike; the test above draws both).
                let tube = Tube::new(p0, p1, f64::from(c.radius), false).unwrap();
                (Shape::Tube(tube).integrate(m), if scale < 1.0 { "tube 1e-6" } else { "tube 1e8" })
            };
            cases.push(c);
            truth.push((t, what, if base.kind == KIND_LINE { scale } else { 1.0 }));
        }
    }
    let results = run_kernel(gpu.device(), gpu.queue(), &cases);
    let mut by_kind: std::collections::BTreeMap<&str, Stats> = Default::default();
    for (i, ((t, what, unit), g)) in truth.iter().zip(&results).enumerate() {
        let g = f64::from(*g);
        assert!(g.is_finite(), "case {i} ({what}): GPU gave {g}");
        by_kind.entry(what).or_default().add(i, *t, g * unit);
    }
    let mut failures = Vec::new();
    for (what, stats) in &mut by_kind {
        eprintln!("{what}: {}", stats.summary());
        let (excess, i) = stats.worst_excess;
        if excess > 1.0 {
            failures.push(format!("{what}: case {i}: f64 {:.6e} gpu {:.6e}, {:?}", truth[i].0, results[i], cases[i]));
        }
    }
    assert_eq!(by_kind.len(), 4, "every kind and scale drawn");
    assert!(failures.is_empty(), "beyond |gpu - f64| <= {REL_TOL} |f64| + {ABS_TOL}:\n{}", failures.join("\n"));
}

/// Error statistics of one kind of case.
#[derive(Default)]
struct Stats {
    /// Relative errors where the value is at least 1e-2 (well lit).
    relative: Vec<f64>,
    /// Absolute errors.
    absolute: Vec<f64>,
    /// The largest `|gpu - f64| / (REL_TOL |f64| + ABS_TOL)` and its case.
    worst_excess: (f64, usize),
}

impl Stats {
    fn add(&mut self, i: usize, t: f64, g: f64) {
        let e = (g - t).abs();
        self.absolute.push(e);
        if t >= 1e-2 {
            self.relative.push(e / t);
        }
        let excess = e / (REL_TOL * t.abs() + ABS_TOL);
        if excess > self.worst_excess.0 {
            self.worst_excess = (excess, i);
        }
    }

    fn summary(&mut self) -> String {
        let q = |v: &mut Vec<f64>, f: f64| {
            v.sort_by(f64::total_cmp);
            if v.is_empty() { f64::NAN } else { v[((v.len() - 1) as f64 * f) as usize] }
        };
        format!(
            "{} cases; relative error (values >= 1e-2, {} cases) median {:.2e} p99 {:.2e} max {:.2e}; absolute error median {:.2e} p99 {:.2e} max {:.2e}; worst / tolerance {:.2}",
            self.absolute.len(),
            self.relative.len(),
            q(&mut self.relative, 0.5),
            q(&mut self.relative, 0.99),
            q(&mut self.relative, 1.0),
            q(&mut self.absolute, 0.5),
            q(&mut self.absolute, 0.99),
            q(&mut self.absolute, 1.0),
            self.worst_excess.0
        )
    }
}
