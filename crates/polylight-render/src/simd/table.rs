//! The LTC table per material, pre-filtered along roughness, and its lookup in eight lanes.
//!
//! [`LtcTable::lookup`] is bilinear over (roughness, `sqrt(1 - cos theta)`). A material has one
//! roughness, so its column weight is fixed: each material keeps the table's rows already
//! interpolated along roughness, computed with the very f32 operations of `lookup`, and a
//! lookup in a lane is one row pair and one lerp. The result equals `LtcTable::lookup` bit for
//! bit (tested).

use super::lanes::{LANES, Lane, Lanes, MAX_LANES};
use crate::Material;
use polylight::LtcTable;
use polylight::brdf::Ggx;
use wide::{f32x4, f32x8};

/// Floats per stored colour row: `f0.rgb, diffuse.rgb`, padded to eight for one load.
const ROW: usize = 8;

/// One stored table row: `m_inv.xyzw`, `norm, fresnel` (padded to four), and the differences
/// to the next row in the same layout (zero for the last row, where the sampler clamps), so a
/// lookup reads one row per lane and lerps it as `top + (bottom - top) fy` with `bottom - top`
/// already rounded exactly as the lookup would round it.
#[derive(Clone, Copy, Debug, Default)]
struct Row {
    value: [f32x4; 2],
    delta: [f32x4; 2],
}

/// The materials' tables and colours, ready for the kernel.
#[derive(Clone, Debug)]
pub struct MaterialTables {
    /// Rows per material (the table's size).
    size: usize,
    /// `rows[material * size + t]`: row `t` interpolated at the material's roughness.
    rows: Vec<Row>,
    /// Per material: `f0.rgb, diffuse.rgb`, padded.
    colors: Vec<[f32; ROW]>,
}

/// One lookup in lanes of `T` (eight for [`MaterialTables::lookup`], [`Lanes`] in the kernel).
#[derive(Clone, Copy, Debug)]
pub struct LaneEntry<T = f32x8> {
    /// `(x, y, z, w)` of `M^-1`.
    pub m_inv: [T; 4],
    /// Directional albedo with F = 1.
    pub norm: T,
    /// Schlick-weighted albedo.
    pub fresnel: T,
}

/// The shader sampler's texel span of coordinate `x` (in texels, centres at `i + 0.5`), as in
/// [`LtcTable::lookup`]: lower and upper texel clamped to the edge, and the weight of the upper.
fn texel_span(size: usize, x: f32) -> (usize, usize, f32) {
    let last = size - 1;
    let fl = x.floor();
    let frac = x - fl;
    ((fl.max(0.0) as usize).min(last), ((fl + 1.0).max(0.0) as usize).min(last), frac)
}

