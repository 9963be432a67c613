//! Sweep plan files (`*.sweep.ron`): reading, validating and expanding them into points.
//!
//! The format is described in the `sweep` module's documentation.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;

use super::draws::{SplitMix64, normal_quantile};
use super::paths::{self, Resolved, SceneProblem};
use super::point::{ParameterValue, SweepPoint, scene_hash};
use super::text::{PlanText, Pos};
use crate::scene::{Scene, load_scene, parse_scene, ron_options};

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

/// Reads and validates a plan file.
pub fn load_plan(path: &Path) -> Result<SweepPlan, PlanError> {
    let text = crate::files::read_text(path).map_err(|e| PlanError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        field: "<file>".to_string(),
        message: format!("cannot read the plan file: {e}"),
        allowed: String::new(),
    })?;
    parse_plan(&text, path)
}

/// Parses and validates plan text; `path_for_messages` names it in errors, and its folder is the
/// one a relative base scene or tire file is found in.
pub fn parse_plan(text: &str, path_for_messages: &Path) -> Result<SweepPlan, PlanError> {
    crate::scene::text_size(text, path_for_messages)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    Parser {
        text: PlanText::new(text),
        path: path_for_messages,
        dir: path_for_messages.parent().unwrap_or(Path::new("")),
    }
    .parse()
}

struct Parser<'a> {
    text: PlanText,
    path: &'a Path,
    dir: &'a Path,
}

