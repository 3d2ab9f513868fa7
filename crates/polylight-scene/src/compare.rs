//! Comparing an image `A` with a reference `B`: the workspace's one image-comparison metric,
//! used by `polylight compare` and the viewer's difference mode (whose WGSL heat map computes
//! the same per-pixel error in f32).
//!
//! ## Rules
//! - **Relative error of a pixel**: the mean over R, G, B of `|a - b| / max(|b|, eps)`, in f64.
//! - **`eps`** ([`reference_eps`]): [`EPS_FRACTION`] of B's mean luminance (Rec. 709 weights,
//!   [`LUMINANCE`]), at least [`EPS_MIN`] (for a black B).
//! - **Statistics** ([`compare`]): mean, median, p90 and p99 of the pixels' relative errors
//!   (nearest-rank percentiles, [`nearest_rank`]); the RMSE, the square root of the mean of
//!   `(a - b)^2` over all pixels and channels (linear); and, where B carries a variance of its
//!   mean, the fraction of pixels with `|a - b| > k sqrt(var)` in any channel.
//!
//! Pixels are `[T; 3]` of f32 ([`crate::HdrImage`]) or f64 ([`crate::image_in::LinearRgbImage`]);
//! either way the arithmetic is done in f64.

use serde::Serialize;

/// Rec. 709 / sRGB luminance weights of linear R, G, B.
pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The floor of the relative error's denominator, as a fraction of B's mean luminance.
pub const EPS_FRACTION: f64 = 1e-3;

/// The floor used when B is black everywhere (its mean luminance is 0).
pub const EPS_MIN: f64 = 1e-12;

/// What comparing A with B gave (the fields of `polylight compare --json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareStats {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Mean relative error over the pixels.
    pub mean_rel: f64,
    /// Median relative error (nearest rank).
    pub median_rel: f64,
    /// 90th percentile of the relative error (nearest rank).
    pub p90_rel: f64,
    /// 99th percentile of the relative error (nearest rank).
    pub p99_rel: f64,
    /// Root mean square of `a - b` over all pixels and channels.
    pub rmse: f64,
    /// Fraction of pixels with some channel outside `k` standard errors of B; `None` when B has
    /// no variance.
    pub outside_k: Option<f64>,
    /// The `k` of `outside_k`.
    pub k: f64,
    /// The denominator floor used: [`EPS_FRACTION`] times B's mean luminance.
    pub eps: f64,
}

/// The denominator floor for reference pixels `b`: [`EPS_FRACTION`] of their mean luminance,
/// at least [`EPS_MIN`].
#[must_use]
pub fn reference_eps<T: Copy + Into<f64>>(b: &[[T; 3]]) -> f64 {
    let luminance: f64 = b.iter().map(|p| (0..3).map(|c| LUMINANCE[c] * p[c].into()).sum::<f64>()).sum();
    (EPS_FRACTION * luminance / b.len().max(1) as f64).max(EPS_MIN)
}

/// The relative error of one pixel: the mean over R, G, B of `|a - b| / max(|b|, eps)`.
#[must_use]
pub fn pixel_relative_error<T: Copy + Into<f64>>(a: [T; 3], b: [T; 3], eps: f64) -> f64 {
    (0..3)
        .map(|c| {
            let (a, b): (f64, f64) = (a[c].into(), b[c].into());
            (a - b).abs() / b.abs().max(eps)
        })
        .sum::<f64>()
        / 3.0
}

/// Per-pixel relative errors ([`pixel_relative_error`]) of `a` against `b`, pixel by pixel
/// (as many as the shorter of the two).
#[must_use]
pub fn relative_errors<T: Copy + Into<f64>>(a: &[[T; 3]], b: &[[T; 3]], eps: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(&pa, &pb)| pixel_relative_error(pa, pb, eps)).collect()
}

