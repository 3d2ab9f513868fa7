//! [`GpuFrame`]: one scene uploaded at one image size, drawn and read back.

use crate::error::GpuError;
use crate::gpu_types::{FrameUniform, SceneData, horizon_code_of, non_empty};
use crate::light_texture::TexturedBuffers;
use crate::renderer::{DEPTH_FORMAT, FLOAT_TARGET, GpuRenderer, OBJECT_TARGET, ShadeVariant};
use polylight_scene::{HdrImage, Scene};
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

/// One pass of a frame, run alone by [`GpuFrame::draw_pass`] to time it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// The visibility pass's target clears, without drawing anything (nothing without meshes).
    Clears,
    /// The visibility pass: clears and the mesh triangles' draw (nothing without meshes).
    Visibility,
    /// The shading pass: the full-screen ray cast and shading.
    Shade,
}

/// A scene uploaded at one image size: its buffers, bind groups and targets.
pub struct GpuFrame {
    /// A clone (wgpu handles are shared): the frame does not borrow the renderer.
    renderer: GpuRenderer,
    width: u32,
    height: u32,
    /// The mesh triangles (none: the visibility pass is not drawn).
    vertex_buffer: Option<(wgpu::Buffer, u32)>,
    object_count: usize,
    frame_buffer: wgpu::Buffer,
    objects: wgpu::Buffer,
    materials: wgpu::Buffer,
    lights: wgpu::Buffer,
    /// Tubes, disks, ellipses, spheres ([`crate::gpu_types::ShapeLightData`]).
    shape_lights: wgpu::Buffer,
    /// Textured quad lights and their texels (`light_texture`).
    textured: TexturedBuffers,
    /// How polygon lights meet the horizon (the renderer's at `prepare`, then [`Self::set_horizon`]).
    horizon: polylight::Horizon,
    /// Polygon lights' specular (the renderer's at `prepare`, then [`Self::set_specular`]).
    specular: polylight::SpecularMode,
    /// The frame uniform last written (its counts pick the variant).
    uniform: FrameUniform,
    /// The scene has textured quads (not counted in the uniform).
    textured_lights: bool,
    /// The shade pipeline's optional blocks this frame needs (its objects, lights and horizon mode).
    variant: ShadeVariant,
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

/// A storage buffer of `contents` (one zeroed `T` when empty: bindings may not be empty),
/// writable by `queue.write_buffer`.
fn storage_buffer<T: bytemuck::Pod>(device: &wgpu::Device, label: &str, items: &[T]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &non_empty(items),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

// Rendering through a frame: here rather than in renderer.rs, so that the renderer module does
// not import the frame module (a frame holds a renderer).
impl GpuRenderer {
    /// Renders `scene` at `width x height`: linear HDR radiance with the layout of
    /// `polylight_render::render_cpu` (row-major from the top-left pixel).
    pub fn render(&self, scene: &Scene, width: u32, height: u32) -> Result<HdrImage, GpuError> {
        Ok(self.render_detailed(scene, width, height)?.image)
    }

    /// [`GpuRenderer::render`] with the hit object of every pixel and the count of
    /// non-finite pixels.
    pub fn render_detailed(&self, scene: &Scene, width: u32, height: u32) -> Result<GpuRender, GpuError> {
        self.prepare(scene, width, height)?.draw_and_read_back()
    }

    /// Uploads `scene` and allocates the targets for `width x height`, ready to draw
    /// repeatedly (what the benchmarks time).
    pub fn prepare(&self, scene: &Scene, width: u32, height: u32) -> Result<GpuFrame, GpuError> {
        GpuFrame::new(self, scene, width, height)
    }
}

impl GpuFrame {
    pub(crate) fn new(renderer: &GpuRenderer, scene: &Scene, width: u32, height: u32) -> Result<Self, GpuError> {
        let max = renderer.max_texture_side;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GpuError::ImageSize { width, height, max });
        }
        let device = &renderer.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let data = SceneData::new(scene);
        let mut uniform = FrameUniform::new(&scene.camera, width, height, &data);
        let horizon = renderer.horizon();
        uniform.horizon = horizon_code_of(horizon);
        let frame_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("frame"),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        // An absent list gets one zeroed element that nothing reads (the counts are 0).
        let objects = storage_buffer(device, "objects", &data.objects);
        let materials = storage_buffer(device, "materials", &data.materials);
        let lights = storage_buffer(device, "lights", &data.lights);
        let shape_lights = storage_buffer(device, "shape lights", &data.shape_lights);
        let textured = TexturedBuffers::new(device, scene)?;
        let vertex_buffer = (!data.vertices.is_empty()).then(|| {
            let b = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("vertices"),
                contents: bytemuck::cast_slice(&data.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
            (b, data.vertices.len() as u32)
        });
        let target = |label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages, full: bool| {
            let (w, h) = if full { (width, height) } else { (1, 1) };
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        use wgpu::TextureUsages as U;
        // The mesh G-buffer only where there are meshes (1x1 placeholders otherwise, never read).
        let meshes = vertex_buffer.is_some();
        let normal_t = target("gbuffer normal t", FLOAT_TARGET, U::RENDER_ATTACHMENT | U::TEXTURE_BINDING, meshes);
        let object = target("gbuffer object", OBJECT_TARGET, U::RENDER_ATTACHMENT | U::TEXTURE_BINDING, meshes);
        let depth = target("depth", DEPTH_FORMAT, U::RENDER_ATTACHMENT, meshes);
        let color = target("radiance", FLOAT_TARGET, U::RENDER_ATTACHMENT | U::COPY_SRC | U::TEXTURE_BINDING, true);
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
        let shade_group = shade_group(
            renderer,
            &frame_buffer,
            &objects,
            &materials,
            &lights,
            &shape_lights,
            &textured,
            &normal_t_view,
            &object_view,
        );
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
            renderer: renderer.clone(),
            width,
            height,
            vertex_buffer,
            object_count: data.objects.len(),
            frame_buffer,
            objects,
            materials,
            lights,
            shape_lights,
            textured,
            horizon,
            specular: renderer.specular(),
            uniform,
            textured_lights: has_textured_lights(scene),
            variant: ShadeVariant::of(&uniform, has_textured_lights(scene), renderer.specular()),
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

    /// Re-uploads what a viewer changes between frames, by buffer writes: the camera, the
    /// objects' eye-relative data and materials, and the lights (a larger light or material
    /// list gets a new buffer). The objects and their meshes must be those prepared: a scene
    /// with another object count gives [`GpuError::SceneChanged`] (prepare it instead).
    pub fn update(&mut self, scene: &Scene) -> Result<(), GpuError> {
        if scene.objects.len() != self.object_count {
            return Err(GpuError::SceneChanged { prepared: self.object_count, given: scene.objects.len() });
        }
        let renderer = &self.renderer;
        let (device, queue) = (&renderer.device, &renderer.queue);
        let data = SceneData::without_meshes(scene);
        let mut uniform = FrameUniform::new(&scene.camera, self.width, self.height, &data);
        uniform.mesh_pass = u32::from(self.vertex_buffer.is_some());
        uniform.horizon = horizon_code_of(self.horizon);
        self.uniform = uniform;
        self.textured_lights = has_textured_lights(scene);
        self.variant = ShadeVariant::of(&uniform, self.textured_lights, self.specular);
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&uniform));
        queue.write_buffer(&self.objects, 0, &non_empty(&data.objects));
        let mut regroup = false;
        for (buffer, bytes, label) in [
            (&mut self.materials, non_empty(&data.materials), "materials"),
            (&mut self.lights, non_empty(&data.lights), "lights"),
            (&mut self.shape_lights, non_empty(&data.shape_lights), "shape lights"),
        ] {
            if (bytes.len() as u64) > buffer.size() {
                *buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: &bytes,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                });
                regroup = true;
            } else {
                queue.write_buffer(buffer, 0, &bytes);
            }
        }
        regroup |= self.textured.update(device, queue, scene)?;
        if regroup {
            self.shade_group = shade_group(
                renderer,
                &self.frame_buffer,
                &self.objects,
                &self.materials,
                &self.lights,
                &self.shape_lights,
                &self.textured,
                &self.normal_t_view,
                &self.object_view,
            );
        }
        Ok(())
    }

    /// How polygon lights meet the horizon in the next draws: exact clipping or the sphere
    /// approximation (`polylight::Horizon`); rewrites the frame uniform's flag only.
    pub fn set_horizon(&mut self, horizon: polylight::Horizon) {
        self.horizon = horizon;
        self.uniform.horizon = horizon_code_of(horizon);
        self.variant = ShadeVariant::of(&self.uniform, self.textured_lights, self.specular);
        let offset = std::mem::offset_of!(FrameUniform, horizon) as u64;
        self.renderer.queue.write_buffer(&self.frame_buffer, offset, bytemuck::bytes_of(&horizon_code_of(horizon)));
    }

    /// How polygon lights' specular is shaded in the next draws (see
    /// [`GpuRenderer::set_specular`]); picks the shade pipeline only, nothing is uploaded.
    pub fn set_specular(&mut self, specular: polylight::SpecularMode) {
        self.specular = specular;
        self.variant = ShadeVariant::of(&self.uniform, self.textured_lights, specular);
    }

    /// The specular mode asked for (the sphere approximation shades with the table's whatever
    /// it is).
    #[must_use]
    pub fn specular(&self) -> polylight::SpecularMode {
        self.specular
    }

    /// The horizon treatment of polygon lights in use.
    #[must_use]
    pub fn horizon(&self) -> polylight::Horizon {
        self.horizon
    }

    /// The radiance target of the last draw (Rgba32Float: linear rgb, alpha the object code
    /// of [`GpuRender`]), e.g. for a present pass to sample without a host round trip.
    #[must_use]
    pub fn radiance_view(&self) -> &wgpu::TextureView {
        &self.color_view
    }

    /// The object (index into `scene.objects`) hit at pixel `(x, y)` of the last draw, by
    /// copying that one texel back; `None` for nothing or a pixel outside the image.
    pub fn object_at(&self, x: u32, y: u32) -> Result<Option<usize>, GpuError> {
        if x >= self.width || y >= self.height {
            return Ok(None);
        }
        let device = &self.renderer.device;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pick"),
            size: u64::from(PIXEL_BYTES),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pick") });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.color,
                mip_level: 0,
                origin: wgpu::Origin3d { x, y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: None, rows_per_image: None },
            },
            wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
        );
        self.renderer.queue.submit([encoder.finish()]);
        let texel: Vec<f32> = bytemuck::pod_collect_to_vec(&map_read(device, &buffer)?);
        let code = texel.get(3).copied().unwrap_or(0.0).abs() as usize;
        Ok(code.checked_sub(1))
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
        self.encode_pass(encoder, Pass::Visibility);
        self.encode_pass(encoder, Pass::Shade);
    }

    /// Records one pass (`Pass::Clears`: the visibility pass's clears without its draw).
    fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, which: Pass) {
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
        // Without meshes there is no visibility pass at all (the shading pass casts every ray).
        if which != Pass::Shade && self.vertex_buffer.is_some() {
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
            if let Some((buffer, count)) = &self.vertex_buffer
                && which == Pass::Visibility
            {
                pass.set_pipeline(&self.renderer.visibility_pipeline);
                pass.set_bind_group(0, &self.visibility_group, &[]);
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..*count, 0..1);
            }
        }
        if which != Pass::Shade {
            return;
        }
        // Load, not clear: the shading pass writes every pixel (0 where nothing is hit).
        let load = wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shade"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.color_view,
                depth_slice: None,
                resolve_target: None,
                ops: load,
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.renderer.shade_pipeline(self.variant));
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

    /// Records and runs one pass alone and waits for it: what the pass timings measure. The
    /// shading pass reads the mesh G-buffer the last visibility pass left.
    pub fn draw_pass(&self, pass: Pass) -> Result<(), GpuError> {
        let device = &self.renderer.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("polylight") });
        self.encode_pass(&mut encoder, pass);
        self.renderer.queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Readback(e.to_string()))?;
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Wgpu { context: "rendering", message: e.to_string() });
        }
        Ok(())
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
        let bytes = map_read(&self.renderer.device, &self.readback)?;
        Ok(decode(&bytes, self.width, self.height, self.padded_row))
    }
}

