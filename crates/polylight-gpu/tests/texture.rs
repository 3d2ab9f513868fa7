//! Textured quad lights on the GPU (`shaders/texture.wgsl`) against the core's f64
//! `polylight::texture::textured_form_factor` (what `shade_textured` is made of), point by point:
//! a compute kernel calls the shader's `textured_response` (and, for the same light untextured,
//! `integrate_convex`) on random quads, textures, shading frames and LTC matrices. Skips without
//! a GPU adapter (fails instead with `POLYLIGHT_REQUIRE_GPU=1`).

mod common;

use common::Rng;
use glam::{DMat3, DQuat, DVec3};
use polylight::polygon::{Contour, Sides, clip_to_upper_hemisphere, vector_form_factor};
use polylight::texture::{LinearImage, PrefilteredTexture, TextureFetch, TexturedQuad, textured_form_factor};
use polylight::{LtcTable, Polygon, ShadingFrame};
use polylight_gpu::gpu_types::{LightData, light_data};
use polylight_gpu::light_texture::TexturedData;
use polylight_gpu::shaders::SHADE_WGSL;
use polylight_render::{Light, LightTexture};
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// The kernel: one query per invocation.
const KERNEL: &str = r"
struct TexQuery {
    p: vec3<f32>,
    light: u32,
    t1: vec3<f32>,
    pad0: u32,
    t2: vec3<f32>,
    pad1: u32,
    n: vec3<f32>,
    pad2: u32,
    m_inv: vec4<f32>,
}

struct TexResult {
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    untextured: vec4<f32>,
    diffuse_fetch: vec4<f32>,
    specular_fetch: vec4<f32>,
}

@group(1) @binding(0) var<storage, read> tex_queries: array<TexQuery>;
@group(1) @binding(1) var<storage, read_write> tex_results: array<TexResult>;

@compute @workgroup_size(64)
fn texture_test(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&tex_queries) {
        return;
    }
    let q = tex_queries[id.x];
    let r = textured_response(q.light, q.p, q.t1, q.t2, q.n, q.m_inv);
    let u = integrate_convex(q.light, q.p, q.t1, q.t2, q.n, q.m_inv);
    tex_results[id.x] = TexResult(
        vec4<f32>(r.diffuse, 0.0),
        vec4<f32>(r.specular, 0.0),
        vec4<f32>(u.diffuse, u.specular.z, 0.0, 0.0),
        vec4<f32>(r.diffuse_fetch, 0.0),
        vec4<f32>(r.specular_fetch, 0.0),
    );
}
";

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Query {
    p: [f32; 3],
    light: u32,
    t1: [f32; 3],
    pad0: u32,
    t2: [f32; 3],
    pad1: u32,
    n: [f32; 3],
    pad2: u32,
    m_inv: [f32; 4],
}

/// The test textures: noise (non-square, so both border fractions differ), a checkerboard, a
/// single texel, and a constant colour (the exactness case).
/// A test texture, its colour if constant, and its brightest texel per channel.
type TestTexture = (Arc<PrefilteredTexture>, Option<[f32; 3]>, [f32; 3]);

fn textures(rng: &mut Rng) -> Vec<TestTexture> {
    let noise = |rng: &mut Rng, w: usize, h: usize| {
        let texels = (0..w * h).map(|_| [rng.next() as f32, rng.next() as f32, rng.next() as f32]).collect();
        LinearImage::new(w, h, texels).unwrap()
    };
    let checker = LinearImage::new(
        16,
        16,
        (0..256).map(|i| if (i % 16 / 4 + i / 64) % 2 == 0 { [1.0, 0.9, 0.2] } else { [0.05, 0.1, 0.6] }).collect(),
    )
    .unwrap();
    let constant = [0.7, 0.3, 1.6];
    let images = [
        (noise(rng, 7, 5), None),
        (checker, None),
        (noise(rng, 24, 40), None),
        (noise(rng, 1, 1), None),
        (LinearImage::constant(9, 4, constant).unwrap(), Some(constant)),
    ];
    images
        .into_iter()
        .map(|(image, constant)| {
            let brightest = image.texels().iter().fold([0.0f32; 3], |m, t| [0, 1, 2].map(|k| m[k].max(t[k])));
            (Arc::new(PrefilteredTexture::new(&image)), constant, brightest)
        })
        .collect()
}

