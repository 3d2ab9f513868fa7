//! Textured quad lights on the GPU (Heitz et al. 2016, section 5.2): the host side of
//! `shaders/texture.wesl`.
//!
//! ## Layout
//!
//! - **Texels** (binding 13, `array<vec4<f32>>`): every level of every distinct texture
//!   ([`PrefilteredTexture::levels`], border included), one after the other, each level
//!   row-major from the top of its padded domain, rgb in f32 (w = 0). Textures shared by several
//!   lights (the same `Arc`) are stored once. A storage buffer, not a texture: levels of any size
//!   and any number of textures fit without an atlas or binding arrays (which llvmpipe lacks),
//!   and the shader filters exactly as [`PrefilteredTexture::sample`] does (bilinear, clamp to
//!   edge per level, linear between levels) in f32, so it needs no float32-filterable
//!   feature and has no 8-bit filter weights.
//! - **Lights** (binding 12, [`TexturedHeader`] then [`TexturedLightData`]s): each textured
//!   quad as a [`LightData`] (vertices in texture-coordinate order) plus its texture's scale,
//!   border and levels (`(first texel, width, height, 0)` each).
//!
//! Textured lights are shaded by their own loop (`shade_textured_lights`), not by the
//! untextured light loops.

use crate::error::GpuError;
use crate::gpu_types::{LightData, light_data, non_empty};
use bytemuck::{Pod, Zeroable};
use polylight::texture::{BORDER, MAX_LEVELS, PrefilteredTexture};
use polylight_scene::{Light, Scene};
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// WGSL `TexturedLights`' header: the number of textured lights that follow.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TexturedHeader {
    /// Number of [`TexturedLightData`] after the header.
    pub count: u32,
    /// Padding to the lights' 16-byte alignment.
    pub pad: [u32; 3],
}

/// WGSL `TexturedLight`: one textured quad.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TexturedLightData {
    /// The quad as an untextured light (vertices in texture-coordinate order).
    pub light: LightData,
    /// `max(W, H)` of the original image, texels.
    pub max_side: f32,
    /// Border on the left and right as a fraction of the width, `ceil(BORDER W) / W`.
    pub pad_u: f32,
    /// Border on the top and bottom as a fraction of the height, `ceil(BORDER H) / H`.
    pub pad_v: f32,
    /// Number of levels.
    pub level_count: u32,
    /// Level `k`: `(first texel, width, height, 0)`.
    pub levels: [[u32; 4]; MAX_LEVELS],
}

impl TexturedLightData {
    /// `light` textured by the texture whose levels start at texel `first` of the texel buffer.
    #[must_use]
    pub fn new(light: &Light, texture: &PrefilteredTexture, first: u32) -> Self {
        let (w, h) = (texture.width(), texture.height());
        let mut levels = [[0; 4]; MAX_LEVELS];
        let mut offset = first;
        for (slot, level) in levels.iter_mut().zip(texture.levels()) {
            *slot = [offset, level.width() as u32, level.height() as u32, 0];
            offset += (level.width() * level.height()) as u32;
        }
        // The border in texels as prefilter.rs computes it, divided in f64.
        let border = |side: usize| (BORDER * side as f64).ceil() / side as f64;
        Self {
            light: light_data(light),
            max_side: w.max(h) as f32,
            pad_u: border(w) as f32,
            pad_v: border(h) as f32,
            level_count: texture.levels().len().min(MAX_LEVELS) as u32,
            levels,
        }
    }
}

/// Texel count of all levels of `texture`.
fn texel_count(texture: &PrefilteredTexture) -> usize {
    texture.levels().iter().map(|l| l.width() * l.height()).sum()
}

/// The contents of both buffers for a list of textured lights.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TexturedData {
    /// One per textured light, in the order given.
    pub lights: Vec<TexturedLightData>,
    /// Every distinct texture's levels (see the module docs).
    pub texels: Vec<[f32; 4]>,
    /// The distinct textures, in texel-buffer order (by `Arc` identity).
    pub textures: Vec<Arc<PrefilteredTexture>>,
}

