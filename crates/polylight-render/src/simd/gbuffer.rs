//! The G-buffer: what primary visibility leaves for shading, as structure of arrays.

use crate::intersect::Hit;
use glam::DVec3;

/// The material index of a pixel that sees nothing.
pub const MISS: u32 = u32::MAX;

/// Hit points in structure-of-arrays form, padded with misses to a multiple of 8 lanes.
/// Positions are relative to the eye (so the view direction is `-position`), in f32.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GBuffer {
    /// Position x, y, z relative to the eye.
    pub position: [Vec<f32>; 3],
    /// Unit shading normal x, y, z.
    pub normal: [Vec<f32>; 3],
    /// Index into the scene's materials, or [`MISS`].
    pub material: Vec<u32>,
    len: usize,
}

impl GBuffer {
    /// An empty buffer with room for `capacity` pixels.
    #[must_use]
    pub fn with_capacity(capacity: usize) -> Self {
        let capacity = capacity.next_multiple_of(8);
        let v = || Vec::with_capacity(capacity);
        Self { position: [v(), v(), v()], normal: [v(), v(), v()], material: Vec::with_capacity(capacity), len: 0 }
    }

    /// Removes every pixel (keeps the allocation).
    pub fn clear(&mut self) {
        self.position.iter_mut().chain(&mut self.normal).for_each(Vec::clear);
        self.material.clear();
        self.len = 0;
    }

    /// Holds `len` pixels, padded with misses to a multiple of 8 lanes: [`Self::set`] must then
    /// write each of the `len` (which keep whatever they held before until then: a buffer reused
    /// for rows of one width is not refilled).
    pub fn reset(&mut self, len: usize) {
        let padded = len.next_multiple_of(8);
        self.position.iter_mut().chain(&mut self.normal).for_each(|v| v.resize(padded, 0.0));
        self.material.resize(padded, MISS);
        self.len = len;
        for i in len..padded {
            self.set(i, None, DVec3::ZERO);
        }
    }

    /// Writes pixel `i` (below the length given to [`Self::reset`]): a hit seen from `eye`, or a
    /// miss.
    #[inline(always)]
    pub fn set(&mut self, i: usize, hit: Option<&Hit>, eye: DVec3) {
        let Some(hit) = hit else {
            let [px, py, pz] = &mut self.position;
            (px[i], py[i], pz[i]) = (0.0, 0.0, 0.0);
            let [nx, ny, nz] = &mut self.normal;
            (nx[i], ny[i], nz[i]) = (0.0, 0.0, 1.0);
            self.material[i] = MISS;
            return;
        };
        let p = hit.position - eye;
        let [px, py, pz] = &mut self.position;
        (px[i], py[i], pz[i]) = (p.x as f32, p.y as f32, p.z as f32);
        let [nx, ny, nz] = &mut self.normal;
        (nx[i], ny[i], nz[i]) = (hit.normal.x as f32, hit.normal.y as f32, hit.normal.z as f32);
        self.material[i] = hit.material as u32;
    }

    /// Pixels held (without the padding).
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the buffer holds no pixel.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
