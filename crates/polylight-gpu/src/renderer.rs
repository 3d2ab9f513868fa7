//! [`GpuRenderer`]: the device, the two pipelines and the uploaded LTC table.

use crate::error::GpuError;
use crate::gpu_types::{FrameUniform, Vertex, horizon_code};
use crate::shaders::{SHADE_OVERRIDES, SHADE_WGSL, VISIBILITY_WGSL};
use crate::table::TableFormat;
use polylight::{Fresnel, Horizon, LobeShape, LtcTable, ShadingOptions, SpecularMode};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// G-buffer normal + t, and the radiance target.
pub(crate) const FLOAT_TARGET: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// G-buffer object index + 1.
pub(crate) const OBJECT_TARGET: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Depth buffer of the visibility pass.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A headless wgpu renderer of polylight scenes (see the [crate docs](crate)). Cloning it
/// shares the device, pipelines and table (wgpu handles are reference counted).
#[derive(Clone, Debug)]
pub struct GpuRenderer {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    table_format: TableFormat,
    pub(crate) table_view: wgpu::TextureView,
    pub(crate) sampler: wgpu::Sampler,
    pub(crate) visibility_pipeline: wgpu::RenderPipeline,
    /// Shade pipelines by [`ShadeVariant`], compiled on first use (shared by clones).
    shade_pipelines: Arc<Mutex<HashMap<ShadeVariant, wgpu::RenderPipeline>>>,
    shade_module: wgpu::ShaderModule,
    shade_pipeline_layout: wgpu::PipelineLayout,
    pub(crate) visibility_layout: wgpu::BindGroupLayout,
    pub(crate) shade_layout: wgpu::BindGroupLayout,
    pub(crate) max_texture_side: u32,
    /// The table (uploaded as `table_view`), horizon treatment and specular mode of frames
    /// prepared from now on.
    shading: ShadingOptions,
}

impl GpuRenderer {
    /// Opens the first adapter of the backends in `WGPU_BACKEND` (all backends when unset),
    /// creates the device, compiles both pipelines and uploads the shipped GGX table.
    ///
    /// No adapter gives [`GpuError::NoAdapter`], whose message says that `--backend cpu` works.
    pub fn new() -> Result<Self, GpuError> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<Self, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        // No validation layers unless asked for (WGPU_VALIDATION / WGPU_DEBUG): they are rarely
        // installed and only add noise.
        desc.flags = wgpu::InstanceFlags::empty().with_env();
        let instance = wgpu::Instance::new(desc);
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let required_features = Self::required_features(&adapter);
        let limits = adapter.limits();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("polylight"),
                required_features,
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|source| GpuError::RequestDevice { adapter: adapter.get_info().name, source })?;
        Self::from_device(&adapter, device, queue)
    }

    /// The features to request for a device this renderer will share ([`Self::from_device`]):
    /// `FLOAT32_FILTERABLE` where the adapter has it (the table is then uploaded in f32).
    #[must_use]
    pub fn required_features(adapter: &wgpu::Adapter) -> wgpu::Features {
        adapter.features() & wgpu::Features::FLOAT32_FILTERABLE
    }

    /// A renderer on an existing device (e.g. a window's, so that frames can be presented
    /// without a copy through the host): checks the render-target formats on `adapter`,
    /// compiles both pipelines and uploads the shipped table ([`Self::set_shading`] takes another), in f32 if the device was
    /// created with `FLOAT32_FILTERABLE` ([`Self::required_features`]), else in f16.
    pub fn from_device(adapter: &wgpu::Adapter, device: wgpu::Device, queue: wgpu::Queue) -> Result<Self, GpuError> {
        let info = adapter.get_info();
        for (format, what) in [(FLOAT_TARGET, "Rgba32Float"), (OBJECT_TARGET, "R32Uint")] {
            if !adapter
                .get_texture_format_features(format)
                .allowed_usages
                .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
            {
                return Err(GpuError::Unsupported {
                    adapter: info.name.clone(),
                    reason: format!("cannot render to {what} textures"),
                });
            }
        }
        let table_format = TableFormat::for_features(device.features());
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shading = ShadingOptions::default();
        let (table_view, sampler) = upload_table(&device, &queue, shading.table(), table_format);
        let (visibility_layout, visibility_pipeline) = visibility_pipeline(&device);
        let (shade_layout, shade_pipeline_layout, shade_module) = shade_layout(&device);
        let plain = ShadeVariant::default();
        let first = shade_pipeline(&device, &shade_pipeline_layout, &shade_module, plain);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Wgpu { context: "creating the pipelines", message: e.to_string() });
        }
        let max_texture_side = device.limits().max_texture_dimension_2d;
        Ok(Self {
            device,
            queue,
            info,
            table_format,
            table_view,
            sampler,
            visibility_pipeline,
            shade_pipelines: Arc::new(Mutex::new(HashMap::from([(plain, first)]))),
            shade_module,
            shade_pipeline_layout,
            visibility_layout,
            shade_layout,
            max_texture_side,
            shading,
        })
    }

    /// The adapter's name, e.g. `llvmpipe (LLVM 19.1.7, 256 bits)`.
    #[must_use]
    pub fn adapter_name(&self) -> &str {
        &self.info.name
    }

    /// The adapter's backend (Vulkan, Metal, Dx12, Gl).
    #[must_use]
    pub fn backend(&self) -> wgpu::Backend {
        self.info.backend
    }

    /// Everything wgpu says about the adapter.
    #[must_use]
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// The device the renderer draws with.
    #[must_use]
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue the renderer submits to.
    #[must_use]
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Shades frames prepared after the call as `options` say (see [`ShadingOptions`]): its
    /// table (uploaded now, when it is not the one already on the device), its horizon
    /// treatment and its specular mode.
    ///
    /// - Horizon: [`Horizon::Clip`] (exact: clip to the true horizon, transform, clip again) or
    ///   [`Horizon::SphereApproximation`] (the unclipped transformed polygon's vector form factor
    ///   through the clipped-cap closed form, as `polylight::SpecularLobe::integrate_with`
    ///   computes it). Shape lights always use their own horizon handling (`polylight::shape`).
    /// - Specular: [`SpecularMode::TABLE`] (the table's Fresnel split and LTC, as engines reading
    ///   the tables do) or the per-light modes of `polylight::per_light` (`shaders/per_light.wgsl`:
    ///   the Schlick weight and the lobe's shape at each light's direction; more accurate, a few
    ///   more operations per light). Shape lights and textured quads keep the table's specular
    ///   in every mode, as `polylight_render::shade_point` does, and so does the sphere
    ///   approximation (it has no per-light form).
    ///
    /// [`crate::GpuFrame::set_horizon`] and [`crate::GpuFrame::set_specular`] change a prepared frame; its
    /// table stays the one it was prepared with.
    pub fn set_shading(&mut self, options: &ShadingOptions) {
        if options.table() != self.shading.table() {
            let (view, sampler) = upload_table(&self.device, &self.queue, options.table(), self.table_format);
            self.table_view = view;
            self.sampler = sampler;
        }
        self.shading = options.clone();
    }

    /// [`Self::set_shading`] by value.
    #[must_use]
    pub fn with_shading(mut self, options: &ShadingOptions) -> Self {
        self.set_shading(options);
        self
    }

    /// How newly prepared frames are shaded.
    #[must_use]
    pub fn shading(&self) -> &ShadingOptions {
        &self.shading
    }

    /// The horizon treatment of polygon lights for newly prepared frames.
    #[must_use]
    pub fn horizon(&self) -> Horizon {
        self.shading.horizon()
    }

    /// The specular mode of newly prepared frames.
    #[must_use]
    pub fn specular(&self) -> SpecularMode {
        self.shading.specular()
    }

    /// The texel format the LTC table was uploaded in.
    #[must_use]
    pub fn table_format(&self) -> TableFormat {
        self.table_format
    }
}

