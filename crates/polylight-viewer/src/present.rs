//! [`Presenter`]: the view's last pass. Holds the LTC and reference radiance as textures and
//! draws the selected mode, tonemapped exactly like `polylight_render::image_out`'s PNGs
//! (`shaders/present.wgsl`), into the window or into an offscreen target for screenshots.

use polylight_render::HdrImage;
use rayon::prelude::*;
use std::collections::HashMap;

/// The radiance textures' format: full f32, as the renderers produce.
const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Screenshot target: 8-bit, no sRGB store, so the shader's OETF writes the PNG's bytes.
const SHOT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What the present pass draws: the mode (a pipeline constant) and the uniform.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PresentParams {
    /// 0 LTC, 1 reference, 2 difference.
    pub mode: u32,
    /// The shader's uniform.
    pub uniform: PresentUniform,
}

/// WGSL `Params`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PresentUniform {
    /// `2^exposure_ev`.
    pub exposure: f32,
    /// Relative error at the top of the heat map.
    pub heat_max: f32,
    /// Denominator floor of the relative error.
    pub eps: f32,
    /// Padding to 16 bytes.
    pub pad: f32,
}

/// The present pass and its inputs.
pub struct Presenter {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    /// One pipeline per target format and mode (the shader's constants).
    pipelines: HashMap<(wgpu::TextureFormat, u32), wgpu::RenderPipeline>,
    params: wgpu::Buffer,
    textures: Option<Textures>,
    /// RGBA texels of the last upload, kept so that the next one reuses the memory.
    texels: Vec<[f32; 4]>,
}

struct Textures {
    width: u32,
    height: u32,
    /// Our own LTC texture (for `upload_ltc`); `None` while a renderer's view is bound.
    ltc: Option<wgpu::Texture>,
    reference: wgpu::Texture,
    group: wgpu::BindGroup,
}

impl Presenter {
    /// Compiles the shader (pipelines are made per target format on first use).
    #[must_use]
    pub fn new(device: &wgpu::Device) -> Self {
        let tex = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("present"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                tex(1),
                tex(2),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("present"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("present.wgsl"),
            source: wgpu::ShaderSource::Wgsl(crate::present_shader::present_wgsl().into()),
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("present params"),
            size: std::mem::size_of::<PresentUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self { layout, pipeline_layout, module, pipelines: HashMap::new(), params, textures: None, texels: Vec::new() }
    }

    /// The size of the radiance textures, if any were uploaded.
    #[must_use]
    pub fn size(&self) -> Option<(u32, u32)> {
        self.textures.as_ref().map(|t| (t.width, t.height))
    }

    fn radiance_texture(device: &wgpu::Device, label: &str, width: u32, height: u32) -> wgpu::Texture {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: RADIANCE_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        })
    }

    /// Binds `ltc` (an Rgba32Float view of `width x height`) as the LTC radiance, and keeps
    /// (or, at a new size, makes) the reference texture.
    fn bind(
        &mut self,
        device: &wgpu::Device,
        ltc: &wgpu::TextureView,
        own: Option<wgpu::Texture>,
        width: u32,
        height: u32,
    ) {
        let reference = match self.textures.take() {
            Some(t) if (t.width, t.height) == (width, height) => t.reference,
            _ => Self::radiance_texture(device, "reference radiance", width, height),
        };
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("present"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(ltc) },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&reference.create_view(&Default::default())),
                },
            ],
        });
        self.textures = Some(Textures { width, height, ltc: own, reference, group });
    }

    /// Presents the LTC radiance straight from a renderer's target (e.g.
    /// `polylight_gpu::GpuFrame::radiance_view`, Rgba32Float, `width x height`, on the same
    /// device): no copy through the host. Call again when the target is replaced.
    pub fn set_ltc_view(&mut self, device: &wgpu::Device, view: &wgpu::TextureView, width: u32, height: u32) {
        self.bind(device, view, None, width, height);
    }

    /// Uploads the LTC radiance (resizing both textures to its size; the reference is then
    /// black until uploaded again).
    pub fn upload_ltc(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, image: &HdrImage) {
        let (width, height) = (image.width, image.height);
        let own = match &self.textures {
            Some(Textures { ltc: Some(t), width: w, height: h, .. }) if (*w, *h) == (width, height) => Some(t.clone()),
            _ => None,
        };
        let texture = match own {
            Some(t) => t,
            None => {
                let t = Self::radiance_texture(device, "ltc radiance", width, height);
                self.bind(device, &t.create_view(&Default::default()), Some(t.clone()), width, height);
                t
            }
        };
        write(queue, &texture, image, &mut self.texels);
    }

    /// Uploads the reference radiance; ignored when its size is not the LTC image's (a
    /// reference of a window size since left behind).
    pub fn upload_reference(&mut self, queue: &wgpu::Queue, image: &HdrImage) {
        if let Some(t) = &self.textures
            && (t.width, t.height) == (image.width, image.height)
        {
            write(queue, &t.reference, image, &mut self.texels);
        }
    }

    fn pipeline(&mut self, device: &wgpu::Device, format: wgpu::TextureFormat, mode: u32) -> &wgpu::RenderPipeline {
        self.pipelines.entry((format, mode)).or_insert_with(|| {
            let constants = [("MODE", f64::from(mode)), ("APPLY_OETF", if format.is_srgb() { 0.0 } else { 1.0 })];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("present"),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &self.module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &self.module,
                    entry_point: Some("fs_present"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[Some(format.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }

    /// Records the present pass into `target` (of `format`), clearing it first. Nothing is
    /// drawn (black) before the first upload.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        format: wgpu::TextureFormat,
        params: PresentParams,
    ) {
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params.uniform));
        self.pipeline(device, format, params.mode);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("present"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some(t) = &self.textures {
            pass.set_pipeline(&self.pipelines[&(format, params.mode)]);
            pass.set_bind_group(0, &t.group, &[]);
            pass.draw(0..3, 0..1);
        }
    }

    /// Draws the view offscreen at the radiance size and reads it back: 8-bit sRGB RGB,
    /// row-major from the top-left (the bytes of the screenshot PNG).
    pub fn screenshot(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        params: PresentParams,
    ) -> Result<(u32, u32, Vec<u8>), String> {
        let (width, height) = self.size().ok_or("nothing has been rendered yet")?;
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("screenshot"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHOT_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        self.encode(device, queue, &mut encoder, &target.create_view(&Default::default()), SHOT_FORMAT, params);
        crate::readback::read_rgb8(device, queue, encoder, &target, crate::readback::ChannelOrder::Rgba)
    }
}

/// Writes `image` (RGB f32) into an Rgba32Float texture of its size, through `texels`. The
/// texels are filled on all threads into memory kept from the last upload: a fresh buffer
/// filled on one thread costs a noticeable part of a frame (`docs/performance.md`, "Viewer").
fn write(queue: &wgpu::Queue, texture: &wgpu::Texture, image: &HdrImage, texels: &mut Vec<[f32; 4]>) {
    texels.resize(image.pixels.len(), [0.0; 4]);
    texels.par_iter_mut().zip(&image.pixels).for_each(|(t, p)| *t = [p[0], p[1], p[2], 1.0]);
    queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(image.width * 16),
            rows_per_image: Some(image.height),
        },
        wgpu::Extent3d { width: image.width, height: image.height, depth_or_array_layers: 1 },
    );
}