/// A random convex quad: a rectangle with jittered corners, `distance` from `p` in a random
/// direction, randomly oriented (so some face away, some cross the horizon).
fn random_quad(rng: &mut Rng, p: DVec3) -> Vec<DVec3> {
    loop {
        let centre = p + rng.unit() * rng.range(0.2, 4.0);
        let rotation = DQuat::from_axis_angle(rng.unit(), rng.range(0.0, std::f64::consts::TAU));
        let (a, b) = (rng.range(0.05, 1.5), rng.range(0.05, 1.5));
        let corners = [(-a, -b), (a, -b), (a, b), (-a, b)];
        let vertices: Vec<DVec3> = corners
            .iter()
            .map(|&(x, y)| {
                let jitter = DVec3::new(rng.range(-0.3, 0.3) * a, rng.range(-0.3, 0.3) * b, 0.0);
                centre + rotation * (DVec3::new(x, y, 0.0) + jitter)
            })
            .collect();
        if Polygon::new(&vertices).ok().and_then(|poly| TexturedQuad::new(poly).ok()).is_some() {
            return vertices;
        }
    }
}

struct Case {
    light: Light,
    texture: usize,
    p: DVec3,
    frame: ShadingFrame,
    entry: polylight::table::TableEntry,
}

fn cases(rng: &mut Rng, count: usize, texture_count: usize) -> Vec<Case> {
    let table = LtcTable::ggx();
    (0..count)
        .map(|i| {
            // Points away from the origin, so the f32 offsets from the centroid matter.
            let p = DVec3::new(3.0, 1.0, -2.0)
                + DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let vertices = random_quad(rng, p);
            let normal = rng.unit();
            let view = loop {
                let v = rng.unit();
                if v.dot(normal) > 0.02 {
                    break v;
                }
            };
            let frame = ShadingFrame::new(normal, view).unwrap();
            let entry = table.lookup(rng.range(0.0, 1.0) as f32, frame.cos_theta() as f32);
            let light = Light {
                polygon: Polygon::new(&vertices).unwrap(),
                vertices,
                color: DVec3::ONE,
                intensity: 1.0,
                two_sided: rng.next() < 0.3,
                texture: None,
            };
            Case { light, texture: i % texture_count, p, frame, entry }
        })
        .collect()
}

/// The kernel's results: (textured diffuse, textured specular integral, untextured (diffuse,
/// specular)) per case.
fn run_kernel(gpu: &polylight_gpu::GpuRenderer, cases: &[Case], textures: &[TestTexture]) -> Vec<[[f32; 4]; 5]> {
    let device = gpu.device();
    let pairs: Vec<(Light, Arc<PrefilteredTexture>)> =
        cases.iter().map(|c| (c.light.clone(), textures[c.texture].0.clone())).collect();
    let data = TexturedData::new(pairs.iter().map(|(l, t)| (l, t)));
    assert_eq!(data.textures.len(), textures.len(), "each distinct texture stored once");
    let lights: Vec<LightData> = cases.iter().map(|c| light_data(&c.light)).collect();
    let queries: Vec<Query> = cases
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let m = c.frame.to_local_matrix().transpose();
            let f = |v: DVec3| v.as_vec3().to_array();
            Query {
                p: f(c.p),
                light: i as u32,
                t1: f(m.x_axis),
                pad0: 0,
                t2: f(m.y_axis),
                pad1: 0,
                n: f(m.z_axis),
                pad2: 0,
                m_inv: c.entry.m_inv,
            }
        })
        .collect();
    let source = format!("{SHADE_WGSL}\n{KERNEL}");
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("texture test"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("texture test"),
        layout: None,
        module: &module,
        entry_point: Some("texture_test"),
        compilation_options: Default::default(),
        cache: None,
    });
    let storage = |label: &str, bytes: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytes,
            usage: wgpu::BufferUsages::STORAGE,
        })
    };
    let light_buffer = storage("lights", bytemuck::cast_slice(&lights));
    let textured = storage("textured", &data.light_bytes());
    let texels = storage("texels", &data.texel_bytes());
    let query_buffer = storage("queries", bytemuck::cast_slice(&queries));
    let result_size = (cases.len() * 80) as u64;
    let results = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size: result_size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: result_size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let group = |index: u32, entries: &[(u32, &wgpu::Buffer)]| {
        let entries: Vec<_> = entries
            .iter()
            .map(|(binding, buffer)| wgpu::BindGroupEntry { binding: *binding, resource: buffer.as_entire_binding() })
            .collect();
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(index),
            entries: &entries,
        })
    };
    let group0 = group(0, &[(3, &light_buffer), (12, &textured), (13, &texels)]);
    let group1 = group(1, &[(0, &query_buffer), (1, &results)]);
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group0, &[]);
        pass.set_bind_group(1, &group1, &[]);
        pass.dispatch_workgroups(cases.len().div_ceil(64) as u32, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&results, 0, &readback, 0, result_size);
    gpu.queue().submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let out: Vec<[[f32; 4]; 5]> = bytemuck::pod_collect_to_vec(&slice.get_mapped_range().unwrap());
    out
}

