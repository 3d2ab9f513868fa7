//! The `.pltc` table file: a fixed little-endian header, a provenance string, then the cells.
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | `[u8; 8]` | magic `PLTCTAB\0` |
//! | 8 | u32 | version (1) |
//! | 12 | u32 | size (cells per side, 8..=256) |
//! | 16 | u32 | channels (6) |
//! | 20 | u32 | parametrisation: bits 0..16 = layout, 1 = roughness axis `a/(size-1)`, view axis `sqrt(1 - cos theta)`; bits 16..32 = BRDF ([`TableBrdf::id`]: 0 = GGX, so every older file reads as GGX) |
//! | 24 | f32 | parameter clamp (the BRDF's, [`TableBrdf::parameter_min`]: `Ggx::ALPHA_MIN` for GGX) |
//! | 28 | f32 | `cos theta` of the last row ([`super::COS_THETA_MIN`]) |
//! | 32 | u32 | provenance length in bytes |
//! | 36 | u32 | CRC-32 of everything after the header |
//! | 40 | UTF-8 | provenance |
//! | .. | f32 | `size * size * 6` values, cell `a + t * size`, channel fastest |

use super::{CHANNELS, COS_THETA_MIN, LtcTable, SIZE_RANGE, TableBrdf};
use std::path::Path;

/// File magic.
pub const MAGIC: [u8; 8] = *b"PLTCTAB\0";
/// Current format version.
pub const VERSION: u32 = 1;
const PARAMETRISATION: u32 = 1;
const HEADER_LEN: usize = 40;

/// What is wrong with a table or its file.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// Reading or writing failed.
    #[error("table file {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file ends early.
    #[error("table is truncated: {found} bytes, expected {expected}")]
    Truncated {
        /// Bytes needed.
        expected: usize,
        /// Bytes present.
        found: usize,
    },
    /// Extra bytes after the cells.
    #[error("table has {0} unexpected trailing bytes")]
    TrailingBytes(usize),
    /// Not a polylight table.
    #[error("not a polylight table (magic {0:?})")]
    Magic([u8; 8]),
    /// A version this build cannot read.
    #[error("table format version {0} is not supported (this build reads version {VERSION})")]
    Version(u32),
    /// Size outside 8..=256.
    #[error("table size {0} is outside 8..=256")]
    Size(u64),
    /// Wrong number of channels or parametrisation.
    #[error("table layout not supported: {0}")]
    Layout(String),
    /// Wrong number of cells.
    #[error("table has {found} cells, expected {expected}")]
    CellCount {
        /// size * size.
        expected: usize,
        /// Given.
        found: usize,
    },
    /// The checksum does not match: the file is corrupt.
    #[error("table is corrupt: CRC-32 {found:#010x}, header says {expected:#010x}")]
    Checksum {
        /// From the header.
        expected: u32,
        /// Computed.
        found: u32,
    },
    /// A NaN or infinite value.
    #[error("table cell {cell} channel {channel} is not finite")]
    NotFinite {
        /// Cell index.
        cell: usize,
        /// Channel index.
        channel: usize,
    },
    /// A finite value no fitted table file holds: a negative norm, or a Fresnel term outside
    /// `[0, norm]`.
    #[error("table cell {cell} is impossible: {message}")]
    Implausible {
        /// Cell index.
        cell: usize,
        /// What is wrong.
        message: String,
    },
    /// The provenance is not UTF-8.
    #[error("table provenance is not UTF-8")]
    Provenance,
}

pub(super) fn check_finite(cells: &[[f32; CHANNELS]]) -> Result<(), TableError> {
    for (cell, c) in cells.iter().enumerate() {
        if let Some(channel) = c.iter().position(|x| !x.is_finite()) {
            return Err(TableError::NotFinite { cell, channel });
        }
    }
    Ok(())
}

/// A table file's cells are ones a fit can produce: `0 <= fresnel <= norm` (the norm integrates
/// a non-negative lobe, the Fresnel term the same lobe weighed by `(1 - V.H)^5 <= 1`), so a
/// corrupt file with a valid checksum cannot shade negative light. (The norm has no upper
/// bound: lobes fitted to other BRDFs, e.g. sheen near grazing, exceed 1.) (A singular `M^-1` is accepted:
/// shading falls back to the table's averages there.)
fn check_plausible(cells: &[[f32; CHANNELS]]) -> Result<(), TableError> {
    for (cell, c) in cells.iter().enumerate() {
        let (norm, fresnel) = (c[4], c[5]);
        let message = if norm < 0.0 {
            format!("norm {norm} is negative")
        } else if !(0.0..=norm * (1.0 + 1e-4) + 1e-7).contains(&fresnel) {
            format!("Fresnel term {fresnel} is outside [0, norm = {norm}]")
        } else {
            continue;
        };
        return Err(TableError::Implausible { cell, message });
    }
    Ok(())
}

