//! A parameter's values: evenly spaced, logarithmically spaced or drawn from a distribution.

use super::super::draws::{SplitMix64, normal_quantile};
use super::super::point::ParameterValue;
use super::{Distribution, Form};

/// `count` values from `from` to `to`, both exact: `from (1 - t) + to t` is exact at t = 0 and 1.
fn linear(from: f64, to: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![from];
    }
    (0..count)
        .map(|k| {
            let t = k as f64 / (count - 1) as f64;
            if k == count - 1 {
                to
            } else {
                from * (1.0 - t) + to * t
            }
        })
        .collect()
}

/// `count` values evenly spaced in the logarithm, the ends exact.
fn logarithmic(from: f64, to: f64, count: usize) -> Vec<f64> {
    let (a, b) = (from.ln(), to.ln());
    (0..count)
        .map(|k| match k {
            0 => from,
            _ if k == count - 1 => to,
            _ => {
                let t = k as f64 / (count - 1) as f64;
                (a * (1.0 - t) + b * t).exp()
            }
        })
        .collect()
}

/// A value of the distribution at probability `u` in (0, 1) (its quantile function).
pub(super) fn quantile(d: Distribution, u: f64) -> f64 {
    match d {
        Distribution::Uniform(lo, hi) => lo + (hi - lo) * u,
        Distribution::Normal(m, sd) => m + sd * normal_quantile(u),
        Distribution::LogUniform(lo, hi) => (lo.ln() + (hi.ln() - lo.ln()) * u).exp(),
    }
}

/// `count` draws of the distribution from a generator seeded with `seed`.
fn draws(d: Distribution, count: usize, seed: u64) -> Vec<f64> {
    let mut g = SplitMix64::new(seed);
    (0..count)
        .map(|_| match d {
            Distribution::Normal(m, sd) => m + sd * g.normal(),
            // Uniform on [0, 1) through the quantile: lo <= x < hi.
            _ => quantile(d, g.uniform()),
        })
        .collect()
}

impl Form {
    /// The parameter's values for a grid, zip or one-at-a-time combination.
    pub(super) fn values(&self) -> Vec<ParameterValue> {
        let nums = |v: Vec<f64>| v.into_iter().map(ParameterValue::Number).collect();
        match self {
            Form::Values(v) => v.clone(),
            Form::Linear(a, b, n) => nums(linear(*a, *b, *n)),
            Form::Log(a, b, n) => nums(logarithmic(*a, *b, *n)),
            Form::Random(d, n, s) => nums(draws(*d, *n, *s)),
        }
    }

    pub(super) fn count(&self) -> usize {
        match self {
            Form::Values(v) => v.len(),
            Form::Linear(_, _, n) | Form::Log(_, _, n) | Form::Random(_, n, _) => *n,
        }
    }
}
