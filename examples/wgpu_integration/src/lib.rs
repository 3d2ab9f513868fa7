//! A plain wgpu program that shades its own mesh (a floor and a box) with polylight's WGSL
//! modules: one quad light and one tube light, headless, into an `Rgba32Float` image.
//! `build.rs` composes `shader.wesl` with the modules; `tests/pixels.rs` checks the pixels
//! against `polylight::shade` in f64. The scene is the constants below (world space, y up).

use anyhow::Context;
use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3, DVec4};
use polylight::{LtcTable, Tube, shape::Shape};
use polylight_wgsl::{LightData, ShapeLightData, table};
use wgpu::util::DeviceExt;

/// The camera: eye, target, vertical field of view (radians), near and far planes.
pub const EYE: DVec3 = DVec3::new(3.0, 2.6, 5.2);
/// What the camera looks at.
pub const TARGET: DVec3 = DVec3::new(0.0, 0.5, 0.0);
/// Vertical field of view in radians, near and far planes.
pub const FOV_Y: f64 = 0.8;
/// The floor: the square `|x|, |z| <= FLOOR_HALF` at `y = 0`, and its diffuse colour.
pub const FLOOR_HALF: f64 = 4.0;
/// The floor's diffuse colour.
pub const FLOOR_COLOUR: [f32; 3] = [0.5, 0.5, 0.5];
/// The box's corners (it stands on the floor) and diffuse colour.
pub const BOX_MIN: DVec3 = DVec3::new(-0.6, 0.0, -0.6);
/// The box's far corner.
pub const BOX_MAX: DVec3 = DVec3::new(0.6, 1.2, 0.6);
/// The box's diffuse colour.
pub const BOX_COLOUR: [f32; 3] = [0.8, 0.35, 0.2];
/// GGX alpha (perceptual roughness squared) and Schlick f0 of both surfaces.
pub const ALPHA: f64 = 0.09;
/// Schlick f0.
pub const F0: f64 = 0.04;
/// The one-sided quad light: centre, half-edges `u` and `v`; it emits along `u x v`.
pub const QUAD: [DVec3; 3] = [DVec3::new(-1.2, 2.0, 1.0), DVec3::new(0.7, 0.0, 0.0), DVec3::new(0.0, 0.3, 0.9)];
/// The quad's radiance.
pub const QUAD_RADIANCE: DVec3 = DVec3::new(4.0, 3.6, 3.0);
/// The tube light: endpoints and radius.
pub const TUBE: (DVec3, DVec3, f64) = (DVec3::new(1.0, 0.25, 1.4), DVec3::new(2.2, 0.25, -0.2), 0.06);
/// The tube's radiance.
pub const TUBE_RADIANCE: DVec3 = DVec3::new(2.0, 4.0, 10.0);

/// The quad's corners, counter-clockwise seen from its lit side, and its unit normal.
#[must_use]
pub fn quad_light() -> ([DVec3; 4], DVec3) {
    let [c, u, v] = QUAD;
    ([c - u - v, c + u - v, c + u + v, c - u + v], u.cross(v).normalize())
}

/// The tube as a polylight shape (world space).
#[must_use]
pub fn tube_light() -> Shape {
    Shape::Tube(Tube::new(TUBE.0, TUBE.1, TUBE.2, false).expect("a valid tube"))
}

/// World to clip space for a `width` x `height` image: look-at (right-handed, y up) then
/// perspective to wgpu's depth range 0..1 (near 0.1, far 50).
#[must_use]
pub fn view_proj(width: u32, height: u32) -> DMat4 {
    let f = (TARGET - EYE).normalize();
    let s = f.cross(DVec3::Y).normalize();
    let u = s.cross(f);
    let view = DMat4::from_rows(s.extend(-s.dot(EYE)), u.extend(-u.dot(EYE)), (-f).extend(f.dot(EYE)), DVec4::W);
    let (h, (near, far)) = (1.0 / (FOV_Y / 2.0).tan(), (0.1, 50.0));
    let (w, r) = (h * f64::from(height) / f64::from(width), far / (near - far));
    DMat4::from_rows(DVec4::X * w, DVec4::Y * h, DVec4::new(0.0, 0.0, r, r * near), DVec4::NEG_Z) * view
}

/// The shader's `Uniforms`: camera, material and both lights.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 3],
    roughness: f32,
    f0: f32,
    pad: [f32; 3],
    quad: LightData,
    tube: ShapeLightData,
}

/// Vertex: position, normal, diffuse colour.
type Vertex = [f32; 9];

/// Two triangles of the rectangle `center +- u +- v` with normal `n`.
fn rect(center: DVec3, u: DVec3, v: DVec3, n: DVec3, colour: [f32; 3]) -> [Vertex; 6] {
    let vertex = |p: DVec3| {
        let (p, n) = (p.as_vec3(), n.as_vec3());
        [p.x, p.y, p.z, n.x, n.y, n.z, colour[0], colour[1], colour[2]]
    };
    let [a, b, c, d] = [center - u - v, center + u - v, center + u + v, center - u + v].map(vertex);
    [a, b, c, a, c, d]
}

