//! How a block's parameters combine into points (grid, zip, one at a time, Latin hypercube): each
//! point as an assignment of values to parameters, made when it is asked for, the plan's size
//! limit checked.

use super::super::draws::SplitMix64;
use super::super::point::ParameterValue;
use super::values::quantile;
use super::{Block, Combine, Distribution, Form, MAX_POINTS, PlanError, SweepPlan};

/// One point before it is built: (parameter index in its block, value), per set parameter.
pub(super) type Assignment = Vec<(usize, ParameterValue)>;

/// A block's points as parameter assignments, each made when it is asked for: what is held is the
/// parameters' value lists (a grid of 1000 by 1000 values holds 2000 values, not its 10^6
/// points); a zip and a Latin hypercube hold one value per point and parameter, their columns.
#[derive(Debug, Clone)]
pub(super) struct Assignments {
    lists: Vec<Vec<ParameterValue>>,
    how: How,
    len: usize,
}

#[derive(Debug, Clone, Copy)]
enum How {
    /// An odometer over the lists, the last digit turning fastest.
    Grid,
    /// Point k holds every list's k-th value (Zip and the Latin hypercube's columns).
    Columns,
    /// Each list alone, one after the other.
    OneAtATime,
}

impl Assignments {
    /// How many points the block has.
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Point `k` (< [`Self::len`]) of the block.
    pub(super) fn get(&self, k: usize) -> Assignment {
        match self.how {
            How::Grid => {
                let mut a = vec![(0, ParameterValue::Number(0.0)); self.lists.len()];
                let mut k = k;
                for (j, l) in self.lists.iter().enumerate().rev() {
                    a[j] = (j, l[k % l.len()].clone());
                    k /= l.len();
                }
                a
            }
            How::Columns => self
                .lists
                .iter()
                .enumerate()
                .map(|(j, c)| (j, c[k].clone()))
                .collect(),
            How::OneAtATime => {
                let mut k = k;
                for (j, l) in self.lists.iter().enumerate() {
                    if k < l.len() {
                        return vec![(j, l[k].clone())];
                    }
                    k -= l.len();
                }
                unreachable!("a point beyond the block's {} points", self.len)
            }
        }
    }
}

impl SweepPlan {
    /// A block's points as parameter assignments, in order, made when asked for.
    pub(super) fn assignments(&self, b: &Block) -> Result<Assignments, PlanError> {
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
        let out = match b.combine {
            Combine::Grid => {
                let mut n = 1usize;
                for p in ps {
                    n = n
                        .checked_mul(p.form.count())
                        .filter(|&n| n <= MAX_POINTS)
                        .ok_or_else(|| too_many(MAX_POINTS + 1))?;
                }
                let lists = ps.iter().map(|p| p.form.values()).collect();
                Assignments {
                    lists,
                    how: How::Grid,
                    len: n,
                }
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
                Assignments {
                    lists,
                    how: How::Columns,
                    len: n,
                }
            }
            Combine::OneAtATime => {
                let n: usize = ps.iter().map(|p| p.form.count()).sum();
                if n > MAX_POINTS {
                    return Err(too_many(n));
                }
                Assignments {
                    lists: ps.iter().map(|p| p.form.values()).collect(),
                    how: How::OneAtATime,
                    len: n,
                }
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
                Assignments {
                    lists,
                    how: How::Columns,
                    len: points,
                }
            }
        };
        Ok(out)
    }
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
