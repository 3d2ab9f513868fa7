//! A plain wgpu program that shades its own mesh (a floor and a box) with polylight's WGSL modules, a
//! quad light and a tube light, headless into an `Rgba32Float` image. `build.rs` composes `shader.wesl`
//! with the modules; `tests/pixels.rs` checks the pixels against polylight's f64 shading (y is up).

use anyhow::Context;
use glam::{DMat4, DVec3, Vec3Swizzles, dcamera::rh};
use pollster::block_on;
use polylight::{LtcTable, Tube, shape::Shape};
use polylight_wgsl::{LightData, ShapeLightData, table};
use wgpu::util::{BufferInitDescriptor, DeviceExt};
use wgpu::*;

/// The camera's eye and target, and its vertical field of view in radians.
pub const CAMERA: (DVec3, DVec3, f64) = (DVec3::new(3.0, 2.6, 5.2), DVec3::new(0.0, 0.5, 0.0), 0.8);
/// The floor is `|x|, |z| <= FLOOR` at `y = 0`; the box on it spans `BOX[0]..BOX[1]`.
pub const FLOOR: f64 = 4.0;
/// The box's corners.
pub const BOX: [DVec3; 2] = [DVec3::new(-0.6, 0.0, -0.6), DVec3::new(0.6, 1.2, 0.6)];
/// Diffuse colours of the floor and of the box.
pub const COLOURS: [[f32; 3]; 2] = [[0.5; 3], [0.8, 0.35, 0.2]];
/// GGX alpha (perceptual roughness squared) and Schlick f0 of both.
pub const MATERIAL: (f64, f64) = (0.09, 0.04);

/// The one-sided quad light: corners (counter-clockwise seen from the lit side), normal, radiance.
pub fn quad_light() -> ([DVec3; 4], DVec3, DVec3) {
    let (c, u, v) = (DVec3::new(-1.2, 2.0, 1.0), DVec3::new(0.7, 0.0, 0.0), DVec3::new(0.0, 0.3, 0.9));
    ([c - u - v, c + u - v, c + u + v, c - u + v], u.cross(v).normalize(), DVec3::new(4.0, 3.6, 3.0))
}

/// The tube light (open ends, world space) and its radiance.
pub fn tube_light() -> (Shape, DVec3) {
    let tube = Tube::new(DVec3::new(1.0, 0.25, 1.4), DVec3::new(2.2, 0.25, -0.2), 0.06, false).expect("a tube");
    (Shape::Tube(tube), DVec3::new(2.0, 4.0, 10.0))
}

/// World to clip space: look-at, then perspective to wgpu's NDC (z in 0..1, y up; near 0.1, far 50).
pub fn view_proj(width: u32, height: u32) -> DMat4 {
    let (eye, target, fov_y) = CAMERA;
    let aspect = f64::from(width) / f64::from(height);
    rh::proj::directx::perspective(fov_y, aspect, 0.1, 50.0) * rh::view::look_at_mat4(eye, target, DVec3::Y)
}

/// The shader's `Uniforms`: camera, material and the two lights in polylight-wgsl's layouts.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 3],
    roughness: f32,
    f0: [f32; 4],
    quad: LightData,
    tube: ShapeLightData,
}

/// The floor and the box's five upper faces, two triangles each: position, normal, colour.
fn mesh() -> Vec<[[f32; 3]; 3]> {
    let (center, half) = ((BOX[0] + BOX[1]) / 2.0, (BOX[1] - BOX[0]) / 2.0);
    let floor = (DVec3::ZERO, DVec3::splat(FLOOR), DVec3::Y, COLOURS[0]);
    let sides = [DVec3::X, -DVec3::X, DVec3::Y, DVec3::Z, -DVec3::Z].map(|n| (center + n * half, half, n, COLOURS[1]));
    let mut vertices = Vec::new();
    for (c, extent, n, colour) in std::iter::once(floor).chain(sides) {
        // Counter-clockwise seen from outside (u x v = n), the front faces of wgpu's default.
        let (u, v) = (n.zxy() * extent, n.cross(n.zxy()) * extent);
        for p in [c - u - v, c + u - v, c + u + v, c - u - v, c + u + v, c - u + v] {
            vertices.push([p.as_vec3().to_array(), n.as_vec3().to_array(), colour]);
        }
    }
    vertices
}