/// The core's f64 (diffuse, specular integral) RGB for a case.
fn core(case: &Case, texture: &PrefilteredTexture) -> (DVec3, DVec3) {
    let quad = TexturedQuad::new(case.light.polygon).unwrap().relative_to(case.p, case.frame.to_local_matrix());
    let sides = if case.light.two_sided { Sides::Two } else { Sides::One };
    let m_inv: DMat3 = case.entry.m_inv_matrix();
    (
        textured_form_factor(&quad, sides, DMat3::IDENTITY, false, texture),
        textured_form_factor(&quad, sides, m_inv, true, texture),
    )
}

/// The core's fetches (uv, sigma) for a case, diffuse then specular, each with the cosine
/// between the lobe's average direction and the light's normal (`None` where the integral is 0): `polylight::texture`'s `integral_and_fetch` step by step from public pieces, to say
/// where a difference comes from.
fn core_fetches(case: &Case) -> [Option<(TextureFetch, f64)>; 2] {
    let quad = TexturedQuad::new(case.light.polygon).unwrap().relative_to(case.p, case.frame.to_local_matrix());
    let polygon = quad.polygon();
    let centroid = polygon.vertices().iter().copied().sum::<DVec3>() / 4.0;
    let side = -centroid.dot(polygon.normal());
    if side == 0.0 || (!case.light.two_sided && side < 0.0) {
        return [None, None];
    }
    [(DMat3::IDENTITY, false), (case.entry.m_inv_matrix(), true)].map(|(m_inv, first)| {
        let mut image = Contour::new();
        if first {
            let mut horizon = Contour::new();
            clip_to_upper_hemisphere(polygon.vertices(), &mut horizon);
            horizon.points().iter().for_each(|p| image.push(m_inv * *p));
        } else {
            polygon.vertices().iter().for_each(|p| image.push(m_inv * *p));
        }
        let mut clipped = Contour::new();
        clip_to_upper_hemisphere(image.points(), &mut clipped);
        if image.len() < 3 || clipped.len() < 3 {
            return None;
        }
        let direction = if side > 0.0 { -1.0 } else { 1.0 } * vector_form_factor(clipped.points());
        let q = quad.vertices().map(|v| m_inv * v);
        let normal = (q[2] - q[0]).cross(q[3] - q[1]).normalize();
        let cos = direction.normalize().dot(normal).abs();
        (direction.z > 0.0).then(|| (TextureFetch::new(&q, direction), cos))
    })
}

/// Lookups whose lobe direction is within about 3 degrees of the light's plane (|cos| to its
/// normal below this) are ill-conditioned in any precision: the lookup point moves by
/// distance / cos^2 per radian of direction error, and the direction is a sum of edge terms that
/// cancel toward the plane, so f32's rounding (2^-24 of each term) moves a grazing lookup by
/// many texels. There the test checks only that the colour is a texture colour.
const GRAZING: f64 = 0.05;

