//! LTC tables: the contract, the shader-exact lookup, and the file format.
//!
//! A table of `size x size` cells covers perceptual roughness `u` (columns, fastest) and
//! `v = sqrt(1 - cos theta_V)` (rows), cell `(a, t)` sampled at `roughness = a / (size - 1)`,
//! `v = t / (size - 1)`; entry index `a + t * size`, the layout engines read for the 2016
//! tables. Each cell stores, in the frame `(T1, T2, N)` with `T1 = normalize(V - N (N.V))`:
//! - `m_inv = (x, y, z, w)`: `M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]]` (rows), scaled so that
//!   its middle element is 1 (the LTC is invariant to the scale of `M`);
//! - `norm`: the directional albedo of the lobe with F = 1, `∫ f cos dL`;
//! - `fresnel`: `∫ f cos (1 - V.H)^5 dL`, so that with Schlick's F,
//!   `specular = LTC integral * (f0 norm + (1 - f0) fresnel)`.

pub mod export;
mod format;

pub use crate::brdf::TableBrdf;
pub use format::{MAGIC, TableError, VERSION};

use glam::DMat3;
use std::sync::OnceLock;

/// Channels stored per cell: `m_inv.x, m_inv.y, m_inv.z, m_inv.w, norm, fresnel`.
pub const CHANNELS: usize = 6;

/// Default table size (the engines' layout).
pub const DEFAULT_SIZE: usize = 64;

/// Allowed table sizes.
pub const SIZE_RANGE: std::ops::RangeInclusive<usize> = 8..=256;

/// One cell (or one filtered lookup) of a table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableEntry {
    /// `(x, y, z, w)` of `M^-1 = [[x, 0, z], [0, 1, 0], [y, 0, w]]`.
    pub m_inv: [f32; 4],
    /// Directional albedo with F = 1.
    pub norm: f32,
    /// Schlick-weighted albedo `∫ f cos (1 - V.H)^5`.
    pub fresnel: f32,
}

impl TableEntry {
    /// `M^-1` as a matrix in the frame `(T1, T2, N)`.
    #[must_use]
    pub fn m_inv_matrix(&self) -> DMat3 {
        let [x, y, z, w] = self.m_inv.map(f64::from);
        DMat3::from_cols_array(&[x, 0.0, y, 0.0, 1.0, 0.0, z, 0.0, w])
    }

    /// `f0 norm + (1 - f0) fresnel`: the lobe's albedo with Schlick Fresnel.
    #[must_use]
    pub fn albedo(&self, f0: f64) -> f64 {
        f0 * f64::from(self.norm) + (1.0 - f0) * f64::from(self.fresnel)
    }

    fn to_channels(self) -> [f32; CHANNELS] {
        let [x, y, z, w] = self.m_inv;
        [x, y, z, w, self.norm, self.fresnel]
    }

    fn from_channels(c: [f32; CHANNELS]) -> Self {
        Self { m_inv: [c[0], c[1], c[2], c[3]], norm: c[4], fresnel: c[5] }
    }
}

/// A square LTC table with its provenance.
#[derive(Clone, Debug, PartialEq)]
pub struct LtcTable {
    size: usize,
    cells: Vec<[f32; CHANNELS]>,
    provenance: String,
    brdf: TableBrdf,
}

/// The roughness and `cos theta_V` a cell was fitted at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellCoords {
    /// Perceptual roughness `a / (size - 1)`.
    pub roughness: f64,
    /// `cos theta_V = 1 - (t / (size - 1))^2`, raised to [`COS_THETA_MIN`].
    pub cos_theta: f64,
}

/// The last row is fitted at this `cos theta_V` rather than at exactly grazing incidence,
/// where the lobe `D G2 / (4 V.z)` is a 0/0 limit.
pub const COS_THETA_MIN: f64 = 1e-3;

/// Sampling position of cell `(a, t)` in a table of `size` cells per side.
#[must_use]
pub fn cell_coords(size: usize, a: usize, t: usize) -> CellCoords {
    let last = (size - 1) as f64;
    let v = t as f64 / last;
    CellCoords { roughness: a as f64 / last, cos_theta: (1.0 - v * v).max(COS_THETA_MIN) }
}