impl Parser<'_> {
    fn err(&self, at: Pos, field: &str, message: String, allowed: impl Into<String>) -> PlanError {
        PlanError {
            path: self.path.to_path_buf(),
            line: at.line,
            column: at.col,
            field: field.to_string(),
            message,
            allowed: allowed.into(),
        }
    }

    fn parse(self) -> Result<SweepPlan, PlanError> {
        let file: PlanFile = ron_options().from_str(&self.text.blanked).map_err(|e| {
            let at = Pos {
                line: e.span.start.line,
                col: e.span.start.col,
            };
            let mut field = self.text.fields_before(at);
            let mut message = e.code.to_string();
            if let ron::Error::NoSuchStructField { found, .. } = &e.code {
                field = format!("{field}.{found}");
                message = format!("unknown field `{found}`");
            }
            let allowed = match &e.code {
                ron::Error::NoSuchStructField { expected, .. } => expected.join(", "),
                ron::Error::NoSuchEnumVariant { expected, .. } => expected.join(", "),
                ron::Error::Message(m) if m.contains("untagged enum ParameterValue") => {
                    "a number or a string in double quotes".to_string()
                }
                ron::Error::ExpectedDifferentStructName { .. } => "Sweep( ... )".to_string(),
                ron::Error::ExpectedComma => {
                    "`,` between entries, or the closing bracket".to_string()
                }
                ron::Error::ExpectedArrayEnd => "`,` or `]`".to_string(),
                ron::Error::ExpectedStructLikeEnd => "`,` or `)`".to_string(),
                ron::Error::Eof => {
                    "the rest of the plan: check for a missing `)` or `]`".to_string()
                }
                ron::Error::ExpectedFloat => "a number, e.g. 1.5".to_string(),
                ron::Error::ExpectedInteger => "an integer, e.g. 10".to_string(),
                _ => String::new(),
            };
            let field = if field.is_empty() {
                "<file>".to_string()
            } else {
                field
            };
            self.err(at, &field, message, allowed)
        })?;

        let bases = self.text.base_fields();
        let top_base_at = bases.iter().find(|(_, d)| *d == 1).map(|(i, _)| *i);
        let top = match (&file.base, top_base_at) {
            (Some(v), Some(i)) => Some(self.base(v, i)?),
            _ => None,
        };
        let path_at = self.text.parameter_paths();
        let mut next_path = path_at.iter().copied();
        let mut blocks = Vec::new();
        let start = Pos { line: 1, col: 1 };
        match (file.parameters.is_empty(), file.blocks.is_empty()) {
            (false, true) => {
                let base = top.clone().ok_or_else(|| {
                    self.err(
                        start,
                        "base",
                        "the plan has no `base` scene".to_string(),
                        "base: \"FILE.ron\" or base: Scene(...)",
                    )
                })?;
                blocks.push((
                    base,
                    file.parameters,
                    file.combine.unwrap_or_default(),
                    None,
                ));
            }
            (true, false) => {
                if file.combine.is_some() {
                    return Err(self.err(
                        start,
                        "combine",
                        "with `blocks`, each block has its own `combine`".to_string(),
                        "combine inside each block",
                    ));
                }
                let mut block_bases = bases.iter().filter(|(_, d)| *d == 3).map(|(i, _)| *i);
                for b in file.blocks {
                    let base = match &b.base {
                        Some(v) => {
                            let i = block_bases.next().unwrap_or(0);
                            self.base(v, i)?
                        }
                        None => top.clone().ok_or_else(|| {
                            self.err(
                                start,
                                "blocks.base",
                                "this block has no `base` and the plan none".to_string(),
                                "base: \"FILE.ron\" or base: Scene(...), in the plan or the block",
                            )
                        })?,
                    };
                    blocks.push((base, b.parameters, b.combine, Some(())));
                }
            }
            (true, true) => {
                return Err(self.err(
                    start,
                    "parameters",
                    "the plan varies nothing".to_string(),
                    "parameters: [(path: \"...\", values: [...])], or blocks: [...]",
                ));
            }
            (false, false) => {
                return Err(self.err(
                    start,
                    "blocks",
                    "the plan gives both `parameters` and `blocks`".to_string(),
                    "one of them",
                ));
            }
        }

        let mut columns: Vec<(String, Resolved)> = Vec::new();
        let mut out = Vec::new();
        for (base, params, combine, _) in blocks {
            if params.is_empty() {
                return Err(self.err(
                    start,
                    "blocks.parameters",
                    "a block varies nothing".to_string(),
                    "at least one parameter in each block",
                ));
            }
            let tree = paths::tree(&base);
            let mut parameters: Vec<Parameter> = Vec::new();
            for p in params {
                let i = next_path.next().unwrap_or(0);
                let at = self.text.at(i);
                // An empty path has no field to name: the error is about the plan's own field.
                let field = if p.path.is_empty() {
                    "parameters.path"
                } else {
                    &p.path
                };
                let resolved = paths::resolve(&tree, &p.path)
                    .map_err(|e| self.err(at, field, e.message, e.allowed))?;
                if let Some(q) = parameters.iter().find(|q| q.resolved == resolved) {
                    return Err(self.err(
                        at,
                        &p.path,
                        format!(
                            "the block varies this field twice (also as `{}`)",
                            q.written
                        ),
                        "each field once in a block",
                    ));
                }
                let (form, form_name) = self.form(&p, at)?;
                let value_at: Vec<Pos> = match &form {
                    Form::Values(v) => (0..v.len())
                        .map(|k| self.text.at(self.text.form_at(i, "values", Some(k))))
                        .collect(),
                    _ => vec![self.text.at(self.text.form_at(i, form_name, None))],
                };
                let column = match columns.iter().position(|(_, r)| *r == resolved) {
                    Some(c) => c,
                    None => {
                        columns.push((p.path.clone(), resolved.clone()));
                        columns.len() - 1
                    }
                };
                let param = Parameter {
                    written: p.path,
                    resolved,
                    form,
                    at,
                    value_at,
                    column,
                };
                self.check_types(&tree, &param)?;
                parameters.push(param);
            }
            let at = parameters.first().map_or(start, |p| p.at);
            out.push(Block {
                base,
                tree,
                parameters,
                combine,
                at,
            });
        }
        let plan = SweepPlan {
            path: self.path.to_path_buf(),
            base: out.first().map(|b| b.base.clone()).unwrap_or_default(),
            blocks: out,
            columns,
            skip_invalid: file.skip_invalid,
        };
        // The combination's own rules (equal lengths, counts) and the size, before anything runs.
        for b in &plan.blocks {
            plan.assignments(b)?;
        }
        Ok(plan)
    }

    /// The base scene written after the `base` field at character `field`.
    fn base(&self, v: &ron::Value, field: usize) -> Result<Scene, PlanError> {
        let at = self.text.at(field);
        if let Some(inline) = self.text.inline_base(field) {
            let mut scene = parse_scene(&inline.text, self.path).map_err(|e| {
                // Positions inside the inline text, moved to the plan's.
                let (line, column) = if e.line <= 1 {
                    (
                        inline.start.line,
                        inline.start.col + e.column.saturating_sub(1),
                    )
                } else {
                    (inline.start.line + e.line - 1, e.column)
                };
                PlanError {
                    path: self.path.to_path_buf(),
                    line,
                    column,
                    field: format!("base.{}", e.field),
                    message: e.message,
                    allowed: e.allowed,
                }
            })?;
            if let Some(f) = &scene.tire.file
                && Path::new(f).is_relative()
            {
                scene.tire.file = Some(self.dir.join(f).display().to_string());
            }
            if let Err(e) = scene.tire.coefficients() {
                return Err(self.err(
                    at,
                    "base.tire.file",
                    e.to_string(),
                    "a readable MF-Tyre 5.x property file (.tir), relative to the plan file",
                ));
            }
            return Ok(scene);
        }
        let ron::Value::String(file) = v else {
            return Err(self.err(
                at,
                "base",
                "the base is neither a file name nor a scene".to_string(),
                "base: \"FILE.ron\" (relative to the plan file) or base: Scene(...)",
            ));
        };
        load_scene(&self.dir.join(file)).map_err(|e| {
            self.err(
                at,
                "base",
                format!("the base scene does not load: {e}"),
                String::new(),
            )
        })
    }

    fn form(&self, p: &ParamFile, at: Pos) -> Result<(Form, &'static str), PlanError> {
        let given: Vec<&str> = [
            p.values.as_ref().map(|_| "values"),
            p.linear.map(|_| "linear"),
            p.log.map(|_| "log"),
            p.random.map(|_| "random"),
        ]
        .into_iter()
        .flatten()
        .collect();
        if given.len() != 1 {
            let msg = if given.is_empty() {
                "the parameter gives no values".to_string()
            } else {
                format!(
                    "the parameter gives {} forms ({}); it takes one",
                    given.len(),
                    given.join(", ")
                )
            };
            return Err(self.err(at, &p.path, msg, FORMS));
        }
        let bad = |what: String, allowed: &str| Err(self.err(at, &p.path, what, allowed));
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        if let Some(v) = &p.values {
            if v.is_empty() {
                return bad("the values list is empty".to_string(), "at least one value");
            }
            if let Some(x) = v
                .iter()
                .find(|x| matches!(x, ParameterValue::Number(n) if !n.is_finite()))
            {
                return bad(format!("the value {x} is not finite"), "finite numbers");
            }
            return Ok((Form::Values(v.clone()), "values"));
        }
        if let Some((a, b, n)) = p.linear {
            if !finite(&[a, b]) || n == 0 {
                return bad(
                    format!("linear: ({a}, {b}, {n}) is not a range"),
                    "linear: (from, to, count), finite ends, count >= 1",
                );
            }
            return Ok((Form::Linear(a, b, n), "linear"));
        }
        if let Some((a, b, n)) = p.log {
            if !finite(&[a, b]) || a <= 0.0 || b <= 0.0 || n == 0 {
                return bad(
                    format!("log: ({a}, {b}, {n}) is not a logarithmic range"),
                    "log: (from, to, count), 0 < from, 0 < to, count >= 1",
                );
            }
            return Ok((Form::Log(a, b, n), "log"));
        }
        let r = p.random.expect("one form is given");
        let ok = match r.distribution {
            Distribution::Uniform(lo, hi) => finite(&[lo, hi]) && lo < hi,
            Distribution::Normal(m, sd) => finite(&[m, sd]) && sd > 0.0,
            Distribution::LogUniform(lo, hi) => finite(&[lo, hi]) && 0.0 < lo && lo < hi,
        };
        if !ok || r.count == 0 {
            return bad(
                format!(
                    "random: {:?} with count {} cannot be drawn",
                    r.distribution, r.count
                ),
                "Uniform(lo, hi) with lo < hi, Normal(mean, sd) with sd > 0, LogUniform(lo, hi) with 0 < lo < hi; count >= 1",
            );
        }
        Ok((Form::Random(r.distribution, r.count, r.seed), "random"))
    }

    /// Each written value, set alone into the base, must have the field's type (the schema's
    /// reader judges); ranges are judged per point, where the other parameters are set too.
    fn check_types(&self, tree: &Value, p: &Parameter) -> Result<(), PlanError> {
        let Form::Values(values) = &p.form else {
            // Ranges and draws are numbers: one check covers them all.
            let mut t = tree.clone();
            return match set_value(&mut t, p, &ParameterValue::Number(1.0), self.dir)
                .and_then(|()| paths::to_scene(&t).map(|_| ()))
            {
                Err(e) => Err(self.err(
                    p.at,
                    &p.written,
                    format!("the field does not take a number: {e}"),
                    String::new(),
                )),
                Ok(()) => Ok(()),
            };
        };
        for (k, v) in values.iter().enumerate() {
            let mut t = tree.clone();
            if let Err(e) =
                set_value(&mut t, p, v, self.dir).and_then(|()| paths::to_scene(&t).map(|_| ()))
            {
                return Err(self.err(
                    p.value_at[k],
                    &p.written,
                    format!("the value {} does not fit the field: {e}", show(v)),
                    String::new(),
                ));
            }
        }
        Ok(())
    }
}