impl MaterialTables {
    /// Pre-filters `table` for every material: roughness as the scalar path looks it up,
    /// `sqrt(Ggx::new(alpha).alpha())` in f32.
    #[must_use]
    pub fn new(table: &LtcTable, materials: &[Material]) -> Self {
        let size = table.size();
        let n = size as f32;
        let (scale, bias) = ((n - 1.0) / n, 0.5 / n);
        let mut rows = Vec::with_capacity(materials.len() * size);
        let mut colors = Vec::with_capacity(materials.len());
        for material in materials {
            let roughness = Ggx::new(material.alpha()).alpha().sqrt() as f32;
            let clamped = if roughness.is_nan() { 0.0 } else { roughness.clamp(0.0, 1.0) };
            let u = clamped * scale + bias;
            let (x0, x1, fx) = texel_span(size, u * n - 0.5);
            let values: Vec<[f32; 6]> = (0..size)
                .map(|t| {
                    let (a, b) = (channels(&table.cell(x0, t)), channels(&table.cell(x1, t)));
                    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * fx)
                })
                .collect();
            for (t, top) in values.iter().enumerate() {
                let bottom = values[(t + 1).min(size - 1)];
                let delta: [f32; 6] = std::array::from_fn(|k| bottom[k] - top[k]);
                let split = |r: [f32; 6]| [f32x4::new([r[0], r[1], r[2], r[3]]), f32x4::new([r[4], r[5], 0.0, 0.0])];
                rows.push(Row { value: split(*top), delta: split(delta) });
            }
            let (f0, diffuse) = (material.f0().as_vec3(), material.diffuse_color().as_vec3());
            colors.push([f0.x, f0.y, f0.z, diffuse.x, diffuse.y, diffuse.z, 0.0, 0.0]);
        }
        Self { size, rows, colors }
    }

    /// Number of materials.
    #[must_use]
    pub fn len(&self) -> usize {
        self.colors.len()
    }

    /// True when there are no materials.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.colors.is_empty()
    }

    /// The table at `cos theta` in each of eight lanes for the lane's material (indices must be
    /// valid), as [`Self::lookup_lanes`] computes it.
    #[must_use]
    pub fn lookup(&self, material: [u32; 8], cos_theta: f32x8) -> LaneEntry {
        let cos = cos_theta.to_array();
        let mut out = [[0.0f32; 8]; 6];
        for start in (0..8).step_by(LANES) {
            let e = self.lookup_lanes(&material[start..start + LANES], Lanes::load(&cos[start..]));
            let channels = [e.m_inv[0], e.m_inv[1], e.m_inv[2], e.m_inv[3], e.norm, e.fresnel];
            for (row, lanes) in out.iter_mut().zip(channels) {
                row[start..start + LANES].copy_from_slice(&lanes.to_lanes()[..LANES]);
            }
        }
        let [x, y, z, w, norm, fresnel] = out.map(f32x8::new);
        LaneEntry { m_inv: [x, y, z, w], norm, fresnel }
    }

    /// The table at `cos theta` in each lane for the lane's material (`material` has a valid
    /// index per lane; lanes without a surface pass any valid index, e.g. 0). The row
    /// coordinate is `sqrt(1 - cos theta) (N-1)/N + 0.5/N` with inputs clamped to [0, 1] and
    /// NaN as 0, as in [`LtcTable::lookup`].
    #[inline(always)]
    #[must_use]
    pub fn lookup_lanes<L: Lane>(&self, material: &[u32], cos_theta: L) -> LaneEntry<L> {
        let n = self.size as f32;
        let (scale, bias) = ((n - 1.0) / n, 0.5 / n);
        let (zero, one) = (L::ZERO, L::ONE);
        let v = clamp01_nan0(one - clamp01_nan0(cos_theta)).sqrt() * L::splat(scale) + L::splat(bias);
        let y = v * L::splat(n) - L::splat(0.5);
        // y >= 0 (v >= 0.5/N): floor is truncation, which SSE2 has (its `floor` is per lane).
        let fl = y.trunc();
        let fy = y - fl;
        let last = L::splat((self.size - 1) as f32);
        // The lower texel; the upper is the next row, whose difference the row stores (the
        // clamp to the last row is stored as a zero difference). Clamped, so exact as an index.
        // Small whole numbers read from the bits of `i + 2^23` (the f32 whose unit is 1): a
        // float-to-integer cast per lane is a saturating conversion, 16 instructions a pixel.
        let i0 = (fl.max(zero).min(last) + L::splat(TWO_POW_23)).to_lanes();
        let mut rows = [0usize; MAX_LANES];
        for ((row, m), i) in rows.iter_mut().zip(material).zip(i0) {
            *row = *m as usize * self.size + (i.to_bits() - TWO_POW_23.to_bits()) as usize;
        }
        let first = rows[0];
        let mut shared = true;
        for row in &rows[1..L::N] {
            shared &= *row == first;
        }
        if shared {
            // Neighbouring pixels mostly share material and row: one row for every lane, the
            // same lerp per lane, so the same bits (callgrind: 2.5% fewer instructions for the
            // one-quad bench frame).
            let row = &self.rows[first];
            let (value, delta) = (row.value.map(f32x4::to_array), row.delta.map(f32x4::to_array));
            let mut c = [zero; 6];
            for (k, c) in c.iter_mut().enumerate() {
                *c = L::splat(value[k / 4][k % 4]) + L::splat(delta[k / 4][k % 4]) * fy;
            }
            return LaneEntry { m_inv: [c[0], c[1], c[2], c[3]], norm: c[4], fresnel: c[5] };
        }
        let fy = fy.to_lanes();
        // Per lane: its row lerped, `value + delta fy` per channel (the same f32 operations
        // as the shared row's), then gathered into lanes.
        let mut lerped = [[0.0f32; MAX_LANES]; 6];
        for (l, f) in fy.iter().enumerate().take(L::N) {
            let row = &self.rows[rows[l]];
            let (value, delta) = (row.value.map(f32x4::to_array), row.delta.map(f32x4::to_array));
            for (k, channel) in lerped.iter_mut().enumerate() {
                channel[l] = value[k / 4][k % 4] + delta[k / 4][k % 4] * f;
            }
        }
        let mut c = [zero; 6];
        for (c, lerped) in c.iter_mut().zip(&lerped) {
            *c = L::load(lerped);
        }
        LaneEntry { m_inv: [c[0], c[1], c[2], c[3]], norm: c[4], fresnel: c[5] }
    }

    /// `f0.rgb` and `diffuse.rgb` of each lane's material.
    #[inline(always)]
    #[must_use]
    pub fn colors<L: Lane>(&self, material: &[u32]) -> [L; 6] {
        let mut shared = true;
        for m in &material[1..L::N] {
            shared &= *m == material[0];
        }
        let mut out = [L::ZERO; 6];
        if shared {
            let c = self.colors[material[0] as usize];
            for (out, c) in out.iter_mut().zip(c) {
                *out = L::splat(c);
            }
            return out;
        }
        for (k, out) in out.iter_mut().enumerate() {
            let mut lanes = [0.0; MAX_LANES];
            for (lane, m) in lanes.iter_mut().zip(&material[..L::N]) {
                *lane = self.colors[*m as usize][k];
            }
            *out = L::load(&lanes);
        }
        out
    }
}

/// 2^23: adding it to a whole number below 2^23 leaves the number in the low mantissa bits.
const TWO_POW_23: f32 = 8_388_608.0;

/// `x` clamped to [0, 1]; max/min with the constant first map NaN to the constant, like
/// `clamp01` in [`LtcTable::lookup`]. (A function, not a closure: closures may be left out of
/// line, without the AVX2 path's target features.)
#[inline(always)]
fn clamp01<L: Lane>(x: L) -> L {
    L::ZERO.max(x).min(L::ONE)
}

/// [`clamp01`] with NaN as 0.
#[inline(always)]
fn clamp01_nan0<L: Lane>(x: L) -> L {
    x.is_nan().select(L::ZERO, clamp01(x))
}

fn channels(e: &polylight::TableEntry) -> [f32; 6] {
    let [x, y, z, w] = e.m_inv;
    [x, y, z, w, e.norm, e.fresnel]
}
