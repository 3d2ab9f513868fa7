//! Lanes of 3-vectors and lane masks: the structure-of-arrays unit of the SIMD kernel.

/// The kernel's lane types: four lanes where the target has 128-bit vectors only (baseline
/// x86-64), eight with AVX. Eight lanes on SSE2 are two registers per value, and the kernel's
/// working set (frame, `M^-1`, vertex pairs) then overflows the 16 registers: with eight
/// lanes a sixth of the instructions were spills to the stack (callgrind).
#[cfg(target_feature = "avx")]
mod width {
    pub use wide::{f32x8 as Lanes, i32x8 as IntLanes, u32x8 as UintLanes};
    /// Lanes per kernel step.
    pub const LANES: usize = 8;
    /// Lane-wise `i as f32`.
    #[inline(always)]
    #[must_use]
    pub fn to_float(i: IntLanes) -> Lanes {
        Lanes::from_i32x8(i)
    }
}
#[cfg(not(target_feature = "avx"))]
mod width {
    pub use wide::{f32x4 as Lanes, i32x4 as IntLanes, u32x4 as UintLanes};
    /// Lanes per kernel step.
    pub const LANES: usize = 4;
    /// Lane-wise `i as f32`.
    #[inline(always)]
    #[must_use]
    pub fn to_float(i: IntLanes) -> Lanes {
        Lanes::from_i32x4(i)
    }
}
pub use width::{IntLanes, LANES, Lanes, UintLanes, to_float};

/// A lane mask with every bit set (true in all lanes).
pub const ALL: Lanes = Lanes::from_bits(UintLanes::new([u32::MAX; LANES]));

/// A lane mask with no bit set.
pub const NONE: Lanes = Lanes::ZERO;

/// The lanes where `mask` is false.
#[inline(always)]
#[must_use]
pub fn not(mask: Lanes) -> Lanes {
    mask ^ ALL
}

/// One 3-vector per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3 {
    /// x of each lane.
    pub x: Lanes,
    /// y of each lane.
    pub y: Lanes,
    /// z of each lane.
    pub z: Lanes,
}

impl V3 {
    /// The same vector in every lane.
    #[inline(always)]
    #[must_use]
    pub fn splat(v: [f32; 3]) -> Self {
        Self { x: Lanes::splat(v[0]), y: Lanes::splat(v[1]), z: Lanes::splat(v[2]) }
    }

    /// Lane-wise `self - other`.
    #[inline(always)]
    #[must_use]
    pub fn minus(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }

    /// Lane-wise dot product.
    #[inline(always)]
    #[must_use]
    pub fn dot(self, o: Self) -> Lanes {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise cross product.
    #[inline(always)]
    #[must_use]
    pub fn cross(self, o: Self) -> Self {
        Self { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }

    /// Lane-wise `self * s`.
    #[inline(always)]
    #[must_use]
    pub fn scale(self, s: Lanes) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// `self` where `mask` is set, `other` elsewhere.
    #[inline(always)]
    #[must_use]
    pub fn select(mask: Lanes, a: Self, b: Self) -> Self {
        Self { x: mask.select(a.x, b.x), y: mask.select(a.y, b.y), z: mask.select(a.z, b.z) }
    }

    /// Unit length; the zero vector stays zero (its squared length is floored at the smallest
    /// normal f32, so `0 * 1/sqrt(tiny)` is 0, not NaN).
    #[inline(always)]
    #[must_use]
    pub fn normalize_or_zero(self) -> Self {
        let len2 = self.dot(self).max(Lanes::splat(f32::MIN_POSITIVE));
        self.scale(Lanes::ONE / len2.sqrt())
    }
}
