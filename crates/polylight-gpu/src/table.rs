//! The LTC table as a filtered 2D array texture: layer 0 `M^-1 = (x, y, z, w)`, layer 1
//! `(norm, fresnel, 0, 0)`, texel `(a, t)` = cell `a + t * size` (roughness along x, view along
//! y), sampled with a linear clamp-to-edge sampler exactly where `LtcTable::lookup` samples.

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
