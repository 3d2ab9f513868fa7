//! [`TonemapTable`]: the PNG pipeline of [`crate::image_out`] (exposure, ACES, sRGB OETF,
//! 8-bit rounding) for one exposure, from a table instead of a division and a `powf` per
//! channel; the same bytes as the formula ([`tonemap_byte_exact`]).
//!
//! The pipeline is non-decreasing in the linear input `x`, so a byte is fixed by where `x` lies
//! among the 255 thresholds `first[k]`, the smallest f32 whose byte is at least `k` (found by
//! bisection on the formula itself). Positive finite f32 values order like their bit patterns;
//! the top bits (`bits >> SHIFT`, buckets 2^-8 wide relative to the value) index the byte at
//! each bucket's start, and comparing with the next thresholds finishes the lookup (almost
//! always none or one). Zero is the first bucket's start (a miss, the commonest value of all,
//! costs a lookup, not the formula); negative, infinite and NaN inputs take the formula.

use crate::image_out::{aces_fitted, srgb_oetf};

/// Bucket index = `bits >> SHIFT`: 8 mantissa bits, so a bucket spans 0.4 % of its value,
/// less than the closest two thresholds (1.4 % apart at 0 EV), and one comparison usually
/// finishes the lookup.
const SHIFT: u32 = 15;
/// The bit pattern of `f32::INFINITY`: every positive finite f32 is below it.
const INFINITY_BITS: u32 = 0x7f80_0000;

/// The PNG bytes of linear values at one exposure.
#[derive(Clone, Debug)]
pub struct TonemapTable {
    exposure_ev: f64,
    exposure: f64,
    /// `first[k]`: the bits of the smallest positive f32 whose byte is at least `k`
    /// (`u32::MAX` where none is, and for the guard `k = 256`); `first[0] = 0`.
    first: [u32; 257],
    /// The byte at the start of each bucket of positive finite values.
    bucket_code: Vec<u8>,
}

/// `round(255 srgb_oetf(aces_fitted(x 2^exposure_ev)))` by the formula, with `exposure` the
/// linear factor `2^exposure_ev`: the bytes the table reproduces.
#[must_use]
pub fn tonemap_byte_exact(x: f32, exposure: f64) -> u8 {
    (srgb_oetf(aces_fitted(f64::from(x) * exposure)) * 255.0).round() as u8
}

impl TonemapTable {
    /// The table for exposure `2^exposure_ev` (about a millisecond to build).
    #[must_use]
    pub fn new(exposure_ev: f64) -> Self {
        let exposure = 2f64.powf(exposure_ev);
        let byte = |bits: u32| tonemap_byte_exact(f32::from_bits(bits), exposure);
        let mut first = [u32::MAX; 257];
        first[0] = 0;
        for k in 1..=255u8 {
            first[usize::from(k)] = first_with_byte(k, &byte);
        }
        let bucket_code = (0..INFINITY_BITS >> SHIFT).map(|b| byte(b << SHIFT)).collect();
        Self { exposure_ev, exposure, first, bucket_code }
    }

    /// The exposure (EV) the table is for.
    #[must_use]
    pub fn exposure_ev(&self) -> f64 {
        self.exposure_ev
    }

    /// The byte of linear value `x`: [`tonemap_byte_exact`] at this exposure.
    #[inline]
    #[must_use]
    pub fn byte(&self, x: f32) -> u8 {
        let bits = x.to_bits();
        // Negative values carry the sign bit, so they fail this test along with NaN and
        // infinity. +0 passes: bucket 0 starts at it and holds its byte.
        if bits >= INFINITY_BITS {
            return tonemap_byte_exact(x, self.exposure);
        }
        let mut code = usize::from(self.bucket_code[(bits >> SHIFT) as usize]);
        // One step without a branch (the common case), then any further ones.
        code += usize::from(bits >= self.first[code + 1]);
        while bits >= self.first[code + 1] {
            code += 1;
        }
        code as u8
    }

    /// The RGB bytes of a linear RGB pixel.
    #[inline]
    #[must_use]
    pub fn pixel(&self, rgb: [f32; 3]) -> [u8; 3] {
        [self.byte(rgb[0]), self.byte(rgb[1]), self.byte(rgb[2])]
    }
}

/// The bits of the smallest positive finite f32 whose `byte` is at least `k` (k >= 1), or
/// `u32::MAX` where none is: bisection over the bit patterns, which order like the values.
fn first_with_byte(k: u8, byte: &impl Fn(u32) -> u8) -> u32 {
    let (mut below, mut at_or_above) = (0, INFINITY_BITS - 1);
    if byte(at_or_above) < k {
        return u32::MAX;
    }
    while at_or_above - below > 1 {
        let mid = below + (at_or_above - below) / 2;
        if byte(mid) >= k {
            at_or_above = mid;
        } else {
            below = mid;
        }
    }
    at_or_above
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXPOSURES: [f64; 5] = [-6.0, -1.5, 0.0, 0.7, 5.0];

    #[test]
    fn the_table_gives_the_formulas_bytes() {
        for ev in EXPOSURES {
            let table = TonemapTable::new(ev);
            let exposure = 2f64.powf(ev);
            let check = |bits: u32| {
                let x = f32::from_bits(bits);
                assert_eq!(table.byte(x), tonemap_byte_exact(x, exposure), "x = {x:e} at {ev} EV");
            };
            // Each threshold and its neighbours, to the last bit.
            for &t in table.first[1..256].iter().filter(|&&t| t != u32::MAX) {
                (t - 3..=t + 3).for_each(check);
            }
            // Zero, every bucket's start and end, and a sweep of all positive finite values.
            check(0);
            for b in 1..INFINITY_BITS >> SHIFT {
                check(b << SHIFT);
                check((b << SHIFT) - 1);
            }
            (1..INFINITY_BITS).step_by(7919).for_each(check);
        }
    }

    #[test]
    fn special_values_give_the_formulas_bytes() {
        let table = TonemapTable::new(0.0);
        for x in [0.0, -0.0, -1.0, f32::MIN, f32::NAN, -f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(table.byte(x), tonemap_byte_exact(x, 1.0), "{x}");
        }
        assert_eq!(table.pixel([f32::NAN, f32::INFINITY, 0.0]), [0, 255, 0]);
        assert_eq!(table.byte(1e30), 255);
    }

    #[test]
    fn every_byte_is_reached_at_usual_exposures() {
        for ev in EXPOSURES {
            let table = TonemapTable::new(ev);
            let first = &table.first[..256];
            assert!(first.iter().all(|&t| t != u32::MAX), "{ev} EV");
            assert!(first.windows(2).all(|w| w[0] < w[1]), "{ev} EV: thresholds not increasing");
        }
    }
}
