//! [`F8`]: eight f32 lanes in an AVX register, for [`super::shade_gbuffer_avx2`] only.
//!
//! `wide::f32x8` picks its implementation when the crate is compiled (two SSE halves in a
//! baseline x86-64 build, even inside a `#[target_feature(enable = "avx2")]` function), and
//! plain `[f32; 8]` loops came out of LLVM half scalar, half spilled (callgrind: more
//! instructions than four SSE lanes). So `F8` wraps `__m256` and calls the AVX intrinsics.
//!
//! Soundness: the intrinsics need a CPU with AVX. `F8` is private to the dispatch module and
//! only ever built inside `shade_gbuffer_avx2`, which runs only after
//! `is_x86_feature_detected!("avx2")` (AVX2 implies AVX); every `unsafe` block below relies on
//! that and on nothing else (no pointer is read or written beyond the checked slices).
//!
//! Every operation gives the bits of `wide::f32x4`'s SSE2 one in each lane (tested): IEEE
//! arithmetic, `max`/`min` resolving NaN as `wide` does, selects as bitwise blends.

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::{
    __m256, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ, _CMP_UNORD_Q, _mm256_add_ps, _mm256_and_ps,
    _mm256_andnot_ps, _mm256_cmp_ps, _mm256_cvtepi32_ps, _mm256_cvttps_epi32, _mm256_div_ps, _mm256_loadu_ps,
    _mm256_max_ps, _mm256_min_ps, _mm256_movemask_ps, _mm256_mul_ps, _mm256_or_ps, _mm256_set1_ps, _mm256_sqrt_ps,
    _mm256_storeu_ps, _mm256_sub_ps, _mm256_xor_ps,
};

use crate::simd::lanes::{Lane, MAX_LANES};
use std::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Neg, Sub};

/// Eight f32 lanes in one AVX register (see the [module docs](self)).
#[derive(Clone, Copy, Debug)]
pub(super) struct F8(__m256);

impl Default for F8 {
    #[inline(always)]
    fn default() -> Self {
        Self::ZERO
    }
}

/// `F8(op(a, b))` for an AVX intrinsic `op`.
macro_rules! binary {
    ($trait:ident, $method:ident, $op:ident) => {
        impl $trait for F8 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                // SAFETY: AVX is present wherever an `F8` exists (module docs).
                Self(unsafe { $op(self.0, o.0) })
            }
        }
    };
}
binary!(Add, add, _mm256_add_ps);
binary!(Sub, sub, _mm256_sub_ps);
binary!(Mul, mul, _mm256_mul_ps);
binary!(Div, div, _mm256_div_ps);
binary!(BitAnd, bitand, _mm256_and_ps);
binary!(BitOr, bitor, _mm256_or_ps);
binary!(BitXor, bitxor, _mm256_xor_ps);

impl AddAssign for F8 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl BitAndAssign for F8 {
    #[inline(always)]
    fn bitand_assign(&mut self, o: Self) {
        *self = *self & o;
    }
}

impl BitOrAssign for F8 {
    #[inline(always)]
    fn bitor_assign(&mut self, o: Self) {
        *self = *self | o;
    }
}

impl Neg for F8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self ^ Self::splat(-0.0)
    }
}

impl F8 {
    /// The lanes as an array.
    #[inline(always)]
    fn array(self) -> [f32; 8] {
        let mut out = [0.0; 8];
        // SAFETY: AVX is present (module docs); `out` has room for the eight lanes.
        unsafe { _mm256_storeu_ps(out.as_mut_ptr(), self.0) };
        out
    }

    /// The lanes of `a`.
    #[inline(always)]
    fn from_array(a: [f32; 8]) -> Self {
        // SAFETY: AVX is present (module docs); `a` holds the eight lanes read.
        Self(unsafe { _mm256_loadu_ps(a.as_ptr()) })
    }
}

/// A constant of eight equal lanes (a compile-time bit pattern: `__m256` has no const
/// constructor, but its bits are those of `[f32; 8]`).
const fn constant(v: f32) -> F8 {
    // SAFETY: `__m256` and `[f32; 8]` are both 32 plain bytes, every bit pattern valid.
    F8(unsafe { std::mem::transmute::<[f32; 8], __m256>([v; 8]) })
}

