//! A fixed-capacity list of contour points (no heap allocation in the shading path).

use glam::DVec3;

/// Most points a clipped contour can hold. Clipping an n-gon by a plane yields at most
/// `n + crossings/2 <= 1.5 n` points: 24 for a 16-gon, then 36 after the second clip.
pub const CONTOUR_CAPACITY: usize = 40;

/// A closed polygonal contour of up to [`CONTOUR_CAPACITY`] points.
#[derive(Clone, Copy, Debug)]
pub struct Contour {
    points: [DVec3; CONTOUR_CAPACITY],
    len: usize,
}

impl Default for Contour {
    fn default() -> Self {
        Self::new()
    }
}

impl Contour {
    /// An empty contour.
    #[must_use]
    pub fn new() -> Self {
        Self { points: [DVec3::ZERO; CONTOUR_CAPACITY], len: 0 }
    }

    /// Appends a point; points past the capacity are dropped (cannot happen for inputs of at
    /// most 16 vertices clipped twice, see [`CONTOUR_CAPACITY`]).
    pub fn push(&mut self, p: DVec3) {
        debug_assert!(self.len < CONTOUR_CAPACITY, "contour capacity exceeded");
        if self.len < CONTOUR_CAPACITY {
            self.points[self.len] = p;
            self.len += 1;
        }
    }

    /// Removes every point.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the contour has no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The points.
    #[must_use]
    pub fn points(&self) -> &[DVec3] {
        &self.points[..self.len]
    }
}