/// A value as the plan writes it.
fn show(v: &ParameterValue) -> String {
    match v {
        ParameterValue::Number(x) => x.to_string(),
        ParameterValue::Text(s) => format!("{s:?}"),
    }
}

/// Sets a parameter's value in a scene tree: a relative tire file is taken relative to the plan's
/// folder, like a tire file of an inline base.
fn set_value(
    tree: &mut Value,
    p: &Parameter,
    v: &ParameterValue,
    dir: &Path,
) -> Result<(), String> {
    let json = match v {
        ParameterValue::Number(x) => Value::Number(
            serde_json::Number::from_f64(*x).ok_or_else(|| format!("{x} is not finite"))?,
        ),
        ParameterValue::Text(s)
            if p.resolved.0 == ["tire", "file"] && Path::new(s).is_relative() =>
        {
            Value::String(dir.join(s).display().to_string())
        }
        ParameterValue::Text(s) => Value::String(s.clone()),
    };
    paths::set(tree, &p.resolved, json)
}

/// A scene tree's value as a CSV cell: a number, a text, or empty (no such field, or `None`).
fn cell(v: Option<&Value>) -> ParameterValue {
    match v {
        Some(Value::Number(n)) => n.as_f64().map_or_else(
            || ParameterValue::Text(n.to_string()),
            ParameterValue::Number,
        ),
        Some(Value::String(s)) => ParameterValue::Text(s.clone()),
        Some(Value::Null) | None => ParameterValue::Text(String::new()),
        Some(other) => ParameterValue::Text(other.to_string()),
    }
}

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
fn quantile(d: Distribution, u: f64) -> f64 {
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
    fn values(&self) -> Vec<ParameterValue> {
        let nums = |v: Vec<f64>| v.into_iter().map(ParameterValue::Number).collect();
        match self {
            Form::Values(v) => v.clone(),
            Form::Linear(a, b, n) => nums(linear(*a, *b, *n)),
            Form::Log(a, b, n) => nums(logarithmic(*a, *b, *n)),
            Form::Random(d, n, s) => nums(draws(*d, *n, *s)),
        }
    }

    fn count(&self) -> usize {
        match self {
            Form::Values(v) => v.len(),
            Form::Linear(_, _, n) | Form::Log(_, _, n) | Form::Random(_, n, _) => *n,
        }
    }
}