impl Lane for F8 {
    const N: usize = 8;
    const ZERO: Self = constant(0.0);
    const ONE: Self = constant(1.0);
    const ALL: Self = constant(f32::from_bits(u32::MAX));
    #[inline(always)]
    fn splat(v: f32) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_set1_ps(v) })
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        let values = &values[..8];
        // SAFETY: AVX is present (module docs); the slice was just checked to hold eight.
        Self(unsafe { _mm256_loadu_ps(values.as_ptr()) })
    }
    #[inline(always)]
    fn to_lanes(self) -> [f32; MAX_LANES] {
        self.array()
    }
    #[inline(always)]
    fn mask_from(f: impl Fn(usize) -> bool) -> Self {
        let mut lanes = [0.0; 8];
        for (l, v) in lanes.iter_mut().enumerate() {
            *v = if f(l) { f32::from_bits(u32::MAX) } else { 0.0 };
        }
        Self::from_array(lanes)
    }
    #[inline(always)]
    fn simd_gt(self, o: Self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn simd_ge(self, o: Self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn simd_ne(self, o: Self) -> Self {
        // SSE's `cmpneqps` is the unordered not-equal: true where either is NaN.
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cmp_ps::<_CMP_NEQ_UQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn select(self, if_true: Self, if_false: Self) -> Self {
        // Bitwise, as `wide` blends on SSE2 (`blendv` would read the sign bits only).
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_or_ps(_mm256_and_ps(self.0, if_true.0), _mm256_andnot_ps(self.0, if_false.0)) })
    }
    #[inline(always)]
    fn to_bitmask(self) -> u32 {
        // SAFETY: AVX is present (module docs).
        unsafe { _mm256_movemask_ps(self.0) as u32 }
    }
    #[inline(always)]
    fn is_nan(self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cmp_ps::<_CMP_UNORD_Q>(self.0, self.0) })
    }
    #[inline(always)]
    fn is_finite(self) -> Self {
        // |x| < inf: false for infinities and (ordered compare) NaN.
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.abs().0, Self::splat(f32::INFINITY).0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `maxps` returns its second operand when either is NaN; `wide` keeps `self` where `o`
        // is NaN.
        // SAFETY: AVX is present (module docs).
        o.is_nan().select(self, Self(unsafe { _mm256_max_ps(self.0, o.0) }))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: AVX is present (module docs).
        o.is_nan().select(self, Self(unsafe { _mm256_min_ps(self.0, o.0) }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self & constant(f32::from_bits(0x7fff_ffff))
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        let sign_bit = constant(-0.0);
        (sign_bit & sign) | (self & constant(f32::from_bits(0x7fff_ffff)))
    }
    #[inline(always)]
    fn trunc(self) -> Self {
        // SAFETY: AVX is present (module docs).
        Self(unsafe { _mm256_cvtepi32_ps(_mm256_cvttps_epi32(self.0)) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operation of `F8` against `wide::f32x4` on the same lanes, bit for bit, over values
    /// that include NaN, infinities, signed zeros and subnormals (on CPUs with AVX2).
    #[test]
    fn f8_matches_f32x4_bit_for_bit() {
        if !super::super::KernelPath::Avx2.available() {
            return;
        }
        // SAFETY (of what follows): AVX2 was just detected, so `F8` may exist.
        let specials = [0.0, -0.0, 1.0, -1.5, f32::NAN, f32::INFINITY, -f32::INFINITY, 1e-40, 3.7e9, -2.2e-3];
        let values: Vec<f32> = (0..64).map(|i| specials[i % specials.len()] * (1.0 + i as f32 / 7.0)).collect();
        type W = wide::f32x4;
        let same = |a: F8, lo: W, hi: W, what: &str| {
            let (a, l, h) = (a.array(), Lane::to_lanes(lo), Lane::to_lanes(hi));
            for k in 0..8 {
                let w = if k < 4 { l[k] } else { h[k - 4] };
                assert_eq!(a[k].to_bits(), w.to_bits(), "{what} lane {k}: {} vs {w}", a[k]);
            }
        };
        for start in 0..values.len() - 16 {
            let (a, b) = (&values[start..start + 8], &values[start + 8..start + 16]);
            let (fa, fb) = (F8::load(a), F8::load(b));
            let (la, ha, lb, hb) = (W::load(a), W::load(&a[4..]), W::load(b), W::load(&b[4..]));
            same(fa + fb, la + lb, ha + hb, "add");
            same(fa - fb, la - lb, ha - hb, "sub");
            same(fa * fb, la * lb, ha * hb, "mul");
            same(fa / fb, la / lb, ha / hb, "div");
            same(-fa, -la, -ha, "neg");
            same(Lane::max(fa, fb), Lane::max(la, lb), Lane::max(ha, hb), "max");
            same(Lane::min(fa, fb), Lane::min(la, lb), Lane::min(ha, hb), "min");
            same(Lane::sqrt(fa), Lane::sqrt(la), Lane::sqrt(ha), "sqrt");
            same(Lane::abs(fa), Lane::abs(la), Lane::abs(ha), "abs");
            same(Lane::copysign(fa, fb), Lane::copysign(la, lb), Lane::copysign(ha, hb), "copysign");
            same(Lane::simd_gt(fa, fb), Lane::simd_gt(la, lb), Lane::simd_gt(ha, hb), "gt");
            same(Lane::simd_ge(fa, fb), Lane::simd_ge(la, lb), Lane::simd_ge(ha, hb), "ge");
            same(Lane::simd_ne(fa, fb), Lane::simd_ne(la, lb), Lane::simd_ne(ha, hb), "ne");
            same(Lane::is_nan(fa), Lane::is_nan(la), Lane::is_nan(ha), "is_nan");
            same(Lane::is_finite(fa), Lane::is_finite(la), Lane::is_finite(ha), "is_finite");
            let (mask, lm, hm) = (Lane::simd_gt(fa, fb), Lane::simd_gt(la, lb), Lane::simd_gt(ha, hb));
            same(mask.select(fa, fb), lm.select(la, lb), hm.select(ha, hb), "select");
            assert_eq!(mask.to_bitmask(), Lane::to_bitmask(lm) | Lane::to_bitmask(hm) << 4);
            // Truncation is only used on finite lanes in range (the table's row coordinate).
            let range = |x: F8| Lane::min(Lane::max(x, F8::splat(-1e6)), F8::splat(1e6));
            let range4 = |x: W| Lane::min(Lane::max(x, W::splat(-1e6)), W::splat(1e6));
            same(Lane::trunc(range(fa)), Lane::trunc(range4(la)), Lane::trunc(range4(ha)), "trunc");
        }
    }
}