/// Whether `scene` has textured quads (a shade pipeline block of their own).
fn has_textured_lights(scene: &Scene) -> bool {
    scene.lights.iter().any(|l| l.texture.is_some())
}

/// Maps `buffer` (after its copy was submitted), waits, and returns its bytes.
fn map_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        // The receiver outlives the wait below; a failed send only means it gave up.
        let _ = sender.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver.recv().map_err(|e| GpuError::Readback(e.to_string()))?.map_err(|e| GpuError::Readback(e.to_string()))?;
    let bytes = slice.get_mapped_range().map_err(|e| GpuError::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// The shading pass's bind group (layout in the crate docs).
#[allow(clippy::too_many_arguments)] // One per binding group of the layout: clearer than a struct.
fn shade_group(
    renderer: &GpuRenderer,
    frame: &wgpu::Buffer,
    objects: &wgpu::Buffer,
    materials: &wgpu::Buffer,
    lights: &wgpu::Buffer,
    shape_lights: &wgpu::Buffer,
    textured: &TexturedBuffers,
    normal_t: &wgpu::TextureView,
    object: &wgpu::TextureView,
) -> wgpu::BindGroup {
    use wgpu::BindingResource as R;
    renderer.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shade"),
        layout: &renderer.shade_layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: frame.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: objects.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: materials.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: lights.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 4, resource: R::TextureView(&renderer.table_view) },
            wgpu::BindGroupEntry { binding: 5, resource: R::Sampler(&renderer.sampler) },
            wgpu::BindGroupEntry { binding: 6, resource: R::TextureView(normal_t) },
            wgpu::BindGroupEntry { binding: 7, resource: R::TextureView(object) },
            wgpu::BindGroupEntry { binding: 8, resource: shape_lights.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 12, resource: textured.lights.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 13, resource: textured.texels.as_entire_binding() },
        ],
    })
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
