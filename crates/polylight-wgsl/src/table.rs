//! The LTC table as a filtered 2D array texture for a user's device: layer 0
//! `M^-1 = (x, y, z, w)`, layer 1 `(norm, fresnel, 0, 0)`, texel `(a, t)` = cell `a + t * size`
//! (roughness along x, view along y), sampled with a linear clamp-to-edge sampler exactly where
//! `LtcTable::lookup` samples (the `table` module's `ltc_lookup`).

use polylight::LtcTable;

/// Which texel format the table was uploaded in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// Full f32, used when the adapter can filter it (`FLOAT32_FILTERABLE`).
    Rgba32Float,
    /// Half floats (always filterable): the fallback. f16 keeps 11 significant bits, a
    /// relative rounding of at most 2^-11 = 4.9e-4 per entry.
    Rgba16Float,
}

impl TableFormat {
    /// The wgpu format.
    #[must_use]
    pub fn wgpu(self) -> wgpu::TextureFormat {
        match self {
            Self::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
            Self::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
        }
    }

    /// Bytes per texel.
    #[must_use]
    pub fn texel_bytes(self) -> u32 {
        match self {
            Self::Rgba32Float => 16,
            Self::Rgba16Float => 8,
        }
    }

    /// The format for an adapter with `features`.
    #[must_use]
    pub fn for_features(features: wgpu::Features) -> Self {
        if features.contains(wgpu::Features::FLOAT32_FILTERABLE) { Self::Rgba32Float } else { Self::Rgba16Float }
    }
}

/// The two layers' texels, layer 0 then layer 1, each `size * size` RGBA in cell order.
#[must_use]
pub fn table_texels(table: &LtcTable) -> Vec<[f32; 4]> {
    let m_inv = table.cells().map(|c| c.m_inv);
    let albedo: Vec<_> = table.cells().map(|c| [c.norm, c.fresnel, 0.0, 0.0]).collect();
    m_inv.chain(albedo).collect()
}

/// The texels as bytes in `format`.
#[must_use]
pub fn table_bytes(table: &LtcTable, format: TableFormat) -> Vec<u8> {
    let texels = table_texels(table);
    match format {
        TableFormat::Rgba32Float => bytemuck::cast_slice(&texels).to_vec(),
        TableFormat::Rgba16Float => {
            let halves: Vec<u16> = texels.iter().flatten().map(|&x| half::f16::from_f32(x).to_bits()).collect();
            bytemuck::cast_slice(&halves).to_vec()
        }
    }
}

/// Uploads `table` in `format` to a new 2-layer texture on `device` and returns its
/// `D2Array` view and the linear clamp-to-edge sampler that `ltc_lookup` expects. Pick the
/// format with [`TableFormat::for_features`] of the device's features.
#[must_use]
pub fn create_table_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    table: &LtcTable,
    format: TableFormat,
) -> (wgpu::TextureView, wgpu::Sampler) {
    let size = table.size() as u32;
    let extent = wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 2 };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("ltc table"),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: format.wgpu(),
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &table_bytes(table, format),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size * format.texel_bytes()),
            rows_per_image: Some(size),
        },
        extent,
    );
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("ltc table"),
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("ltc table"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        address_mode_w: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    (view, sampler)
}

/// The bind group layout entries of the table texture (`texture_2d_array<f32>`, filterable
/// float) at `texture_binding` and its filtering sampler at `sampler_binding`, visible to
/// `visibility`: add both to your layout and bind [`create_table_texture`]'s view and sampler.
#[must_use]
pub fn layout_entries(
    texture_binding: u32,
    sampler_binding: u32,
    visibility: wgpu::ShaderStages,
) -> [wgpu::BindGroupLayoutEntry; 2] {
    [
        wgpu::BindGroupLayoutEntry {
            binding: texture_binding,
            visibility,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: sampler_binding,
            visibility,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        },
    ]
}