impl LtcTable {
    /// A table from its cells (`a + t * size` order). Fails on a bad size, a wrong cell count
    /// or a non-finite value.
    pub fn new(size: usize, cells: Vec<TableEntry>, provenance: String) -> Result<Self, TableError> {
        if !SIZE_RANGE.contains(&size) {
            return Err(TableError::Size(size as u64));
        }
        if cells.len() != size * size {
            return Err(TableError::CellCount { expected: size * size, found: cells.len() });
        }
        let cells: Vec<_> = cells.into_iter().map(TableEntry::to_channels).collect();
        format::check_finite(&cells)?;
        Ok(Self { size, cells, provenance, brdf: TableBrdf::default() })
    }

    /// The table marked as fitted to `brdf` (a new table is GGX's).
    #[must_use]
    pub fn with_brdf(self, brdf: TableBrdf) -> Self {
        Self { brdf, ..self }
    }

    /// The BRDF the table was fitted to, as its file records it (files written before other
    /// BRDFs existed are GGX's).
    #[must_use]
    pub fn brdf(&self) -> TableBrdf {
        self.brdf
    }

    /// The GGX table that ships with polylight (64x64, fitted by `polylight fit`; see
    /// `tables/ggx_64.provenance.txt` for the exact command).
    pub fn ggx() -> &'static Self {
        static TABLE: OnceLock<LtcTable> = OnceLock::new();
        TABLE.get_or_init(|| {
            Self::from_bytes(include_bytes!("../tables/ggx_64.pltc"))
                .expect("the shipped table is checked by the test suite")
        })
    }

    /// Cells per side.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }

    /// How the table was made.
    #[must_use]
    pub fn provenance(&self) -> &str {
        &self.provenance
    }

    /// Cell `(a, t)`: roughness index `a`, view index `t`.
    #[must_use]
    pub fn cell(&self, a: usize, t: usize) -> TableEntry {
        TableEntry::from_channels(self.cells[a + t * self.size])
    }

    /// Every cell in `a + t * size` order.
    pub fn cells(&self) -> impl Iterator<Item = TableEntry> + '_ {
        self.cells.iter().map(|c| TableEntry::from_channels(*c))
    }

    /// Bilinear lookup exactly as a shader does it with a clamp-to-edge linear sampler:
    /// `uv = (roughness, sqrt(1 - cos theta)) * (size - 1) / size + 0.5 / size`, texel centres at
    /// `(i + 0.5) / size`, all in f32. (Hardware may quantise the weights to 8 bits; this uses
    /// exact f32 weights.) Inputs are clamped to [0, 1]; NaN is treated as 0.
    #[must_use]
    pub fn lookup(&self, roughness: f32, cos_theta: f32) -> TableEntry {
        let n = self.size as f32;
        let scale = (n - 1.0) / n;
        let bias = 0.5 / n;
        let clamp01 = |x: f32| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        let u = clamp01(roughness) * scale + bias;
        let v = clamp01(1.0 - clamp01(cos_theta)).sqrt() * scale + bias;
        let (x0, x1, fx) = self.texel_span(u * n - 0.5);
        let (y0, y1, fy) = self.texel_span(v * n - 0.5);
        let at = |x: usize, y: usize| self.cells[x + y * self.size];
        let (c00, c10, c01, c11) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        let mut out = [0.0f32; CHANNELS];
        for (k, o) in out.iter_mut().enumerate() {
            let top = c00[k] + (c10[k] - c00[k]) * fx;
            let bottom = c01[k] + (c11[k] - c01[k]) * fx;
            *o = top + (bottom - top) * fy;
        }
        TableEntry::from_channels(out)
    }

    /// The table resampled at the cells of a `size x size` table ([`cell_coords`]) by
    /// [`Self::lookup`]: the same lobes between the cells at another resolution, the same BRDF.
    /// Fails on a size out of range.
    pub fn resampled(&self, size: usize) -> Result<Self, TableError> {
        if !SIZE_RANGE.contains(&size) {
            return Err(TableError::Size(size as u64));
        }
        let cells = (0..size * size)
            .map(|i| {
                let c = cell_coords(size, i % size, i / size);
                self.lookup(c.roughness as f32, c.cos_theta as f32)
            })
            .collect();
        let provenance = format!("{} resampled at {size}x{size}", self.provenance);
        Ok(Self::new(size, cells, provenance)?.with_brdf(self.brdf))
    }

    fn texel_span(&self, x: f32) -> (usize, usize, f32) {
        let last = self.size - 1;
        let fl = x.floor();
        let frac = x - fl;
        let i0 = (fl.max(0.0) as usize).min(last);
        let i1 = ((fl + 1.0).max(0.0) as usize).min(last);
        (i0, i1, frac)
    }
}
