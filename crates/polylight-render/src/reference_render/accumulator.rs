//! Per-pixel running mean and variance of RGB samples (Welford per channel).

use glam::DVec3;

/// Welford's online mean and sum of squared deviations, per channel (Welford 1962, "Note on a
/// Method for Calculating Corrected Sums of Squares and Products", Technometrics 4(3)): stable
/// over millions of samples, and the variance of the mean is `m2 / ((n - 1) n)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct RgbAccumulator {
    n: u64,
    mean: DVec3,
    m2: DVec3,
}

impl RgbAccumulator {
    /// Adds one sample.
    pub(crate) fn push(&mut self, x: DVec3) {
        self.n += 1;
        let delta = x - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// Adds `k` samples equal to 0 at once (pixels that see nothing, or a view below the
    /// horizon): the pairwise merge of Chan, Golub and LeVeque ("Algorithms for computing the
    /// sample variance", The American Statistician 37(3), 1983) with a batch of mean 0 and no
    /// spread, `mean' = mean n / (n + k)`, `m2' = m2 + mean^2 n k / (n + k)`.
    pub(crate) fn push_zeros(&mut self, k: u64) {
        if k == 0 {
            return;
        }
        let (n, total) = (self.n as f64, (self.n + k) as f64);
        self.m2 += self.mean * self.mean * (n * k as f64 / total);
        self.mean *= n / total;
        self.n += k;
    }

    /// Number of samples.
    #[cfg(test)]
    pub(crate) fn count(&self) -> u64 {
        self.n
    }

    /// The sample mean (0 before any sample).
    pub(crate) fn mean(&self) -> DVec3 {
        self.mean
    }

    /// The variance of the mean, `s^2 / n` with the unbiased sample variance `s^2`; 0 with no
    /// sample, infinite with one (unknown) unless the mean is exactly 0 in that channel.
    pub(crate) fn variance_of_mean(&self) -> DVec3 {
        match self.n {
            0 => DVec3::ZERO,
            1 => DVec3::select(self.mean.cmpeq(DVec3::ZERO), DVec3::ZERO, DVec3::INFINITY),
            n => (self.m2 / ((n - 1) as f64 * n as f64)).max(DVec3::ZERO),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_two_pass_statistics_including_zero_batches() {
        let xs: Vec<DVec3> = (0..500)
            .map(|i| {
                let t = f64::from(i);
                DVec3::new((t * 0.37).sin() + 2.0, (t * 1.3).cos() * 5.0, if i % 7 == 0 { 3.0 } else { 0.0 })
            })
            .collect();
        let mut acc = RgbAccumulator::default();
        let mut all = Vec::new();
        for (i, &x) in xs.iter().enumerate() {
            acc.push(x);
            all.push(x);
            if i % 50 == 0 {
                acc.push_zeros(3);
                all.extend([DVec3::ZERO; 3]);
            }
        }
        let n = all.len() as f64;
        let mean = all.iter().sum::<DVec3>() / n;
        let var = all.iter().map(|&x| (x - mean) * (x - mean)).sum::<DVec3>() / (n - 1.0);
        assert_eq!(acc.count(), all.len() as u64);
        assert!((acc.mean() - mean).abs().max_element() < 1e-12, "{} vs {mean}", acc.mean());
        let expected = var / n;
        let got = acc.variance_of_mean();
        assert!(((got - expected).abs() / expected).max_element() < 1e-10, "{got} vs {expected}");
    }

    #[test]
    fn all_zero_pixels_have_zero_variance() {
        let mut acc = RgbAccumulator::default();
        acc.push_zeros(10);
        acc.push(DVec3::ZERO);
        assert_eq!((acc.mean(), acc.variance_of_mean()), (DVec3::ZERO, DVec3::ZERO));
    }
}