/// The mean relative error of `a` against `b` with `eps`; NaN when they differ in length or
/// are empty.
#[must_use]
pub fn mean_relative_error<T: Copy + Into<f64>>(a: &[[T; 3]], b: &[[T; 3]], eps: f64) -> f64 {
    if a.len() != b.len() || a.is_empty() {
        return f64::NAN;
    }
    relative_errors(a, b, eps).iter().sum::<f64>() / a.len() as f64
}

/// All statistics of `a` against `b`, a `width x height` image each (same size, checked by the
/// caller), with `b`'s per-pixel `variance` where it has one; `rel` from [`relative_errors`]
/// with `eps`; `k` standard errors for `outside_k`.
#[must_use]
pub fn compare<T: Copy + Into<f64>>(
    (width, height): (usize, usize),
    a: &[[T; 3]],
    b: &[[T; 3]],
    variance: Option<&[[T; 3]]>,
    rel: &[f64],
    eps: f64,
    k: f64,
) -> CompareStats {
    let n = rel.len().max(1) as f64;
    let mut sorted = rel.to_vec();
    sorted.sort_by(f64::total_cmp);
    let difference = |pa: &[T; 3], pb: &[T; 3], c: usize| pa[c].into() - pb[c].into();
    let squared: f64 = a.iter().zip(b).map(|(pa, pb)| (0..3).map(|c| difference(pa, pb, c).powi(2)).sum::<f64>()).sum();
    let outside_k = variance.map(|var| {
        let outside = (a.iter().zip(b).zip(var))
            .filter(|((pa, pb), v)| (0..3).any(|c| difference(pa, pb, c).abs() > k * v[c].into().sqrt()))
            .count();
        outside as f64 / n
    });
    CompareStats {
        width,
        height,
        mean_rel: rel.iter().sum::<f64>() / n,
        median_rel: nearest_rank(&sorted, 0.5),
        p90_rel: nearest_rank(&sorted, 0.9),
        p99_rel: nearest_rank(&sorted, 0.99),
        rmse: (squared / (3.0 * n)).sqrt(),
        outside_k,
        k,
        eps,
    }
}

/// Nearest-rank percentile of ascending `sorted`: the smallest value with at least a fraction
/// `p` of the values at or below it (0 for an empty slice).
#[must_use]
pub fn nearest_rank(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(nearest_rank(&v, 0.5), 50.0);
        assert_eq!(nearest_rank(&v, 0.9), 90.0);
        assert_eq!(nearest_rank(&v, 0.99), 99.0);
        assert_eq!(nearest_rank(&[3.0], 0.99), 3.0);
        assert_eq!(nearest_rank(&[], 0.5), 0.0);
    }

    #[test]
    fn f32_and_f64_pixels_give_the_same_errors() {
        let a32 = [[1.0f32, 0.5, 0.0], [2.0, 2.0, 2.0]];
        let b32 = [[1.25f32, 0.5, 0.0], [1.0, 4.0, 2.0]];
        let to64 = |v: &[[f32; 3]]| v.iter().map(|p| p.map(f64::from)).collect::<Vec<_>>();
        let (a64, b64) = (to64(&a32), to64(&b32));
        let eps = reference_eps(&b32);
        assert_eq!(eps, reference_eps(&b64));
        assert_eq!(relative_errors(&a32, &b32, eps), relative_errors(&a64, &b64, eps));
        // (0.25 / 1.25 + 0 + 0) / 3 and (1 + 0.5 + 0) / 3.
        let rel = relative_errors(&a64, &b64, eps);
        assert!((rel[0] - 0.2 / 3.0).abs() < 1e-15 && (rel[1] - 0.5).abs() < 1e-15, "{rel:?}");
        assert!((mean_relative_error(&a64, &b64, eps) - (rel[0] + rel[1]) / 2.0).abs() < 1e-15);
        assert!(mean_relative_error(&a64, &b64[..1], eps).is_nan());
        let stats = compare((2, 1), &a64, &b64, Some(&[[0.01; 3]; 2][..]), &rel, eps, 3.0);
        assert_eq!((stats.median_rel, stats.p99_rel, stats.outside_k), (rel[0], rel[1], Some(0.5)));
    }
}