/// At most this percentage of the fetches may be grazing, so the statistics cover the rest.
/// Measured: 9% (directions within 3 degrees of a plane are 5% of the sphere, and lights seen
/// nearly edge-on pull the average direction toward their plane).
const GRAZING_PERCENT_MAX: usize = 15;

/// Tolerances on `|gpu - cpu| / max(|cpu|, FLOOR)` per channel over the lit cases, where
/// `FLOOR = 1e-3 x` the median nonzero core value (as the parity test floors near-black
/// pixels). The same f32 contour math as the untextured lights (whose parity bounds are
/// median 1e-5, p99 2e-3, max 2.5e-2 from horizon cuts in f32 vs f64), plus the fetch: the
/// lookup point and blur in f32 move the filtered colour by (texture gradient) x (uv rounding).
/// Measured on llvmpipe (4096 cases, grazing fetches excluded): median 1.5e-6, p99 1.0e-3,
/// max 1.7e-2 (a specular integral of 4e-6 near the grazing limit).
const MEDIAN_TOLERANCE: f64 = 1e-5;
const P99_TOLERANCE: f64 = 2e-3;
const MAX_TOLERANCE: f64 = 2.5e-2;

/// A constant texture: the textured result is the untextured one (integrate_convex, the
/// untextured lights' own code) times the colour, to f32 rounding of the products (the z of
/// the vector sum is the same arithmetic as the untextured sum). Measured: 5.7e-8, one
/// rounding of the f32 product.
const CONSTANT_TOLERANCE: f64 = 4.0 * f32::EPSILON as f64;

