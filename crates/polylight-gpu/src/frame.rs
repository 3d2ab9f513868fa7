//! [`GpuFrame`]: one scene uploaded at one image size, drawn and read back.

use crate::error::GpuError;
use crate::gpu_types::{FrameUniform, SceneData};
use crate::renderer::{DEPTH_FORMAT, FLOAT_TARGET, GpuRenderer, OBJECT_TARGET};
use polylight_render::{HdrImage, Scene};
use wgpu::util::DeviceExt;

/// Bytes per pixel of the radiance target (Rgba32Float).
const PIXEL_BYTES: u32 = 16;

/// A GPU render and what the shader reported per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuRender {
    /// Linear HDR radiance, laid out like `polylight_render::render_cpu`'s.
    pub image: HdrImage,
    /// Per pixel (same order): 0 where the ray hit nothing, else the index of the object hit
    /// plus 1.
    pub objects: Vec<u32>,
    /// Pixels whose radiance was not finite, written as 0 (expected: none).
    pub non_finite_pixels: usize,
}

/// A scene uploaded at one image size: its buffers, bind groups and targets.
pub struct GpuFrame<'r> {
    renderer: &'r GpuRenderer,
    width: u32,
    height: u32,
    vertex_buffer: Option<(wgpu::Buffer, u32)>,
    visibility_group: wgpu::BindGroup,
    shade_group: wgpu::BindGroup,
    normal_t_view: wgpu::TextureView,
    object_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl<'r> GpuFrame<'r> {
    pub(crate) fn new(renderer: &'r GpuRenderer, scene: &Scene, width: u32, height: u32) -> Result<Self, GpuError> {
        let max = renderer.max_texture_side;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GpuError::ImageSize { width, height, max });
        }
        let device = &renderer.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let data = SceneData::new(scene);
        let uniform = FrameUniform::new(&scene.camera, width, height, data.lights.len() as u32);
        let buffer = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let storage = wgpu::BufferUsages::STORAGE;
        // Storage bindings may not be empty: an absent list gets one zeroed element that
        // nothing reads (no vertex names an object, the light count is 0).
        let frame_buffer = buffer("frame", bytemuck::bytes_of(&uniform), wgpu::BufferUsages::UNIFORM);
        let objects = buffer("objects", &non_empty(&data.objects), storage);
        let materials = buffer("materials", &non_empty(&data.materials), storage);
        let lights = buffer("lights", &non_empty(&data.lights), storage);
        let vertex_buffer = (!data.vertices.is_empty()).then(|| {
            let b = buffer("vertices", bytemuck::cast_slice(&data.vertices), wgpu::BufferUsages::VERTEX);
            (b, data.vertices.len() as u32)
        });
        let target = |label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        use wgpu::TextureUsages as U;
        let normal_t = target("gbuffer normal t", FLOAT_TARGET, U::RENDER_ATTACHMENT | U::TEXTURE_BINDING);
        let object = target("gbuffer object", OBJECT_TARGET, U::RENDER_ATTACHMENT | U::TEXTURE_BINDING);
        let depth = target("depth", DEPTH_FORMAT, U::RENDER_ATTACHMENT);
        let color = target("radiance", FLOAT_TARGET, U::RENDER_ATTACHMENT | U::COPY_SRC);
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let (normal_t_view, object_view, depth_view, color_view) =
            (view(&normal_t), view(&object), view(&depth), view(&color));
        let visibility_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("visibility"),
            layout: &renderer.visibility_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: objects.as_entire_binding() },
            ],
        });
        let shade_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shade"),
            layout: &renderer.shade_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: objects.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: materials.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: lights.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&renderer.table_view) },
                wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::Sampler(&renderer.sampler) },
                wgpu::BindGroupEntry { binding: 6, resource: wgpu::BindingResource::TextureView(&normal_t_view) },
                wgpu::BindGroupEntry { binding: 7, resource: wgpu::BindingResource::TextureView(&object_view) },
            ],
        });
        let padded_row =
            (width * PIXEL_BYTES).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let oom_error = pollster::block_on(oom.pop());
        if let Some(e) = pollster::block_on(scope.pop()).or(oom_error) {
            return Err(GpuError::Wgpu { context: "uploading the scene", message: e.to_string() });
        }
        Ok(Self {
            renderer,
            width,
            height,
            vertex_buffer,
            visibility_group,
            shade_group,
            normal_t_view,
            object_view,
            depth_view,
            color,
            color_view,
            readback,
            padded_row,
        })
    }

    /// Image width.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Records both passes.
    fn encode_passes(&self, encoder: &mut wgpu::CommandEncoder) {
        let clear = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("visibility"),
                color_attachments: &[clear(&self.normal_t_view), clear(&self.object_view)],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth_view,
                    // frag_depth = 1 / (1 + t): nearer is larger; 0 is "infinitely far". Kept
                    // for the shading pass, whose depth test skips the pixels nothing hit.
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some((buffer, count)) = &self.vertex_buffer {
                pass.set_pipeline(&self.renderer.visibility_pipeline);
                pass.set_bind_group(0, &self.visibility_group, &[]);
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..*count, 0..1);
            }
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shade"),
            color_attachments: &[clear(&self.color_view)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.renderer.shade_pipeline);
        pass.set_bind_group(0, &self.shade_group, &[]);
        pass.draw(0..3, 0..1);
    }

    fn encode_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d { width: self.width, height: self.height, depth_or_array_layers: 1 },
        );
    }

    fn submit(&self, draw: bool, copy: bool) -> Result<(), GpuError> {
        let device = &self.renderer.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("polylight") });
        if draw {
            self.encode_passes(&mut encoder);
        }
        if copy {
            self.encode_copy(&mut encoder);
        }
        self.renderer.queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Readback(e.to_string()))?;
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Wgpu { context: "rendering", message: e.to_string() });
        }
        Ok(())
    }

    /// Draws the frame and waits for the GPU to finish (submit + `device.poll(Wait)`), without
    /// reading it back.
    pub fn draw(&self) -> Result<(), GpuError> {
        self.submit(true, false)
    }

    /// Copies the last drawn frame back to the host.
    pub fn read_back(&self) -> Result<GpuRender, GpuError> {
        self.submit(false, true)?;
        self.map_and_decode()
    }

    /// Draws, copies and reads back in one submission.
    pub fn draw_and_read_back(&self) -> Result<GpuRender, GpuError> {
        self.submit(true, true)?;
        self.map_and_decode()
    }

    fn map_and_decode(&self) -> Result<GpuRender, GpuError> {
        let slice = self.readback.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            // The receiver outlives the wait below; a failed send only means it gave up.
            let _ = sender.send(r);
        });
        self.renderer
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let render = {
            let mapped = slice.get_mapped_range().map_err(|e| GpuError::Readback(e.to_string()))?;
            decode(&mapped, self.width, self.height, self.padded_row)
        };
        self.readback.unmap();
        Ok(render)
    }
}

