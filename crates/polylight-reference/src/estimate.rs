//! Monte Carlo estimates with a standard error, accumulated in `f64`.

/// A Monte Carlo estimate: sample mean and its standard error
/// `stderr = sqrt(var / n)`, with `var` the unbiased sample variance of the
/// `n` independent per-iteration values.
///
/// With a single sample the variance is unknown and `stderr` is
/// `f64::INFINITY`. When every sample is exactly zero (e.g. a one-sided
/// light facing away) both fields are exactly `0.0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Sample mean.
    pub mean: f64,
    /// Standard error of the mean.
    pub stderr: f64,
}

impl Estimate {
    /// The exact zero estimate (no contribution, no uncertainty).
    pub const ZERO: Estimate = Estimate { mean: 0.0, stderr: 0.0 };
}

/// Welford's online mean/variance accumulator (numerically stable; Welford
/// 1962, "Note on a Method for Calculating Corrected Sums of Squares and
/// Products", Technometrics 4(3)).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Accumulator {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Accumulator {
    /// Adds one independent sample value. Non-finite values are a bug in the
    /// caller; they are recorded as zero so the output never becomes NaN
    /// (debug builds assert).
    pub(crate) fn push(&mut self, x: f64) {
        debug_assert!(x.is_finite(), "non-finite sample value {x}");
        let x = if x.is_finite() { x } else { 0.0 };
        self.n += 1;
        let delta = x - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// The estimate so far.
    pub(crate) fn estimate(&self) -> Estimate {
        match self.n {
            0 => Estimate::ZERO,
            1 => Estimate { mean: self.mean, stderr: if self.mean == 0.0 { 0.0 } else { f64::INFINITY } },
            n => {
                let var = (self.m2 / (n - 1) as f64).max(0.0);
                Estimate { mean: self.mean, stderr: (var / n as f64).sqrt() }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let xs: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 1013) as f64 * 0.01 + 1e6).collect();
        let mut acc = Accumulator::default();
        for &x in &xs {
            acc.push(x);
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
        let e = acc.estimate();
        assert!((e.mean - mean).abs() < 1e-9, "{} vs {}", e.mean, mean);
        let se = (var / n).sqrt();
        assert!((e.stderr - se).abs() < 1e-9 * se, "{} vs {}", e.stderr, se);
    }

    #[test]
    fn all_zero_is_exact_zero() {
        let mut acc = Accumulator::default();
        for _ in 0..10 {
            acc.push(0.0);
        }
        assert_eq!(acc.estimate(), Estimate::ZERO);
    }
}
