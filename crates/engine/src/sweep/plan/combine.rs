//! How a block's parameters combine into points (grid, zip, one at a time, Latin hypercube): each
//! point as an assignment of values to parameters, the plan's size limit checked.

use super::super::draws::SplitMix64;
use super::super::point::ParameterValue;
use super::values::quantile;
use super::{Block, Combine, Distribution, Form, MAX_POINTS, PlanError, SweepPlan};

/// One point before it is built: (parameter index in its block, value), per set parameter.
pub(super) type Assignment = Vec<(usize, ParameterValue)>;

impl SweepPlan {
    /// A block's points as parameter assignments, in order.
    pub(super) fn assignments(&self, b: &Block) -> Result<Vec<Assignment>, PlanError> {
        let ps = &b.parameters;
        let too_many = |n: usize| {
            self.err(
                b.at,
                "combine",
                format!("the plan expands to {n} or more points"),
                format!("at most {MAX_POINTS}"),
            )
        };
        // Every combination has at least as many points as its longest parameter, so a count
        // beyond the limit is refused here, before its values are made (a count of 10^19 would
        // otherwise ask for that many values at once).
        if let Some(p) = ps.iter().find(|p| p.form.count() > MAX_POINTS) {
            return Err(self.err(
                p.at,
                &p.written,
                format!("the parameter asks for {} values", p.form.count()),
                format!("a count of at most {MAX_POINTS} (the most points a plan may expand to)"),
            ));
        }
        let out: Vec<Assignment> = match b.combine {
            Combine::Grid => {
                let mut n = 1usize;
                for p in ps {
                    n = n
                        .checked_mul(p.form.count())
                        .filter(|&n| n <= MAX_POINTS)
                        .ok_or_else(|| too_many(MAX_POINTS + 1))?;
                }
                let lists: Vec<Vec<ParameterValue>> = ps.iter().map(|p| p.form.values()).collect();
                // An odometer: the last digit turns fastest.
                (0..n)
                    .map(|mut k| {
                        let mut a = vec![(0, ParameterValue::Number(0.0)); lists.len()];
                        for (j, l) in lists.iter().enumerate().rev() {
                            a[j] = (j, l[k % l.len()].clone());
                            k /= l.len();
                        }
                        a
                    })
                    .collect()
            }
            Combine::Zip => {
                let lists: Vec<Vec<ParameterValue>> = ps.iter().map(|p| p.form.values()).collect();
                let n = lists[0].len();
                if let Some(j) = lists.iter().position(|l| l.len() != n) {
                    return Err(self.err(
                        ps[j].at,
                        &ps[j].written,
                        format!(
                            "Zip needs lists of one length: `{}` has {} values, `{}` has {n}",
                            ps[j].written,
                            lists[j].len(),
                            ps[0].written
                        ),
                        format!("{n} values, or combine: Grid"),
                    ));
                }
                transpose(&lists, n)
            }
            Combine::OneAtATime => {
                let n: usize = ps.iter().map(|p| p.form.count()).sum();
                if n > MAX_POINTS {
                    return Err(too_many(n));
                }
                ps.iter()
                    .enumerate()
                    .flat_map(|(j, p)| p.form.values().into_iter().map(move |v| vec![(j, v)]))
                    .collect()
            }
            Combine::LatinHypercube { points, seed } => {
                if points == 0 || points > MAX_POINTS {
                    return Err(self.err(
                        b.at,
                        "combine",
                        format!("LatinHypercube(points: {points}) is not a usable size"),
                        format!("1..={MAX_POINTS} points"),
                    ));
                }
                let mut lists = Vec::with_capacity(ps.len());
                for (j, p) in ps.iter().enumerate() {
                    if p.form.count() != points {
                        return Err(self.err(p.at, &p.written, format!("the parameter gives {} values; the Latin hypercube has {points} points", p.form.count()), format!("count {points} (for values: a list of {points})")));
                    }
                    lists.push(latin_column(&p.form, points, seed, j as u64));
                }
                transpose(&lists, points)
            }
        };
        Ok(out)
    }
}

/// The points of parameter columns taken row by row (Zip and the Latin hypercube): point k
/// holds every column's k-th value, each tagged with its parameter's number.
fn transpose(columns: &[Vec<ParameterValue>], points: usize) -> Vec<Assignment> {
    (0..points)
        .map(|k| {
            columns
                .iter()
                .enumerate()
                .map(|(j, c)| (j, c[k].clone()))
                .collect()
        })
        .collect()
}

/// One parameter's column of a Latin hypercube: `points` values, one in each of its equally
/// probable strata, in a seeded order; stream `k` of the seed.
fn latin_column(form: &Form, points: usize, seed: u64, k: u64) -> Vec<ParameterValue> {
    let stream_seed = match form {
        Form::Random(_, _, own) => seed ^ own,
        _ => seed,
    };
    let mut g = SplitMix64::stream(stream_seed, k);
    let perm = g.permutation(points);
    let n = points as f64;
    // A point strictly inside its stratum: u in (0, 1), so a normal quantile stays finite.
    let mut u = |stratum: usize| {
        (stratum as f64 + ((g.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64) / n
    };
    match form {
        Form::Values(v) => perm.iter().map(|&i| v[i].clone()).collect(),
        Form::Linear(a, b, _) => perm
            .iter()
            .map(|&s| ParameterValue::Number(quantile(Distribution::Uniform(*a, *b), u(s))))
            .collect(),
        Form::Log(a, b, _) => perm
            .iter()
            .map(|&s| {
                ParameterValue::Number(quantile(
                    Distribution::LogUniform(a.min(*b), a.max(*b)),
                    if a <= b { u(s) } else { 1.0 - u(s) },
                ))
            })
            .collect(),
        Form::Random(d, _, _) => perm
            .iter()
            .map(|&s| ParameterValue::Number(quantile(*d, u(s))))
            .collect(),
    }
}