/// Unpads the rows and splits each texel into radiance and the object code in alpha
/// (`id`, or `-id` where the shader found a non-finite radiance; 0 = nothing hit).
fn decode(bytes: &[u8], width: u32, height: u32, padded_row: u32) -> GpuRender {
    let mut image = HdrImage::black(width, height);
    let mut objects = vec![0; image.pixels.len()];
    let mut non_finite_pixels = 0;
    let row_bytes = (width * PIXEL_BYTES) as usize;
    for y in 0..height as usize {
        let start = y * padded_row as usize;
        let row: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes[start..start + row_bytes]);
        for (x, texel) in row.chunks_exact(4).enumerate() {
            let i = x + y * width as usize;
            let code = texel[3];
            if code < 0.0 {
                non_finite_pixels += 1;
            } else {
                image.pixels[i] = [texel[0], texel[1], texel[2]];
            }
            objects[i] = code.abs() as u32;
        }
    }
    GpuRender { image, objects, non_finite_pixels }
}

/// The bytes of `items`, or of one zeroed item when there are none.
fn non_empty<T: bytemuck::Pod>(items: &[T]) -> Vec<u8> {
    if items.is_empty() { vec![0; std::mem::size_of::<T>()] } else { bytemuck::cast_slice(items).to_vec() }
}
