//! DDS (DirectDraw Surface): the two layers as two RGBA16F 2D textures, legacy header with
//! FourCC 113 (`D3DFMT_A16B16G16R16F`, `DXGI_FORMAT_R16G16B16A16_FLOAT`), the form the 2016
//! fitter's DDS tables take. DDS has no metadata field: the reserved words carry the tag
//! `polylight` and the caller writes the provenance beside the files.

use super::LtcTable;

const MAGIC: &[u8; 4] = b"DDS ";
const HEADER_SIZE: u32 = 124;
const DDSD_CAPS: u32 = 0x1;
const DDSD_HEIGHT: u32 = 0x2;
const DDSD_WIDTH: u32 = 0x4;
const DDSD_PITCH: u32 = 0x8;
const DDSD_PIXELFORMAT: u32 = 0x1000;
const DDPF_FOURCC: u32 = 0x4;
const D3DFMT_A16B16G16R16F: u32 = 113;
const DDSCAPS_TEXTURE: u32 = 0x1000;

fn one_texture(size: u32, texels: &[[f32; 4]]) -> Vec<u8> {
    let mut out = Vec::with_capacity(128 + texels.len() * 8);
    out.extend_from_slice(MAGIC);
    let flags = DDSD_CAPS | DDSD_HEIGHT | DDSD_WIDTH | DDSD_PITCH | DDSD_PIXELFORMAT;
    for word in [HEADER_SIZE, flags, size, size, size * 8, 0, 0] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    let mut reserved = [0u8; 44];
    reserved[..9].copy_from_slice(b"polylight");
    out.extend_from_slice(&reserved);
    for word in [32, DDPF_FOURCC, D3DFMT_A16B16G16R16F, 0, 0, 0, 0, 0] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    for word in [DDSCAPS_TEXTURE, 0, 0, 0, 0] {
        out.extend_from_slice(&word.to_le_bytes());
    }
    debug_assert_eq!(out.len(), 128);
    for texel in texels {
        for &x in texel {
            out.extend_from_slice(&half::f16::from_f32(x).to_le_bytes());
        }
    }
    out
}

/// The table's two layers as two DDS files (`M^-1`, then `(norm, fresnel, 0, 0)`; see the
/// [module docs](super)).
#[must_use]
pub fn dds_rgba16f(table: &LtcTable) -> [Vec<u8>; 2] {
    let size = table.size() as u32;
    table.rgba_layers().map(|layer| one_texture(size, &layer))
}
