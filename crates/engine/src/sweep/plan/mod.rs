//! Sweep plan files (`*.sweep.ron`): reading, validating and expanding them into points.
//!
//! The format is described in the `sweep` module's documentation.
//!
//! Split by job: the schema (the file's types as read, and the validated plan's) is here;
//! `parse` reads and validates a plan file, `values` gives a parameter's values, `combine`
//! combines a block's parameters into the points' assignments, `expand` builds and validates each
//! point's scene.

mod combine;
mod expand;
mod parse;
mod values;

pub use expand::PointStream;
pub(super) use expand::show;
pub use parse::{load_plan, parse_plan};

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;

use super::paths::Resolved;
use super::point::ParameterValue;
use super::text::Pos;
use crate::scene::Scene;

/// The most points a plan may expand to: beyond this, a plan is almost surely a mistake (a
/// million points of a 5 s scene are a few core-weeks).
pub const MAX_POINTS: usize = 1_000_000;

/// A parsed, validated plan.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    path: PathBuf,
    base: Scene,
    blocks: Vec<Block>,
    /// The CSV's columns: the written path and its resolved form, first appearance first.
    columns: Vec<(String, Resolved)>,
    skip_invalid: bool,
}

/// What is wrong with a plan: where (the plan file, 1-based line and column; 0:0 when the file
/// could not be read), which field (a scene path of a parameter, or the plan's own field such as
/// `parameters.linear`, or `<file>`), what is wrong and what is allowed. The same type, and so the
/// same one-line form, as a scene file's error: a plan is read and reported like a scene.
pub type PlanError = crate::scene::SceneError;

/// A random distribution of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum Distribution {
    /// Uniform on [lo, hi).
    Uniform(f64, f64),
    /// Normal with this mean and standard deviation (> 0).
    Normal(f64, f64),
    /// Log-uniform on [lo, hi), 0 < lo < hi: uniform in the logarithm.
    LogUniform(f64, f64),
}

/// How a plan's parameters combine into points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum Combine {
    /// Full factorial, the last parameter fastest.
    #[default]
    Grid,
    /// The i-th values together; all lists the same length.
    Zip,
    /// Each parameter alone, the others at the base's value.
    OneAtATime,
    /// A Latin hypercube of `points` points.
    LatinHypercube {
        /// The number of points (and of strata per parameter).
        points: usize,
        /// The permutations' and draws' seed.
        seed: u64,
    },
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Sweep", deny_unknown_fields)]
struct PlanFile {
    base: Option<ron::Value>,
    #[serde(default)]
    parameters: Vec<ParamFile>,
    combine: Option<Combine>,
    #[serde(default)]
    blocks: Vec<BlockFile>,
    #[serde(default)]
    skip_invalid: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BlockFile {
    base: Option<ron::Value>,
    parameters: Vec<ParamFile>,
    #[serde(default)]
    combine: Combine,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamFile {
    path: String,
    values: Option<Vec<ParameterValue>>,
    linear: Option<(f64, f64, usize)>,
    log: Option<(f64, f64, usize)>,
    random: Option<RandomFile>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct RandomFile {
    distribution: Distribution,
    count: usize,
    seed: u64,
}

/// How a parameter gives its values.
#[derive(Debug, Clone, PartialEq)]
enum Form {
    Values(Vec<ParameterValue>),
    Linear(f64, f64, usize),
    Log(f64, f64, usize),
    Random(Distribution, usize, u64),
}

const FORMS: &str = "values: [...], linear: (from, to, count), log: (from, to, count), \
                     random: (distribution: Uniform(lo, hi) | Normal(mean, sd) | LogUniform(lo, hi), count: N, seed: S)";

#[derive(Debug, Clone)]
struct Parameter {
    written: String,
    resolved: Resolved,
    form: Form,
    /// Where its `path` string is written.
    at: Pos,
    /// Where each of its form's values is written (the form's field for ranges).
    value_at: Vec<Pos>,
    /// Its column in the CSV.
    column: usize,
}

impl Parameter {
    /// Where value `v` of the parameter is written: its element of a `values` list, else the
    /// range's or draws' form.
    fn value_pos(&self, v: &ParameterValue) -> Pos {
        match &self.form {
            Form::Values(vals) => vals
                .iter()
                .position(|x| x == v)
                .map_or(self.at, |k| self.value_at[k]),
            _ => self.value_at.first().copied().unwrap_or(self.at),
        }
    }
}

#[derive(Debug, Clone)]
struct Block {
    base: Scene,
    tree: Value,
    parameters: Vec<Parameter>,
    combine: Combine,
    /// Where the block's `combine` (or its first parameter) is written.
    at: Pos,
}

impl SweepPlan {
    /// The plan file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The base scene (the first block's, with `blocks`).
    pub fn base(&self) -> &Scene {
        &self.base
    }

    /// The swept parameters' scene paths, in plan order (the CSV's parameter columns).
    pub fn parameter_paths(&self) -> Vec<String> {
        self.columns.iter().map(|(w, _)| w.clone()).collect()
    }

    fn err(&self, at: Pos, field: &str, message: String, allowed: impl Into<String>) -> PlanError {
        PlanError {
            path: self.path.clone(),
            line: at.line,
            column: at.col,
            field: field.to_string(),
            message,
            allowed: allowed.into(),
        }
    }
}