/// The scene at `width` x `height` on the first wgpu adapter: linear RGBA rows from the top left, alpha
/// 0 where nothing was hit. No adapter (`WGPU_BACKEND` picks): an error from [`wgpu::RequestAdapterError`].
pub fn render(width: u32, height: u32) -> anyhow::Result<Vec<[f32; 4]>> {
    let instance = Instance::new(InstanceDescriptor::new_without_display_handle_from_env()); // WGPU_BACKEND etc.
    let adapter = block_on(instance.request_adapter(&Default::default())).context(
        "no GPU adapter: wgpu found none (on Linux without a GPU, install Mesa's lavapipe, mesa-vulkan-drivers)",
    )?;
    let required_features = adapter.features() & Features::FLOAT32_FILTERABLE;
    let descriptor = DeviceDescriptor { required_features, ..Default::default() };
    let (device, queue) = block_on(adapter.request_device(&descriptor)).context("opening the GPU device")?;
    // polylight-wgsl: the table texture (f32 where the device can filter it, else f16) and its
    // sampler, beside the example's own uniforms (table::layout_entries for an explicit layout).
    let format = table::TableFormat::for_features(device.features());
    let (table_view, sampler) = table::create_table_texture(&device, &queue, LtcTable::ggx(), format);
    let ((quad, normal, quad_radiance), (tube, tube_radiance)) = (quad_light(), tube_light());
    let uniforms = Uniforms {
        view_proj: view_proj(width, height).as_mat4().to_cols_array_2d(),
        eye: CAMERA.0.as_vec3().to_array(),
        roughness: MATERIAL.0.sqrt() as f32,
        f0: [MATERIAL.1 as f32; 4],
        quad: LightData::from_polygon(&quad, normal, false, quad_radiance),
        tube: ShapeLightData::new(&tube, tube_radiance),
    };
    let buffer =
        |contents: &[u8], usage| device.create_buffer_init(&BufferInitDescriptor { label: None, contents, usage });
    let uniform_buffer = buffer(bytemuck::bytes_of(&uniforms), BufferUsages::UNIFORM);
    let vertices = mesh();
    let vertex_buffer = buffer(bytemuck::cast_slice(&vertices), BufferUsages::VERTEX);
    // The shader that build.rs composed.
    let source = ShaderSource::Wgsl(include_str!(concat!(env!("OUT_DIR"), "/shader.wgsl")).into());
    let module = device.create_shader_module(ShaderModuleDescriptor { label: Some("shader.wgsl"), source });
    let attributes = vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3];
    let vertex_layout =
        VertexBufferLayout { array_stride: 36, step_mode: VertexStepMode::Vertex, attributes: &attributes };
    let pipeline = device.create_render_pipeline(&RenderPipelineDescriptor {
        label: None,
        layout: None, // derived from the shader
        vertex: VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(vertex_layout)],
        },
        // No depth buffer: back faces culled, the box is convex and drawn after the floor.
        primitive: PrimitiveState { cull_mode: Some(Face::Back), ..Default::default() },
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(TextureFormat::Rgba32Float.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            BindGroupEntry { binding: 0, resource: BindingResource::TextureView(&table_view) },
            BindGroupEntry { binding: 1, resource: BindingResource::Sampler(&sampler) },
            BindGroupEntry { binding: 2, resource: uniform_buffer.as_entire_binding() },
        ],
    });
    let color = device.create_texture(&TextureDescriptor {
        label: None,
        size: Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: TextureDimension::D2,
        format: TextureFormat::Rgba32Float,
        usage: TextureUsages::RENDER_ATTACHMENT | TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
        color_attachments: &[Some(RenderPassColorAttachment {
            view: &color.create_view(&Default::default()),
            depth_slice: None,
            resolve_target: None,
            ops: Operations { load: LoadOp::Clear(Color::TRANSPARENT), store: StoreOp::Store },
        })],
        ..Default::default()
    });
    pass.set_pipeline(&pipeline);
    pass.set_bind_group(0, &bind_group, &[]);
    pass.set_vertex_buffer(0, vertex_buffer.slice(..));
    pass.draw(0..vertices.len() as u32, 0..1);
    drop(pass);
    // Read back: rows padded to wgpu's 256-byte copy alignment.
    let row = (width * 16).next_multiple_of(COPY_BYTES_PER_ROW_ALIGNMENT);
    let (size, usage) = (u64::from(row * height), BufferUsages::COPY_DST | BufferUsages::MAP_READ);
    let readback = device.create_buffer(&BufferDescriptor { label: None, size, usage, mapped_at_creation: false });
    let layout = TexelCopyBufferLayout { bytes_per_row: Some(row), ..Default::default() };
    let target = TexelCopyBufferInfo { buffer: &readback, layout };
    encoder.copy_texture_to_buffer(color.as_image_copy(), target, color.size());
    queue.submit([encoder.finish()]);
    readback.slice(..).map_async(MapMode::Read, |_| {});
    device.poll(PollType::wait_indefinitely())?;
    let bytes = readback.slice(..).get_mapped_range()?;
    Ok(bytes.chunks(row as usize).flat_map(|r| bytemuck::pod_collect_to_vec(&r[..width as usize * 16])).collect())
}
