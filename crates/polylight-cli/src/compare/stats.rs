//! The error statistics of `polylight compare`.

use polylight_render::image_in::LinearRgbImage as LinearImage;
use serde::Serialize;

/// Rec. 709 / sRGB luminance weights of linear R, G, B.
const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The floor of the relative error's denominator, as a fraction of B's mean luminance.
pub const EPS_FRACTION: f64 = 1e-3;

/// The floor used when B is black everywhere (its mean luminance is 0).
const EPS_MIN: f64 = 1e-12;

/// What comparing A with B gave.
#[derive(Serialize)]
pub struct Stats {
    pub width: usize,
    pub height: usize,
    pub mean_rel: f64,
    pub median_rel: f64,
    pub p90_rel: f64,
    pub p99_rel: f64,
    pub rmse: f64,
    /// Fraction of pixels with some channel outside `k` standard errors; `None` when B has no
    /// variance.
    pub outside_k: Option<f64>,
    pub k: f64,
    /// The denominator floor used: `EPS_FRACTION` times B's mean luminance.
    pub eps: f64,
}

/// Per-pixel relative error, row-major: the mean over R, G, B of `|a - b| / max(|b|, eps)`.
pub fn relative_errors(a: &LinearImage, b: &LinearImage, eps: f64) -> Vec<f64> {
    a.rgb
        .iter()
        .zip(&b.rgb)
        .map(|(pa, pb)| (0..3).map(|c| (pa[c] - pb[c]).abs() / pb[c].abs().max(eps)).sum::<f64>() / 3.0)
        .collect()
}

/// The denominator floor for B: `EPS_FRACTION` of its mean luminance (at least `EPS_MIN`).
pub fn eps_for(b: &LinearImage) -> f64 {
    let luminance: f64 = b.rgb.iter().map(|p| (0..3).map(|c| LUMINANCE[c] * p[c]).sum::<f64>()).sum();
    (EPS_FRACTION * luminance / b.rgb.len().max(1) as f64).max(EPS_MIN)
}

/// All statistics of A against B (same size, checked by the caller); `rel` from
/// [`relative_errors`] with `eps`.
pub fn compute(a: &LinearImage, b: &LinearImage, rel: &[f64], eps: f64, k: f64) -> Stats {
    let n = rel.len().max(1) as f64;
    let mut sorted = rel.to_vec();
    sorted.sort_by(f64::total_cmp);
    let squared: f64 =
        a.rgb.iter().zip(&b.rgb).map(|(pa, pb)| (0..3).map(|c| (pa[c] - pb[c]).powi(2)).sum::<f64>()).sum();
    let outside_k = b.variance.as_ref().map(|var| {
        let outside = (a.rgb.iter().zip(&b.rgb).zip(var))
            .filter(|((pa, pb), v)| (0..3).any(|c| (pa[c] - pb[c]).abs() > k * v[c].sqrt()))
            .count();
        outside as f64 / n
    });
    Stats {
        width: a.width,
        height: a.height,
        mean_rel: rel.iter().sum::<f64>() / n,
        median_rel: percentile(&sorted, 0.5),
        p90_rel: percentile(&sorted, 0.9),
        p99_rel: percentile(&sorted, 0.99),
        rmse: (squared / (3.0 * n)).sqrt(),
        outside_k,
        k,
        eps,
    }
}

/// Nearest-rank percentile of ascending `sorted`: the smallest value with at least a fraction
/// `p` of the values at or below it (0 for an empty slice).
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::percentile;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&v, 0.9), 90.0);
        assert_eq!(percentile(&v, 0.99), 99.0);
        assert_eq!(percentile(&[3.0], 0.99), 3.0);
    }
}
