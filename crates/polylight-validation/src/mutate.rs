//! Input mutation for the fuzz harness (`tests/fuzz.rs`): seeded, so that a failing case is
//! reproduced from its target, seed and case number alone.
//!
//! Bytes are mutated by bit flips, boundary values written over 1, 2, 4 or 8 bytes (0, -1,
//! `u32::MAX`, f32 NaN, inf and `f32::MAX`), truncation, extension, and deleted or duplicated
//! runs; text by the same on its characters plus token-level edits: a number replaced by an
//! extreme one (`1e308`, `-0`, `nan`, `inf`, `1e39`, `18446744073709551616`), a line deleted or
//! repeated, a bracket or quote inserted.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Numbers that sit on the boundaries parsers and renderers must handle.
pub const EXTREME_NUMBERS: [&str; 16] = [
    "0",
    "-0",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "3.4e38",
    "-1",
    "1e12",
    "1e13",
    "18446744073709551616",
    "0.5",
    "100000000000000000000000000000",
];

/// A seeded source of mutations.
pub struct Mutator {
    rng: Pcg64,
}

impl Mutator {
    /// The mutator of case `case` of a target seeded `seed`.
    #[must_use]
    pub fn new(seed: u64, case: u64) -> Self {
        Self { rng: Pcg64::seed_from_u64(seed ^ case.wrapping_mul(0x9E37_79B9_7F4A_7C15)) }
    }

    /// `input` with 1 to 4 byte-level mutations.
    pub fn bytes(&mut self, input: &[u8]) -> Vec<u8> {
        let mut out = input.to_vec();
        for _ in 0..self.rng.random_range(1..=4) {
            self.mutate_bytes(&mut out);
        }
        out
    }

    fn mutate_bytes(&mut self, out: &mut Vec<u8>) {
        if out.is_empty() {
            out.push(self.rng.random());
            return;
        }
        let at = self.rng.random_range(0..out.len());
        match self.rng.random_range(0..7) {
            0 => out[at] ^= 1 << self.rng.random_range(0..8),
            1 => {
                let values: [&[u8]; 7] = [
                    &[0; 8],
                    &[0xFF; 8],
                    &u32::MAX.to_le_bytes(),
                    &f32::NAN.to_le_bytes(),
                    &f32::INFINITY.to_le_bytes(),
                    &f32::MAX.to_le_bytes(),
                    &(-1.0f32).to_le_bytes(),
                ];
                let value = values[self.rng.random_range(0..values.len())];
                let width = [1, 2, 4, 8][self.rng.random_range(0..4)].min(value.len());
                for (k, b) in value[..width].iter().enumerate() {
                    if let Some(slot) = out.get_mut(at + k) {
                        *slot = *b;
                    }
                }
            }
            2 => out.truncate(at),
            3 => {
                let extra = self.rng.random_range(1..64);
                out.extend((0..extra).map(|_| self.rng.random::<u8>()));
            }
            4 => {
                let end = (at + self.rng.random_range(1..32)).min(out.len());
                out.drain(at..end);
            }
            5 => {
                let end = (at + self.rng.random_range(1..32)).min(out.len());
                let run = out[at..end].to_vec();
                out.splice(at..at, run);
            }
            _ => out[at] = self.rng.random(),
        }
    }

    /// `input` with 1 to 4 text-level mutations (see the module docs); may be invalid UTF-8
    /// only if `allow_bytes`.
    pub fn text(&mut self, input: &str, allow_bytes: bool) -> Vec<u8> {
        let mut out = input.to_owned();
        for _ in 0..self.rng.random_range(1..=4) {
            out = self.mutate_text(&out);
        }
        let mut bytes = out.into_bytes();
        if allow_bytes && self.rng.random_range(0..8) == 0 {
            self.mutate_bytes(&mut bytes);
        }
        bytes
    }

    fn mutate_text(&mut self, input: &str) -> String {
        let numbers: Vec<(usize, usize)> = number_spans(input);
        match self.rng.random_range(0..6) {
            0 | 1 if !numbers.is_empty() => {
                let (start, end) = numbers[self.rng.random_range(0..numbers.len())];
                let new = EXTREME_NUMBERS[self.rng.random_range(0..EXTREME_NUMBERS.len())];
                format!("{}{new}{}", &input[..start], &input[end..])
            }
            2 => {
                let lines: Vec<&str> = input.lines().collect();
                if lines.is_empty() {
                    return input.to_owned();
                }
                let at = self.rng.random_range(0..lines.len());
                let mut out: Vec<&str> = lines.clone();
                if self.rng.random() {
                    out.remove(at);
                } else {
                    out.insert(at, lines[at]);
                }
                out.join("\n")
            }
            3 => {
                let chars = ["[", "]", "{", "}", "\"", ",", "=", "\n", "#", ":", "-", "."];
                let at = char_boundary(input, self.rng.random_range(0..=input.len()));
                format!("{}{}{}", &input[..at], chars[self.rng.random_range(0..chars.len())], &input[at..])
            }
            4 => {
                let start = char_boundary(input, self.rng.random_range(0..=input.len()));
                let end = char_boundary(input, (start + self.rng.random_range(1..16)).min(input.len()));
                format!("{}{}", &input[..start], &input[end..])
            }
            _ => {
                // Duplicate a run: lengthens arrays and tables.
                let start = char_boundary(input, self.rng.random_range(0..=input.len()));
                let end = char_boundary(input, (start + self.rng.random_range(1..48)).min(input.len()));
                format!("{}{}{}", &input[..end], &input[start..end], &input[end..])
            }
        }
    }
}

/// Byte ranges of the decimal numbers in `text`.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = if i > 0 && bytes[i - 1] == b'-' { i - 1 } else { i };
            while i < bytes.len() && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e' | b'E' | b'+' | b'-'))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// The largest char boundary of `text` at or below `at`.
fn char_boundary(text: &str, mut at: usize) -> usize {
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}