/// One point before it is built: (parameter index in its block, value), per set parameter.
type Assignment = Vec<(usize, ParameterValue)>;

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

    /// A block's points as parameter assignments, in order.
    fn assignments(&self, b: &Block) -> Result<Vec<Assignment>, PlanError> {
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

    /// Expands the plan deterministically: the same plan file gives the same points (index,
    /// values, scene, hash) on every machine. Each point's scene is validated like a scene
    /// file (`crate::scene` validation) and an invalid one is a PlanError naming the point
    /// index, the parameter and the value.
    pub fn points(&self) -> Result<Vec<SweepPoint>, PlanError> {
        let dir = self.path.parent().unwrap_or(Path::new(""));
        let mut out = Vec::new();
        let mut tires: HashMap<String, Result<(), String>> = HashMap::new();
        for b in &self.blocks {
            // Each column as the block's base has it.
            let base_cells: Vec<ParameterValue> = self
                .columns
                .iter()
                .map(|(w, _)| {
                    cell(
                        paths::resolve(&b.tree, w)
                            .ok()
                            .and_then(|r| paths::get(&b.tree, &r)),
                    )
                })
                .collect();
            for a in self.assignments(b)? {
                let index = out.len();
                let mut tree = b.tree.clone();
                // The driveline's kind first: it resets the driveline's other fields.
                let mut order: Vec<&(usize, ParameterValue)> = a.iter().collect();
                order.sort_by_key(|(j, _)| !b.parameters[*j].resolved.is_driveline_kind());
                for (j, v) in order {
                    let p = &b.parameters[*j];
                    set_value(&mut tree, p, v, dir).map_err(|e| {
                        self.err(
                            p.value_pos(v),
                            &p.written,
                            format!("point {index}: {} = {}: {e}", p.written, show(v)),
                            String::new(),
                        )
                    })?;
                }
                let scene = match paths::to_valid_scene(&tree) {
                    Ok(s) => s,
                    Err(SceneProblem::Range { .. }) if self.skip_invalid => continue,
                    Err(problem) => return Err(self.point_error(b, &a, index, problem)),
                };
                if let Some(f) = &scene.tire.file
                    && scene.tire.file != b.base.tire.file
                {
                    let ok = tires.entry(f.clone()).or_insert_with(|| {
                        scene
                            .tire
                            .coefficients()
                            .map(|_| ())
                            .map_err(|e| e.to_string())
                    });
                    if let Err(e) = ok {
                        let (j, v) = a
                            .iter()
                            .find(|(j, _)| b.parameters[*j].resolved.0 == ["tire", "file"])
                            .unwrap_or(&a[0]);
                        let p = &b.parameters[*j];
                        return Err(self.err(p.value_pos(v), &p.written, format!("point {index}: {} = {}: {e}", p.written, show(v)), "a readable MF-Tyre 5.x property file (.tir), relative to the plan file"));
                    }
                }
                let mut values: Vec<(String, ParameterValue)> = self
                    .columns
                    .iter()
                    .zip(&base_cells)
                    .map(|((w, _), c)| (w.clone(), c.clone()))
                    .collect();
                for (j, v) in &a {
                    values[b.parameters[*j].column].1 = v.clone();
                }
                out.push(SweepPoint {
                    index,
                    values,
                    hash: scene_hash(&scene),
                    scene,
                });
            }
        }
        Ok(out)
    }

    /// The error for a point whose scene is not usable, at the parameter it is about.
    fn point_error(
        &self,
        b: &Block,
        a: &Assignment,
        index: usize,
        problem: SceneProblem,
    ) -> PlanError {
        let (field, message, allowed) = match problem {
            SceneProblem::Type(m) => (String::new(), m, String::new()),
            SceneProblem::Range {
                field,
                message,
                allowed,
            } => (field, message, allowed),
        };
        // The parameter the field is about: the same field, or one containing it or within it.
        let (j, v) = a
            .iter()
            .find(|(j, _)| b.parameters[*j].resolved.dotted() == field)
            .or_else(|| {
                a.iter().find(|(j, _)| {
                    let d = b.parameters[*j].resolved.dotted();
                    !field.is_empty() && (field.starts_with(&d) || d.starts_with(&field))
                })
            })
            .or_else(|| {
                a.iter().rev().find(|(j, _)| {
                    b.parameters[*j].resolved.0.first()
                        == field.split('.').next().map(str::to_string).as_ref()
                })
            })
            .unwrap_or(&a[0]);
        let p = &b.parameters[*j];
        let all = a
            .iter()
            .map(|(j, v)| format!("{} = {}", b.parameters[*j].written, show(v)))
            .collect::<Vec<_>>()
            .join(", ");
        let about = if field.is_empty() {
            String::new()
        } else {
            format!(", field {field}")
        };
        let at = p.value_pos(v);
        self.err(
            at,
            &p.written,
            format!("point {index} ({all}) is not a valid scene{about}: {message}"),
            if allowed.is_empty() {
                "skip_invalid: true leaves such points out".to_string()
            } else {
                allowed
            },
        )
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
