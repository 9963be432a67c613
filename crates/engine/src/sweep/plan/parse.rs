//! Reading a plan file: its RON into the schema, each base scene and parameter checked (paths,
//! forms, types) and every block's combination tried, with errors at the plan's line and column.

use std::path::Path;

use serde_json::Value;

use super::super::paths::{self, Resolved};
use super::super::point::ParameterValue;
use super::super::text::{PlanText, Pos};
use super::expand::{set_value, show};
use super::{
    Block, Distribution, FORMS, Form, ParamFile, Parameter, PlanError, PlanFile, SweepPlan,
};
use crate::scene::{Scene, load_scene, parse_scene, ron_options};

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
