//! Expanding a plan into its points, one at a time: each assignment set into the block's base
//! scene, the scene validated, and the point's CSV values and hash.

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value;

use super::super::paths::{self, SceneProblem};
use super::super::point::{ParameterValue, SweepPoint, scene_hash};
use super::combine::{Assignment, Assignments};
use super::{Block, Parameter, PlanError, SweepPlan};
use crate::scene::TireSpec;

/// A value as the plan writes it.
pub(in crate::sweep) fn show(v: &ParameterValue) -> String {
    match v {
        ParameterValue::Number(x) => x.to_string(),
        ParameterValue::Text(s) => format!("{s:?}"),
    }
}

/// The scene fields that name a tire file: the shared one and each axle's own.
const TIRE_FILE_FIELDS: [&[&str]; 3] = [
    &["tire", "file"],
    &["tire", "front", "file"],
    &["tire", "rear", "file"],
];

/// Whether a parameter's resolved path is `field`.
fn is_field(path: &[String], field: &[&str]) -> bool {
    path.iter().map(String::as_str).eq(field.iter().copied())
}

/// Whether a parameter's resolved path names a tire file.
fn is_tire_file(path: &[String]) -> bool {
    TIRE_FILE_FIELDS.iter().any(|f| is_field(path, f))
}

/// Sets a parameter's value in a scene tree: a relative tire file (shared or an axle's own) is
/// taken relative to the plan's folder, like a tire file of an inline base.
pub(super) fn set_value(
    tree: &mut Value,
    p: &Parameter,
    v: &ParameterValue,
    dir: &Path,
) -> Result<(), String> {
    let json = match v {
        ParameterValue::Number(x) => Value::Number(
            serde_json::Number::from_f64(*x).ok_or_else(|| format!("{x} is not finite"))?,
        ),
        ParameterValue::Text(s) if is_tire_file(&p.resolved.0) && Path::new(s).is_relative() => {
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

/// A plan's points, each built (its scene set, validated and hashed) when the iterator is asked
/// for it, so that what is held does not grow with the plan ([`SweepPlan::stream`]): the plan,
/// the current block's value lists and the tire files already checked. After an error it ends.
#[derive(Debug)]
pub struct PointStream<'a> {
    plan: &'a SweepPlan,
    /// The next block to start.
    next_block: usize,
    /// The block being expanded: its number, its assignments, its base's cells and the next
    /// assignment to build.
    current: Option<(usize, Assignments, Vec<ParameterValue>, usize)>,
    /// The next point's index (the points kept so far).
    index: usize,
    /// Each swept tire file's check, once.
    tires: HashMap<String, Result<(), String>>,
    ended: bool,
}

impl Iterator for PointStream<'_> {
    type Item = Result<SweepPoint, PlanError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.ended {
            let Some((bi, assignments, base_cells, k)) = &mut self.current else {
                let Some(b) = self.plan.blocks.get(self.next_block) else {
                    self.ended = true;
                    break;
                };
                match self.plan.assignments(b) {
                    Ok(a) => {
                        let cells = self.plan.base_cells(b);
                        self.current = Some((self.next_block, a, cells, 0));
                    }
                    Err(e) => {
                        self.ended = true;
                        return Some(Err(e));
                    }
                }
                self.next_block += 1;
                continue;
            };
            if *k == assignments.len() {
                self.current = None;
                continue;
            }
            let a = assignments.get(*k);
            *k += 1;
            let b = &self.plan.blocks[*bi];
            match self
                .plan
                .build(b, base_cells, &a, self.index, &mut self.tires)
            {
                Ok(Some(point)) => {
                    self.index += 1;
                    return Some(Ok(point));
                }
                Ok(None) => {}
                Err(e) => {
                    self.ended = true;
                    return Some(Err(e));
                }
            }
        }
        None
    }
}

impl SweepPlan {
    /// Expands the plan deterministically: the same plan file gives the same points (index,
    /// values, scene, hash) on every machine. Each point's scene is validated like a scene
    /// file (`crate::scene` validation) and an invalid one is a PlanError naming the point
    /// index, the parameter and the value. All the points at once: [`SweepPlan::stream`] gives
    /// the same points one at a time.
    pub fn points(&self) -> Result<Vec<SweepPoint>, PlanError> {
        self.stream().collect()
    }

    /// The points of [`SweepPlan::points`], in the same order, each built when it is asked for:
    /// a plan of 10^6 points need not hold 10^6 scenes. A point that cannot be built is the
    /// last item, its error.
    pub fn stream(&self) -> PointStream<'_> {
        PointStream {
            plan: self,
            next_block: 0,
            current: None,
            index: 0,
            tires: HashMap::new(),
            ended: false,
        }
    }

    /// Each column as the block's base has it.
    fn base_cells(&self, b: &Block) -> Vec<ParameterValue> {
        self.columns
            .iter()
            .map(|(w, _)| {
                cell(
                    paths::resolve(&b.tree, w)
                        .ok()
                        .and_then(|r| paths::get(&b.tree, &r)),
                )
            })
            .collect()
    }

    /// The point of assignment `a` of block `b`, with this index; `None` when it is invalid and
    /// the plan skips invalid points.
    fn build(
        &self,
        b: &Block,
        base_cells: &[ParameterValue],
        a: &Assignment,
        index: usize,
        tires: &mut HashMap<String, Result<(), String>>,
    ) -> Result<Option<SweepPoint>, PlanError> {
        let dir = self.path.parent().unwrap_or(Path::new(""));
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
            Err(SceneProblem::Range { .. }) if self.skip_invalid => return Ok(None),
            Err(problem) => return Err(self.point_error(b, a, index, problem)),
        };
        // Each tire file the point names anew (shared or an axle's own) is read once, so a bad
        // one is refused at its parameter before any run.
        let named = [
            (&scene.tire.file, &b.base.tire.file),
            (&scene.tire.front.file, &b.base.tire.front.file),
            (&scene.tire.rear.file, &b.base.tire.rear.file),
        ];
        for (field, (file, base_file)) in TIRE_FILE_FIELDS.iter().zip(named) {
            let Some(f) = file.as_ref().filter(|_| file != base_file) else {
                continue;
            };
            let ok = tires.entry(f.clone()).or_insert_with(|| {
                let spec = TireSpec {
                    file: Some(f.clone()),
                    ..TireSpec::default()
                };
                spec.coefficients().map(|_| ()).map_err(|e| e.to_string())
            });
            if let Err(e) = ok {
                let (j, v) = a
                    .iter()
                    .find(|(j, _)| is_field(&b.parameters[*j].resolved.0, field))
                    .unwrap_or(&a[0]);
                let p = &b.parameters[*j];
                return Err(self.err(
                    p.value_pos(v),
                    &p.written,
                    format!("point {index}: {} = {}: {e}", p.written, show(v)),
                    "a readable MF-Tyre 5.x property file (.tir), relative to the plan file",
                ));
            }
        }
        let mut values: Vec<(String, ParameterValue)> = self
            .columns
            .iter()
            .zip(base_cells)
            .map(|((w, _), c)| (w.clone(), c.clone()))
            .collect();
        for (j, v) in a {
            values[b.parameters[*j].column].1 = v.clone();
        }
        Ok(Some(SweepPoint {
            index,
            values,
            hash: scene_hash(&scene),
            scene,
        }))
    }

    /// The error for a point whose scene is not usable, at the parameter it is about.
    fn point_error(
        &self,
        b: &Block,
        a: &Assignment,
        index: usize,
        problem: SceneProblem,
    ) -> PlanError {
        let (field, message, allowed) = problem.into_parts();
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
