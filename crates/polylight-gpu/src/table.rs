//! The LTC table as a filtered 2D array texture: layer 0 `M^-1 = (x, y, z, w)`, layer 1
//! `(norm, fresnel, 0, 0)`, texel `(a, t)` = cell `a + t * size` (roughness along x, view along
//! y), sampled with a linear clamp-to-edge sampler exactly where `LtcTable::lookup` samples.
//! The texture, its formats and texels are [`polylight_wgsl::table`]'s, re-exported here.

pub use polylight_wgsl::table::{TableFormat, table_bytes, table_texels};