#[test]
fn gpu_textured_quads_match_the_core() {
    let Some(gpu) = common::renderer("gpu_textured_quads_match_the_core") else { return };
    let mut rng = Rng(0x7e57_ab1e);
    let textures = textures(&mut rng);
    let cases = cases(&mut rng, 4096, textures.len());
    let gpu_results = run_kernel(&gpu, &cases, &textures);
    let core_results: Vec<(DVec3, DVec3)> = cases.iter().map(|c| core(c, &textures[c.texture].0)).collect();
    let mut values: Vec<f64> =
        core_results.iter().flat_map(|(d, s)| [d.to_array(), s.to_array()]).flatten().filter(|v| *v > 0.0).collect();
    values.sort_by(f64::total_cmp);
    let floor = 1e-3 * values[values.len() / 2];
    let mut errors = Vec::new();
    let mut worst = (0.0, 0);
    let mut lit = 0;
    let mut constant_checked = 0;
    let mut grazing = 0;
    let mut constant_worst = 0.0f64;
    let mut lit_fetches = 0;
    for (i, (case, (g, (cd, cs)))) in cases.iter().zip(gpu_results.iter().zip(&core_results)).enumerate() {
        assert!(g.iter().flatten().all(|x| x.is_finite()), "case {i}: non-finite GPU result {g:?}");
        lit += usize::from(cd.max_element() > 0.0 || cs.max_element() > 0.0);
        let fetches = core_fetches(case);
        for ((gpu_rgb, cpu), fetch) in [(g[0], cd), (g[1], cs)].into_iter().zip(fetches) {
            if let Some((_, cos)) = fetch
                && cos < GRAZING
            {
                // Grazing: only that the colour is one the texture has (a convex combination of
                // texels: between 0 and the brightest texel times the integral).
                let integral = if std::ptr::eq(cpu, cd) { g[2][0] } else { g[2][1] };
                let brightest = textures[case.texture].2;
                for k in 0..3 {
                    let bound = f64::from(integral) * f64::from(brightest[k]) * (1.0 + 1e-5);
                    assert!(
                        (0.0..=bound).contains(&f64::from(gpu_rgb[k])),
                        "case {i}: grazing fetch gives {gpu_rgb:?}, outside [0, {bound}]"
                    );
                }
                grazing += 1;
                lit_fetches += 1;
                continue;
            }
            lit_fetches += usize::from(fetch.is_some());
            for k in 0..3 {
                // Both exactly 0 (the light unseen): no information, not counted.
                if cpu[k] == 0.0 && gpu_rgb[k] == 0.0 {
                    continue;
                }
                let rel = (f64::from(gpu_rgb[k]) - cpu[k]).abs() / cpu[k].abs().max(floor);
                errors.push(rel);
                if rel > worst.0 {
                    worst = (rel, i);
                }
            }
        }
        if let Some(colour) = textures[case.texture].1 {
            for (gpu_rgb, untextured) in [(g[0], g[2][0]), (g[1], g[2][1])] {
                for k in 0..3 {
                    let expected = f64::from(untextured) * f64::from(colour[k]);
                    let diff = (f64::from(gpu_rgb[k]) - expected).abs();
                    constant_worst = constant_worst.max(diff / expected.abs().max(f64::MIN_POSITIVE));
                    assert!(
                        diff <= CONSTANT_TOLERANCE * expected.abs(),
                        "case {i}: constant texture gives {} on the GPU, untextured x colour {expected}",
                        gpu_rgb[k]
                    );
                }
            }
            constant_checked += 1;
        }
    }
    errors.sort_by(f64::total_cmp);
    let q = |f: f64| errors[((errors.len() - 1) as f64 * f) as usize];
    let case = &cases[worst.1];
    eprintln!(
        "{} cases ({lit} lit, {constant_checked} constant, {grazing} grazing of {lit_fetches} fetches): relative error median {:.2e} p99 {:.2e} max {:.2e} \
         (case {}: texture {}, gpu {:?}, core {:?})",
        cases.len(),
        q(0.5),
        q(0.99),
        worst.0,
        worst.1,
        case.texture,
        gpu_results[worst.1],
        core_results[worst.1]
    );
    eprintln!("constant texture vs untextured x colour: worst relative difference {constant_worst:.2e}");
    eprintln!(
        "worst case fetches: core {:?}, gpu diffuse {:?} specular {:?}",
        core_fetches(case),
        gpu_results[worst.1][3],
        gpu_results[worst.1][4]
    );
    // Enough cases see their light for the statistics to mean something, and few are grazing.
    assert!(lit * 4 >= cases.len(), "only {lit} lit cases");
    assert!(grazing * 100 <= GRAZING_PERCENT_MAX * lit_fetches, "{grazing} grazing fetches of {lit_fetches}");
    assert!(q(0.5) <= MEDIAN_TOLERANCE, "median relative error {:.3e}", q(0.5));
    assert!(q(0.99) <= P99_TOLERANCE, "p99 relative error {:.3e}", q(0.99));
    assert!(worst.0 <= MAX_TOLERANCE, "max relative error {:.3e} (case {})", worst.0, worst.1);
}

/// The scene path: a scene with a light textured by a constant texture renders (through the
/// real shade pass, buffers and bind group) like the same light untextured with the colour
/// folded into its radiance.
#[test]
fn constant_textured_light_renders_like_the_untextured_light() {
    let Some(gpu) = common::renderer("constant_textured_light_renders_like_the_untextured_light") else { return };
    let colour = [0.25f32, 0.5, 2.0];
    let mut scene = polylight_render::Scene::default_scene();
    let texture = LightTexture {
        path: "constant.png".into(),
        texture: Arc::new(PrefilteredTexture::new(&LinearImage::constant(3, 5, colour).unwrap())),
    };
    let quad = scene.lights.iter().position(|l| l.vertices.len() == 4).expect("the default scene has a quad light");
    let mut textured = scene.clone();
    textured.lights[quad].texture = Some(texture);
    scene.lights[quad].color *= DVec3::from(colour.map(f64::from));
    let (w, h) = (96, 54);
    let plain = gpu.render(&scene, w, h).unwrap();
    let tex = gpu.render(&textured, w, h).unwrap();
    let mut worst = 0.0f64;
    let mut lit = 0;
    for (a, b) in plain.pixels.iter().zip(&tex.pixels) {
        for k in 0..3 {
            let (a, b) = (f64::from(a[k]), f64::from(b[k]));
            lit += usize::from(a > 0.0);
            // The colour multiplies in another order (texel x integral, then the radiance, vs
            // into the radiance): a few f32 roundings. Measured on llvmpipe: 0.
            worst = worst.max((a - b).abs() / a.abs().max(1e-6));
        }
    }
    eprintln!("constant texture vs untextured: worst relative difference {worst:.2e} over {lit} lit channels");
    assert!(lit > 0);
    assert!(worst <= 8.0 * f64::from(f32::EPSILON), "worst relative difference {worst:.3e}");
}