fn upload_table(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    table: &LtcTable,
    format: TableFormat,
) -> (wgpu::TextureView, wgpu::Sampler) {
    polylight_wgsl::table::create_table_texture(device, queue, table, format)
}

fn entry(binding: u32, visibility: wgpu::ShaderStages, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility, ty, count: None }
}

fn uniform() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

fn storage() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

fn texture(sample_type: wgpu::TextureSampleType, dim: wgpu::TextureViewDimension) -> wgpu::BindingType {
    wgpu::BindingType::Texture { sample_type, view_dimension: dim, multisampled: false }
}

fn visibility_pipeline(device: &wgpu::Device) -> (wgpu::BindGroupLayout, wgpu::RenderPipeline) {
    use wgpu::ShaderStages as S;
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("visibility"),
        entries: &[entry(0, S::VERTEX | S::FRAGMENT, uniform()), entry(1, S::FRAGMENT, storage())],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("visibility.wgsl"),
        source: wgpu::ShaderSource::Wgsl(VISIBILITY_WGSL.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("visibility"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let attribute = |shader_location, format, offset: usize| wgpu::VertexAttribute {
        format,
        offset: offset as u64,
        shader_location,
    };
    use std::mem::offset_of;
    use wgpu::VertexFormat as F;
    let attributes = [
        attribute(0, F::Float32x3, offset_of!(Vertex, position)),
        attribute(1, F::Uint32, offset_of!(Vertex, object)),
        attribute(2, F::Float32x3, offset_of!(Vertex, normal)),
        attribute(3, F::Float32x3, offset_of!(Vertex, face_normal)),
    ];
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("visibility"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        // Proxies are closed or two-sided: no culling, so a camera inside a sphere's cube or a
        // box still sees the far faces.
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(FLOAT_TARGET.into()), Some(OBJECT_TARGET.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    (layout, pipeline)
}

fn shade_layout(device: &wgpu::Device) -> (wgpu::BindGroupLayout, wgpu::PipelineLayout, wgpu::ShaderModule) {
    use wgpu::ShaderStages as S;
    use wgpu::TextureSampleType as T;
    use wgpu::TextureViewDimension as D;
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shade"),
        entries: &[
            entry(0, S::FRAGMENT, uniform()),
            entry(1, S::FRAGMENT, storage()),
            entry(2, S::FRAGMENT, storage()),
            entry(3, S::FRAGMENT, storage()),
            entry(4, S::FRAGMENT, texture(T::Float { filterable: true }, D::D2Array)),
            entry(5, S::FRAGMENT, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
            entry(6, S::FRAGMENT, texture(T::Float { filterable: false }, D::D2)),
            entry(7, S::FRAGMENT, texture(T::Uint, D::D2)),
            entry(8, S::FRAGMENT, storage()),
            entry(12, S::FRAGMENT, storage()),
            entry(13, S::FRAGMENT, storage()),
        ],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shade.wgsl"),
        source: wgpu::ShaderSource::Wgsl(SHADE_WGSL.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shade"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    (layout, pipeline_layout, module)
}

/// The shade pipeline with `variant`'s blocks compiled in (WGSL overrides `SHADE_*`).
fn shade_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    variant: ShadeVariant,
) -> wgpu::RenderPipeline {
    let constants = variant.constants();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shade"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_fullscreen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        // No depth: every pixel casts its own ray (and reads the mesh G-buffer), and writes.
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_shade"),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            targets: &[Some(FLOAT_TARGET.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Which optional blocks of the shade pass a frame needs: each `true` compiles that block in
/// (the WGSL override of the same place in [`SHADE_OVERRIDES`]). A block left out is one whose
/// objects or lights the frame does not have (each block keeps its own runtime condition), so
/// every variant computes the same image. Fewer blocks make a much faster shader on llvmpipe,
/// which runs every block of a shader whatever its condition (`examples/pass_timing.rs`).
///
/// The specular mode is part of the variant too (`SHADE_PER_LIGHT_FRESNEL` and
/// `SHADE_PER_LIGHT_LOBE`, false by default): unlike the blocks it changes the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct ShadeVariant {
    /// Blocks in, in the order of [`SHADE_OVERRIDES`].
    blocks: [bool; SHADE_OVERRIDES.len()],
    /// The specular of exactly clipped polygon lights.
    specular: SpecularMode,
}

impl Default for ShadeVariant {
    /// Every block in, the table's specular: the pipeline compiled at start-up.
    fn default() -> Self {
        Self { blocks: [true; SHADE_OVERRIDES.len()], specular: SpecularMode::TABLE }
    }
}

impl ShadeVariant {
    /// The variant of a frame with `uniform`'s counts and horizon mode; `textured_lights`: the
    /// frame has textured quads (their count is not in the uniform); `specular`: the frame's
    /// mode (the table's when no exactly clipped polygon light uses it).
    pub(crate) fn of(uniform: &FrameUniform, textured_lights: bool, specular: SpecularMode) -> Self {
        let u = uniform;
        let approximate = u.horizon != horizon_code::CLIP;
        Self {
            blocks: [
                u.plane_end > 0,
                u.box_end > u.plane_end,
                u.sphere_end > u.box_end,
                u.mesh_pass != 0,
                !approximate && u.convex_lights > 0,
                !approximate && u.light_count > u.convex_lights,
                approximate && u.light_count > 0,
                u.tube_end > 0,
                u.ellipse_end > u.tube_end,
                u.shape_lights > u.ellipse_end,
                textured_lights,
            ],
            specular: if !approximate && u.light_count > 0 { specular } else { SpecularMode::TABLE },
        }
    }

    /// The pipeline constants of this variant (1 in, 0 out).
    pub(crate) fn constants(&self) -> Vec<(&'static str, f64)> {
        let flag = |on: bool| f64::from(u8::from(on));
        let mut constants: Vec<_> =
            SHADE_OVERRIDES.iter().zip(self.blocks).map(|(name, on)| (*name, flag(on))).collect();
        constants.push(("SHADE_PER_LIGHT_FRESNEL", flag(self.specular.fresnel == Fresnel::PerLight)));
        constants.push(("SHADE_PER_LIGHT_LOBE", flag(self.specular.lobe == LobeShape::PerLight)));
        constants
    }
}

impl GpuRenderer {
    /// The shade pipeline of `variant`, compiled now if it is the first use.
    pub(crate) fn shade_pipeline(&self, variant: ShadeVariant) -> wgpu::RenderPipeline {
        // A poisoned lock only means another thread panicked mid-insert; the map is still valid.
        let mut pipelines = self.shade_pipelines.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        pipelines
            .entry(variant)
            .or_insert_with(|| shade_pipeline(&self.device, &self.shade_pipeline_layout, &self.shade_module, variant))
            .clone()
    }
}