fn read_u32(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

impl LtcTable {
    /// Serialises the table.
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut body = self.provenance.as_bytes().to_vec();
        for c in &self.cells {
            for x in c {
                body.extend_from_slice(&x.to_le_bytes());
            }
        }
        let mut out = Vec::with_capacity(HEADER_LEN + body.len());
        out.extend_from_slice(&MAGIC);
        let parametrisation = PARAMETRISATION | u32::from(self.brdf.id()) << 16;
        for word in [VERSION, self.size as u32, CHANNELS as u32, parametrisation] {
            out.extend_from_slice(&word.to_le_bytes());
        }
        out.extend_from_slice(&self.brdf.parameter_min().to_le_bytes());
        out.extend_from_slice(&(COS_THETA_MIN as f32).to_le_bytes());
        out.extend_from_slice(&(self.provenance.len() as u32).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
        out.extend_from_slice(&body);
        out
    }

    /// Parses a table, checking every header field, the length and the checksum.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, TableError> {
        if bytes.len() < HEADER_LEN {
            return Err(TableError::Truncated { expected: HEADER_LEN, found: bytes.len() });
        }
        let magic: [u8; 8] = bytes[..8].try_into().expect("8 bytes");
        if magic != MAGIC {
            return Err(TableError::Magic(magic));
        }
        let version = read_u32(bytes, 8);
        if version != VERSION {
            return Err(TableError::Version(version));
        }
        let size = read_u32(bytes, 12) as usize;
        if !SIZE_RANGE.contains(&size) {
            return Err(TableError::Size(size as u64));
        }
        let channels = read_u32(bytes, 16);
        if channels as usize != CHANNELS {
            return Err(TableError::Layout(format!("{channels} channels, expected {CHANNELS}")));
        }
        let parametrisation = read_u32(bytes, 20);
        if parametrisation & 0xFFFF != PARAMETRISATION {
            return Err(TableError::Layout(format!(
                "parametrisation {parametrisation} (layout {}), expected layout {PARAMETRISATION}",
                parametrisation & 0xFFFF
            )));
        }
        let clamp = f32::from_le_bytes(bytes[24..28].try_into().expect("4 bytes"));
        let brdf = TableBrdf::from_id((parametrisation >> 16) as u16, clamp)
            .map_err(|e| TableError::Layout(format!("parametrisation {parametrisation}: {e}")))?;
        let found = f32::from_le_bytes(bytes[28..32].try_into().expect("4 bytes"));
        let expected = COS_THETA_MIN as f32;
        if found != expected {
            return Err(TableError::Layout(format!("last-row cos theta {found}, expected {expected}")));
        }
        let provenance_len = read_u32(bytes, 32) as usize;
        let expected = HEADER_LEN + provenance_len + size * size * CHANNELS * 4;
        if bytes.len() < expected {
            return Err(TableError::Truncated { expected, found: bytes.len() });
        }
        if bytes.len() > expected {
            return Err(TableError::TrailingBytes(bytes.len() - expected));
        }
        let crc = read_u32(bytes, 36);
        let found = crc32fast::hash(&bytes[HEADER_LEN..]);
        if crc != found {
            return Err(TableError::Checksum { expected: crc, found });
        }
        let provenance_end = HEADER_LEN + provenance_len;
        let provenance =
            std::str::from_utf8(&bytes[HEADER_LEN..provenance_end]).map_err(|_| TableError::Provenance)?.to_owned();
        let cells: Vec<[f32; CHANNELS]> = bytes[provenance_end..]
            .chunks_exact(CHANNELS * 4)
            .map(|chunk| {
                std::array::from_fn(|k| f32::from_le_bytes(chunk[4 * k..4 * k + 4].try_into().expect("4 bytes")))
            })
            .collect();
        check_finite(&cells)?;
        check_plausible(&cells)?;
        Ok(Self { size, cells, provenance, brdf })
    }

    /// Reads a `.pltc` file.
    pub fn read(path: &Path) -> Result<Self, TableError> {
        let bytes =
            std::fs::read(path).map_err(|source| TableError::Io { path: path.display().to_string(), source })?;
        Self::from_bytes(&bytes)
    }

    /// Writes a `.pltc` file.
    pub fn write(&self, path: &Path) -> Result<(), TableError> {
        std::fs::write(path, self.to_bytes())
            .map_err(|source| TableError::Io { path: path.display().to_string(), source })
    }
}