impl TexturedData {
    /// Builds both buffers' contents; textures shared (the same `Arc`) are stored once.
    #[must_use]
    pub fn new<'a>(lights: impl IntoIterator<Item = (&'a Light, &'a Arc<PrefilteredTexture>)>) -> Self {
        let mut data = Self::default();
        let mut firsts: Vec<u32> = Vec::new();
        for (light, texture) in lights {
            let index = match data.textures.iter().position(|t| Arc::ptr_eq(t, texture)) {
                Some(i) => i,
                None => {
                    firsts.push(data.texels.len() as u32);
                    for level in texture.levels() {
                        data.texels.extend(level.texels().iter().map(|t| [t[0], t[1], t[2], 0.0]));
                    }
                    debug_assert_eq!(data.texels.len() - *firsts.last().unwrap_or(&0) as usize, texel_count(texture));
                    data.textures.push(texture.clone());
                    data.textures.len() - 1
                }
            };
            data.lights.push(TexturedLightData::new(light, texture, firsts[index]));
        }
        data
    }

    /// The textured lights of `scene` (`scene.lights` with a texture), in scene order.
    #[must_use]
    pub fn from_scene(scene: &Scene) -> Self {
        Self::new(textured_lights(scene))
    }

    /// The light buffer's bytes: the header, then the lights.
    #[must_use]
    pub fn light_bytes(&self) -> Vec<u8> {
        let header = TexturedHeader { count: self.lights.len() as u32, pad: [0; 3] };
        let mut bytes = bytemuck::bytes_of(&header).to_vec();
        if self.lights.is_empty() {
            // A runtime-sized array binding needs at least one element.
            bytes.extend_from_slice(bytemuck::bytes_of(&TexturedLightData::zeroed()));
        } else {
            bytes.extend_from_slice(bytemuck::cast_slice(&self.lights));
        }
        bytes
    }

    /// The texel buffer's bytes (one zero texel when there are no textures).
    #[must_use]
    pub fn texel_bytes(&self) -> Vec<u8> {
        non_empty(&self.texels)
    }
}

/// The lights of `scene` that carry a texture, with it.
pub fn textured_lights(scene: &Scene) -> impl Iterator<Item = (&Light, &Arc<PrefilteredTexture>)> {
    scene.lights.iter().filter_map(light_texture)
}

/// A light's prefiltered texture, if it has one.
#[must_use]
pub fn light_texture(light: &Light) -> Option<(&Light, &Arc<PrefilteredTexture>)> {
    light.texture.as_ref().map(|t| (light, &t.texture))
}

/// The two buffers on the GPU, and which textures the texel buffer holds.
#[derive(Debug)]
pub(crate) struct TexturedBuffers {
    pub(crate) lights: wgpu::Buffer,
    pub(crate) texels: wgpu::Buffer,
    textures: Vec<Arc<PrefilteredTexture>>,
}

impl TexturedBuffers {
    /// Uploads `scene`'s textured lights; a texel buffer beyond the device's storage-buffer
    /// binding size is an error naming both sizes.
    pub(crate) fn new(device: &wgpu::Device, scene: &Scene) -> Result<Self, GpuError> {
        let data = TexturedData::from_scene(scene);
        let texels = texel_buffer(device, &data)?;
        Ok(Self { lights: light_buffer(device, &data.light_bytes()), texels, textures: data.textures })
    }

    /// Rewrites the lights (a move or recolour) and, if the set of textures changed, the
    /// texels; true when a buffer was replaced (the bind group must be rebuilt).
    pub(crate) fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
    ) -> Result<bool, GpuError> {
        let data = TexturedData::from_scene(scene);
        let mut replaced = false;
        let same = self.textures.len() == data.textures.len()
            && self.textures.iter().zip(&data.textures).all(|(a, b)| Arc::ptr_eq(a, b));
        if !same {
            self.texels = texel_buffer(device, &data)?;
            self.textures = data.textures.clone();
            replaced = true;
        }
        let bytes = data.light_bytes();
        if bytes.len() as u64 > self.lights.size() {
            self.lights = light_buffer(device, &bytes);
            replaced = true;
        } else {
            queue.write_buffer(&self.lights, 0, &bytes);
        }
        Ok(replaced)
    }
}

fn light_buffer(device: &wgpu::Device, bytes: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("textured lights"),
        contents: bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

fn texel_buffer(device: &wgpu::Device, data: &TexturedData) -> Result<wgpu::Buffer, GpuError> {
    let bytes = data.texel_bytes();
    let max = device.limits().max_storage_buffer_binding_size;
    if bytes.len() as u64 > max {
        return Err(GpuError::Unsupported {
            adapter: String::from("this device"),
            reason: format!(
                "the light textures need {} bytes of texels, more than its largest storage buffer ({max} bytes); \
                 use smaller textures",
                bytes.len()
            ),
        });
    }
    Ok(device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("light texels"),
        contents: &bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    }))
}
