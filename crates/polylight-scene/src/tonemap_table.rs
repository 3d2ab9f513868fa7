//! [`TonemapTable`]: the PNG pipeline of [`crate::image_out`] (exposure, ACES, sRGB OETF,
//! 8-bit rounding) for one exposure, from a table instead of a division and a `powf` per
//! channel; the same bytes as the formula ([`tonemap_byte_exact`]).
//!
//! The pipeline is non-decreasing in the linear input `x`, so a byte is fixed by where `x` lies
//! among the 255 thresholds `first[k]`, the smallest f32 whose byte is at least `k` (found by
//! bisection on the formula itself). Positive finite f32 values order like their bit patterns;
//! the top bits (`bits >> SHIFT`, buckets 2^-8 wide relative to the value) index one word per
//! bucket: the byte at the bucket's start and where in the bucket the one threshold inside it
//! lies, if any, so a lookup is one load and one comparison. The thresholds are at least 1.38 %
//! apart and a bucket spans at most 0.4 %, so a bucket rarely holds two (only where the scaled
//! thresholds fall among subnormals, from about +124 EV on); those buckets are marked and
//! searched in `first`. Zero is the first bucket's start (a miss, the commonest value of all,
//! costs a lookup, not the formula); negative, infinite and NaN inputs take the formula.

use crate::tonemap::{aces_fitted, srgb_oetf};

/// Bucket index = `bits >> SHIFT`: 8 mantissa bits, so a bucket spans 0.4 % of its value,
/// less than the closest two thresholds (1.4 % apart at 0 EV), and one comparison usually
/// finishes the lookup.
const SHIFT: u32 = 15;
/// The bit pattern of `f32::INFINITY`: every positive finite f32 is below it.
const INFINITY_BITS: u32 = 0x7f80_0000;
/// The bits below the bucket index: a value's offset in its bucket.
const OFFSET_MASK: u32 = (1 << SHIFT) - 1;
/// A bucket word's offset field when no threshold lies in the bucket (above every offset).
const NO_THRESHOLD: u32 = 1 << SHIFT;
/// A bucket word's flag: more than one threshold lies in the bucket (search `first`).
const SEARCH: u32 = 1 << 31;
/// A bucket word's offset field.
const OFFSET_FIELD: u32 = 0xffff;

/// The PNG bytes of linear values at one exposure.
#[derive(Clone, Debug)]
pub struct TonemapTable {
    exposure_ev: f64,
    exposure: f64,
    /// `first[k]`: the bits of the smallest positive f32 whose byte is at least `k`
    /// (`u32::MAX` where none is, and for the guard `k = 256`); `first[0] = 0`.
    first: [u32; 257],
    /// Per bucket of positive finite values: the byte at its start (bits 16..24), the offset
    /// in the bucket of the threshold inside it (bits 0..16, [`NO_THRESHOLD`] for none), and
    /// [`SEARCH`] where more than one lies inside.
    buckets: Vec<u32>,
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
        let buckets = (0..INFINITY_BITS >> SHIFT).map(|b| bucket_word(b, byte(b << SHIFT), &first)).collect();
        Self { exposure_ev, exposure, first, buckets }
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
        let word = self.buckets[(bits >> SHIFT) as usize];
        let start = (word >> 16) as u8;
        if word & SEARCH != 0 {
            let mut code = usize::from(start);
            while bits >= self.first[code + 1] {
                code += 1;
            }
            return code as u8;
        }
        start + u8::from(bits & OFFSET_MASK >= word & OFFSET_FIELD)
    }

    /// The RGB bytes of a linear RGB pixel.
    #[inline]
    #[must_use]
    pub fn pixel(&self, rgb: [f32; 3]) -> [u8; 3] {
        [self.byte(rgb[0]), self.byte(rgb[1]), self.byte(rgb[2])]
    }
}

/// The word of bucket `b` whose start has byte `start` (see [`TonemapTable`]'s `buckets`).
fn bucket_word(b: u32, start: u8, first: &[u32; 257]) -> u32 {
    let (lo, hi) = (b << SHIFT, (b + 1) << SHIFT);
    // The thresholds above the start's byte, all beyond `lo` (which has that byte), that lie
    // in the bucket.
    debug_assert!(first[usize::from(start) + 1] > lo);
    let mut inside = first[usize::from(start) + 1..256].iter().take_while(|&&t| t < hi);
    let offset = match (inside.next(), inside.next()) {
        (None, _) => NO_THRESHOLD,
        (Some(&t), None) => t & OFFSET_MASK,
        (Some(_), Some(_)) => return u32::from(start) << 16 | SEARCH,
    };
    u32::from(start) << 16 | offset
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

    /// Beyond about +124 EV the thresholds are subnormal, where a bucket can span several:
    /// those buckets are searched (at +125 EV among buckets holding one; at +140 EV all 255
    /// thresholds lie in bucket 0), and the bytes are still the formula's.
    #[test]
    fn buckets_with_several_thresholds_are_searched() {
        for ev in [125.0, 140.0] {
            let table = TonemapTable::new(ev);
            let exposure = 2f64.powf(ev);
            assert!(table.buckets.iter().any(|w| w & SEARCH != 0), "no searched bucket at {ev} EV");
            let check = |bits: u32| {
                let x = f32::from_bits(bits);
                assert_eq!(table.byte(x), tonemap_byte_exact(x, exposure), "x = {x:e} at {ev} EV");
            };
            for &t in table.first[1..256].iter().filter(|&&t| t != u32::MAX) {
                (t.saturating_sub(3)..=t + 3).for_each(check);
            }
            (1..INFINITY_BITS).step_by(7919).for_each(check);
            // The subnormals, where the searched buckets are.
            (0..1 << 23).step_by(7).for_each(check);
        }
    }

    /// Far beyond any useful exposure the pipeline still maps a bright value to white (the
    /// ACES curve's square overflows f64 from about +380 EV).
    #[test]
    fn extreme_exposures_keep_bright_values_white() {
        // Values whose scaled square overflows at each exposure (`inf / inf` before).
        for (ev, values) in [(500.0, &[1e10, 1e20, 3.3e33][..]), (1000.0, &[1e-30, 1.0][..])] {
            let table = TonemapTable::new(ev);
            for &x in values {
                assert_eq!(tonemap_byte_exact(x, 2f64.powf(ev)), 255, "{x} at {ev} EV");
                assert_eq!(table.byte(x), 255, "{x} at {ev} EV");
            }
            assert_eq!(table.byte(0.0), 0, "{ev} EV");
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

    /// Between -100 and +100 EV no bucket holds two thresholds: every lookup is one load and
    /// one comparison.
    #[test]
    fn usual_exposures_need_no_search() {
        for ev in (-100..=100).step_by(20).map(f64::from) {
            let table = TonemapTable::new(ev);
            assert!(table.buckets.iter().all(|w| w & SEARCH == 0), "{ev} EV");
        }
    }
}