/// The floor and the box's five visible faces (not its bottom).
fn mesh() -> Vec<Vertex> {
    let mut out = rect(DVec3::ZERO, DVec3::X * FLOOR_HALF, DVec3::Z * FLOOR_HALF, DVec3::Y, FLOOR_COLOUR).to_vec();
    let (center, half) = ((BOX_MIN + BOX_MAX) / 2.0, (BOX_MAX - BOX_MIN) / 2.0);
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    for i in 0..3 {
        let (u, v) = (axes[(i + 1) % 3] * half, axes[(i + 2) % 3] * half);
        for n in [axes[i], -axes[i]] {
            if n != -DVec3::Y {
                out.extend(rect(center + n * half, u, v, n, BOX_COLOUR));
            }
        }
    }
    out
}

/// A rendered image: linear RGBA, row by row from the top left (alpha 0 where nothing is hit).
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels.
    pub pixels: Vec<[f32; 4]>,
    /// The table's texel format (f16 where the adapter cannot filter f32).
    pub table_format: table::TableFormat,
}

impl Image {
    /// Tonemapped (`x / (1 + x)`) and gamma-encoded (1 / 2.2) 8-bit RGB.
    #[must_use]
    pub fn to_rgb8(&self) -> image::RgbImage {
        image::RgbImage::from_fn(self.width, self.height, |x, y| {
            let p = self.pixels[(y * self.width + x) as usize];
            image::Rgb([0, 1, 2].map(|k| ((p[k] / (1.0 + p[k])).powf(1.0 / 2.2) * 255.0 + 0.5) as u8))
        })
    }
}

/// Renders the scene at `width` x `height` on the first wgpu adapter. No adapter is an error
/// whose source is the [`wgpu::RequestAdapterError`].
pub fn render(width: u32, height: u32) -> anyhow::Result<Image> {
    pollster::block_on(render_async(width, height))
}

async fn render_async(width: u32, height: u32) -> anyhow::Result<Image> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = instance.request_adapter(&Default::default()).await.context(
        "no GPU adapter: wgpu found no Vulkan, Metal, DX12 or GL device (on Linux without a GPU, install Mesa's lavapipe)",
    )?;
    let required_features = adapter.features() & wgpu::Features::FLOAT32_FILTERABLE;
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor { required_features, ..Default::default() })
        .await
        .context("opening the GPU device")?;
    // The table's texture and sampler, their layout entries, then the example's own uniforms.
    let format = table::TableFormat::for_features(device.features());
    let (table_view, sampler) = table::create_table_texture(&device, &queue, LtcTable::ggx(), format);
    let [tex_entry, sampler_entry] = table::layout_entries(0, 1, wgpu::ShaderStages::FRAGMENT);
    let buffer_ty = wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let uniforms_entry =
        wgpu::BindGroupLayoutEntry { binding: 2, visibility: wgpu::ShaderStages::all(), ty: buffer_ty, count: None };
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: None,
        entries: &[tex_entry, sampler_entry, uniforms_entry],
    });
    let (quad, normal) = quad_light();
    let uniforms = Uniforms {
        view_proj: view_proj(width, height).as_mat4().to_cols_array_2d(),
        eye: EYE.as_vec3().to_array(),
        roughness: ALPHA.sqrt() as f32,
        f0: F0 as f32,
        pad: [0.0; 3],
        quad: LightData::from_polygon(&quad, normal, false, QUAD_RADIANCE),
        tube: ShapeLightData::new(&tube_light(), TUBE_RADIANCE),
    };
    let init = |contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents, usage })
    };
    let uniform_buffer = init(bytemuck::bytes_of(&uniforms), wgpu::BufferUsages::UNIFORM);
    let vertices = mesh();
    let vertex_buffer = init(bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX);
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&table_view) },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            wgpu::BindGroupEntry { binding: 2, resource: uniform_buffer.as_entire_binding() },
        ],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shader.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!(concat!(env!("OUT_DIR"), "/shader.wgsl")).into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let (color_format, depth_format) = (wgpu::TextureFormat::Rgba32Float, wgpu::TextureFormat::Depth32Float);
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
            })],
        },
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(color_format.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let target = |format, usage| {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: usage | wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
    };
    let color = target(color_format, wgpu::TextureUsages::COPY_SRC);
    let depth = target(depth_format, wgpu::TextureUsages::empty());
    let (color_view, depth_view) = (color.create_view(&Default::default()), depth.create_view(&Default::default()));
    // Rows of the readback are padded to wgpu's 256-byte copy alignment.
    let row = (width * 16).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_vertex_buffer(0, vertex_buffer.slice(..));
        pass.draw(0..vertices.len() as u32, 0..1);
    }
    encoder.copy_texture_to_buffer(
        color.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
        },
        color.size(),
    );
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let bytes = slice.get_mapped_range()?;
    let pixels = bytes.chunks(row as usize).flat_map(|r| bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&r[..width as usize * 16])).collect();
    Ok(Image { width, height, pixels, table_format: format })
}
