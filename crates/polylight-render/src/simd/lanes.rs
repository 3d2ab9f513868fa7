//! Lanes of 3-vectors and lane masks: the structure-of-arrays unit of the SIMD kernel, generic
//! over the lane type ([`Lane`]) so that one kernel source serves the portable build and the
//! AVX2 path chosen at run time ([`super::dispatch`]).

use std::fmt::Debug;
use std::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Neg, Sub};

/// The portable lanes: four SSE2 lanes, whatever the build's target features (wider lanes are
/// chosen at run time, [`super::dispatch`]). Eight lanes on SSE2 are two registers per value,
/// and the kernel's working set (frame, `M^-1`, vertex pairs) then overflows the 16 registers:
/// with eight lanes a sixth of the instructions were spills to the stack (callgrind).
pub use wide::f32x4 as Lanes;

/// Lanes per portable kernel step.
pub const LANES: usize = 4;

/// The most lanes any [`Lane`] type has (arrays of lane values are this long; the first
/// [`Lane::N`] are used).
pub const MAX_LANES: usize = 8;

/// `N` f32 lanes: the operations the kernel uses, each lane-wise and IEEE (no fused
/// multiply-add), so every lane type computes the same bits. Comparisons return masks (every
/// bit of a lane set where true), which `&`, `|`, `^` combine and [`Lane::select`] consumes.
pub trait Lane:
    Copy
    + Debug
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitXor<Output = Self>
    + AddAssign
    + BitAndAssign
    + BitOrAssign
{
    /// Lanes per value.
    const N: usize;
    /// 0 in every lane.
    const ZERO: Self;
    /// 1 in every lane.
    const ONE: Self;
    /// The mask true in every lane.
    const ALL: Self;
    /// `v` in every lane.
    fn splat(v: f32) -> Self;
    /// Lanes from the first [`Self::N`] values of `values`.
    fn load(values: &[f32]) -> Self;
    /// The lanes, in the first [`Self::N`] entries.
    fn to_lanes(self) -> [f32; MAX_LANES];
    /// The mask true where `f(lane)` is.
    fn mask_from(f: impl Fn(usize) -> bool) -> Self;
    /// `self > o`.
    fn simd_gt(self, o: Self) -> Self;
    /// `self >= o`.
    fn simd_ge(self, o: Self) -> Self;
    /// `self != o`.
    fn simd_ne(self, o: Self) -> Self;
    /// `if_true` where the mask `self` is set, `if_false` elsewhere (bitwise).
    fn select(self, if_true: Self, if_false: Self) -> Self;
    /// Bit `l` set where lane `l`'s sign bit is (for masks: where true).
    fn to_bitmask(self) -> u32;
    /// NaN lanes (a mask).
    fn is_nan(self) -> Self;
    /// Finite lanes (a mask).
    fn is_finite(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `self` where `o` is NaN, else `self > o ? self : o` (wide's SSE `max`).
    fn max(self, o: Self) -> Self;
    /// `self` where `o` is NaN, else `self < o ? self : o` (wide's SSE `min`).
    fn min(self, o: Self) -> Self;
    /// `|self|` (the sign bit cleared).
    fn abs(self) -> Self;
    /// `self`'s magnitude with `sign`'s sign bit.
    fn copysign(self, sign: Self) -> Self;
    /// Truncation toward zero (`x as i32 as f32`) of lanes within the `i32` range.
    fn trunc(self) -> Self;

    /// True in no lane.
    #[inline(always)]
    fn none(self) -> bool {
        self.to_bitmask() == 0
    }
    /// True in some lane.
    #[inline(always)]
    fn any(self) -> bool {
        self.to_bitmask() != 0
    }
    /// True in every lane.
    #[inline(always)]
    fn all(self) -> bool {
        self.to_bitmask() == (1 << Self::N) - 1
    }
}

impl Lane for wide::f32x4 {
    const N: usize = 4;
    const ZERO: Self = Self::ZERO;
    const ONE: Self = Self::ONE;
    const ALL: Self = Self::from_bits(wide::u32x4::new([u32::MAX; 4]));
    #[inline(always)]
    fn splat(v: f32) -> Self {
        Self::splat(v)
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        Self::new([values[0], values[1], values[2], values[3]])
    }
    #[inline(always)]
    fn to_lanes(self) -> [f32; MAX_LANES] {
        let a = self.to_array();
        [a[0], a[1], a[2], a[3], 0.0, 0.0, 0.0, 0.0]
    }
    #[inline(always)]
    fn mask_from(f: impl Fn(usize) -> bool) -> Self {
        Self::from_bits(wide::u32x4::new(std::array::from_fn(|l| if f(l) { u32::MAX } else { 0 })))
    }
    #[inline(always)]
    fn simd_gt(self, o: Self) -> Self {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn simd_ge(self, o: Self) -> Self {
        self.simd_ge(o)
    }
    #[inline(always)]
    fn simd_ne(self, o: Self) -> Self {
        self.simd_ne(o)
    }
    #[inline(always)]
    fn select(self, if_true: Self, if_false: Self) -> Self {
        self.select(if_true, if_false)
    }
    #[inline(always)]
    fn to_bitmask(self) -> u32 {
        self.to_bitmask()
    }
    #[inline(always)]
    fn is_nan(self) -> Self {
        self.is_nan()
    }
    #[inline(always)]
    fn is_finite(self) -> Self {
        self.is_finite()
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.sqrt()
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.max(o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.min(o)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.abs()
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.copysign(sign)
    }
    #[inline(always)]
    fn trunc(self) -> Self {
        Self::from_i32x4(self.trunc_int())
    }
}

/// One 3-vector per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3<L = Lanes> {
    /// x of each lane.
    pub x: L,
    /// y of each lane.
    pub y: L,
    /// z of each lane.
    pub z: L,
}

impl<L: Lane> V3<L> {
    /// The same vector in every lane.
    #[inline(always)]
    #[must_use]
    pub fn splat(v: [f32; 3]) -> Self {
        Self { x: L::splat(v[0]), y: L::splat(v[1]), z: L::splat(v[2]) }
    }

    /// Lane-wise `self + other`.
    #[inline(always)]
    #[must_use]
    pub fn plus(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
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
    pub fn dot(self, o: Self) -> L {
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
    pub fn scale(self, s: L) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// `self` where `mask` is set, `other` elsewhere.
    #[inline(always)]
    #[must_use]
    pub fn select(mask: L, a: Self, b: Self) -> Self {
        Self { x: mask.select(a.x, b.x), y: mask.select(a.y, b.y), z: mask.select(a.z, b.z) }
    }

    /// Unit length; the zero vector stays zero (its squared length is floored at the smallest
    /// normal f32, so `0 * 1/sqrt(tiny)` is 0, not NaN).
    #[inline(always)]
    #[must_use]
    pub fn normalize_or_zero(self) -> Self {
        let len2 = self.dot(self).max(L::splat(f32::MIN_POSITIVE));
        self.scale(L::ONE / len2.sqrt())
    }
}

/// The lanes where `mask` is false.
#[inline(always)]
#[must_use]
pub fn not<L: Lane>(mask: L) -> L {
    mask ^ L::ALL
}
