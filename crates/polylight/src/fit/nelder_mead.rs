//! The Nelder-Mead simplex method (Nelder and Mead, The Computer Journal 7(4), 1965), with the
//! standard coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2).

/// Result of a minimisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Minimum<const N: usize> {
    /// Best point found.
    pub x: [f64; N],
    /// Objective at `x`.
    pub value: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

/// Minimises `f` from `start` with initial simplex steps `step`. Stops when the objective
/// spread over the simplex falls below `tolerance * (|best| + tiny)` or after `max_evaluations`.
/// Non-finite objective values are treated as +infinity, so the simplex walks away from them.
pub fn minimize<const N: usize>(
    f: impl Fn(&[f64; N]) -> f64,
    start: [f64; N],
    step: [f64; N],
    tolerance: f64,
    max_evaluations: usize,
) -> Minimum<N> {
    let evaluations = std::cell::Cell::new(0usize);
    let eval = |x: &[f64; N]| {
        evaluations.set(evaluations.get() + 1);
        let v = f(x);
        if v.is_finite() { v } else { f64::INFINITY }
    };
    let mut simplex: Vec<([f64; N], f64)> = Vec::with_capacity(N + 1);
    simplex.push((start, eval(&start)));
    for i in 0..N {
        let mut x = start;
        x[i] += step[i];
        simplex.push((x, eval(&x)));
    }
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let best = simplex[0].1;
        let worst = simplex[N].1;
        if (worst - best).abs() <= tolerance * (best.abs() + 1e-300) || evaluations.get() >= max_evaluations {
            break;
        }
        let mut centroid = [0.0; N];
        for (x, _) in &simplex[..N] {
            for k in 0..N {
                centroid[k] += x[k] / N as f64;
            }
        }
        let along = |t: f64| -> [f64; N] { std::array::from_fn(|k| centroid[k] + t * (simplex[N].0[k] - centroid[k])) };
        let reflected = along(-1.0);
        let fr = eval(&reflected);
        if fr < simplex[0].1 {
            let expanded = along(-2.0);
            let fe = eval(&expanded);
            simplex[N] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[N - 1].1 {
            simplex[N] = (reflected, fr);
        } else {
            let contracted = if fr < worst { along(-0.5) } else { along(0.5) };
            let fc = eval(&contracted);
            if fc < fr.min(worst) {
                simplex[N] = (contracted, fc);
            } else {
                let x0 = simplex[0].0;
                for vertex in simplex.iter_mut().skip(1) {
                    let x: [f64; N] = std::array::from_fn(|k| x0[k] + 0.5 * (vertex.0[k] - x0[k]));
                    *vertex = (x, eval(&x));
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    Minimum { x: simplex[0].0, value: simplex[0].1, evaluations: evaluations.get() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_rosenbrock_minimum() {
        let rosenbrock = |x: &[f64; 2]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let m = minimize(rosenbrock, [-1.2, 1.0], [0.5, 0.5], 1e-14, 10_000);
        assert!((m.x[0] - 1.0).abs() < 1e-4 && (m.x[1] - 1.0).abs() < 1e-4, "{m:?}");
    }

    #[test]
    fn walks_away_from_nan() {
        let f = |x: &[f64; 1]| if x[0] < 0.0 { f64::NAN } else { (x[0] - 2.0).powi(2) };
        let m = minimize(f, [0.1], [-0.5], 1e-12, 1000);
        assert!((m.x[0] - 2.0).abs() < 1e-3, "{m:?}");
    }
}