/// The host structs of `light_texture` have the size and offsets naga gives the WGSL structs
/// (no GPU needed).
#[test]
fn textured_light_structs_match_wgsl() {
    use polylight_gpu::light_texture::{TexturedHeader, TexturedLightData};
    use std::mem::{offset_of, size_of};
    let module =
        naga::front::wgsl::parse_str(SHADE_WGSL).unwrap_or_else(|e| panic!("{}", e.emit_to_string(SHADE_WGSL)));
    let layout = |name: &str| {
        let (_, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
        let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
        (*span as usize, members.iter().map(|m| (m.name.clone().unwrap(), m.offset as usize)).collect::<Vec<_>>())
    };
    let (size, members) = layout("TexturedLight");
    assert_eq!(size, size_of::<TexturedLightData>());
    let host = [
        ("light", offset_of!(TexturedLightData, light)),
        ("max_side", offset_of!(TexturedLightData, max_side)),
        ("pad_u", offset_of!(TexturedLightData, pad_u)),
        ("pad_v", offset_of!(TexturedLightData, pad_v)),
        ("level_count", offset_of!(TexturedLightData, level_count)),
        ("levels", offset_of!(TexturedLightData, levels)),
    ];
    assert_eq!(members, host.map(|(n, o)| (n.to_owned(), o)).to_vec());
    // The header, then the runtime-sized array at the header's size.
    let (_, members) = layout("TexturedLights");
    assert_eq!(members.last().unwrap(), &("lights".to_owned(), size_of::<TexturedHeader>()));
    assert_eq!(members[0], ("count".to_owned(), offset_of!(TexturedHeader, count)));
}

/// Each distinct texture is stored once and every level's (first texel, width, height) points
/// at its own texels.
#[test]
fn texel_buffer_layout_points_at_each_level() {
    let a = Arc::new(PrefilteredTexture::new(&LinearImage::constant(5, 3, [1.0, 2.0, 3.0]).unwrap()));
    let b = Arc::new(PrefilteredTexture::new(&LinearImage::constant(2, 7, [4.0, 5.0, 6.0]).unwrap()));
    let vertices = vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    let light = Light {
        polygon: Polygon::new(&vertices).unwrap(),
        vertices,
        color: DVec3::ONE,
        intensity: 1.0,
        two_sided: false,
        texture: None,
    };
    let data = TexturedData::new([(&light, &a), (&light, &b), (&light, &a)]);
    assert_eq!(data.textures.len(), 2);
    assert_eq!(data.lights[0].levels, data.lights[2].levels);
    for (l, t) in data.lights.iter().zip([&a, &b, &a]) {
        assert_eq!(l.level_count as usize, t.levels().len());
        assert_eq!(l.max_side, t.width().max(t.height()) as f32);
        for (k, level) in t.levels().iter().enumerate() {
            let [first, w, h, _] = l.levels[k];
            assert_eq!((w as usize, h as usize), (level.width(), level.height()));
            let stored = &data.texels[first as usize..first as usize + level.texels().len()];
            assert!(stored.iter().zip(level.texels()).all(|(s, t)| s[..3] == t[..]), "level {k}");
        }
    }
    assert_eq!(
        data.texels.len(),
        [&a, &b].iter().map(|t| t.levels().iter().map(|l| l.texels().len()).sum::<usize>()).sum::<usize>()
    );
}
