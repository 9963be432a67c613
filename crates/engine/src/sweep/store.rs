//! A sweep's output folder: `plan.json` (the expanded points), `parts/` (the result rows, one
//! file per finished chunk, written atomically as each chunk ends, so a killed sweep loses at
//! most the chunks still running) and `results.csv` (assembled from the parts).
//!
//! ```text
//! DIR/plan.json
//! DIR/parts/shard-K-of-N/chunk-000120.jsonl   one JSON row per line, first point index 120
//! DIR/results.csv
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};

use super::plan::PlanError;
use super::point::{ParameterValue, SweepPoint};
use super::shard::Shard;
use super::table::{ResultRow, results_csv};
use crate::files::{Existing, write_atomic};

/// A finished part file's extension; a part being written is a temporary file beside it (which
/// a killed sweep may leave behind, and nothing reads).
const PART_EXTENSION: &str = "jsonl";

/// One point as `plan.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedPoint {
    /// Its index in the expanded plan.
    pub index: usize,
    /// Its scene hash.
    pub hash: String,
    /// The swept parameters' values, in plan order.
    pub values: Vec<(String, ParameterValue)>,
}

/// `plan.json`: what the sweep is, so that any shard, a resumed run and `merge` agree on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// The plan file as it was named.
    pub plan: String,
    /// The swept parameters' scene paths, in plan order.
    pub parameters: Vec<String>,
    /// Every point of the expanded plan, by index.
    pub points: Vec<PlannedPoint>,
}

impl PlanRecord {
    /// The record of an expanded plan.
    pub fn new(plan: &Path, parameters: Vec<String>, points: &[SweepPoint]) -> Self {
        Self {
            plan: plan.display().to_string(),
            parameters,
            points: points.iter().map(PlannedPoint::of).collect(),
        }
    }

    /// The record of a plan's points as they come ([`crate::sweep::SweepPlan::stream`]), each
    /// point's scene dropped as soon as its entry is made; the first point that could not be
    /// built is the error.
    pub fn from_stream(
        plan: &Path,
        parameters: Vec<String>,
        points: impl IntoIterator<Item = Result<SweepPoint, PlanError>>,
    ) -> Result<Self, PlanError> {
        Ok(Self {
            plan: plan.display().to_string(),
            parameters,
            points: points
                .into_iter()
                .map(|p| p.map(|p| PlannedPoint::of(&p)))
                .collect::<Result<_, _>>()?,
        })
    }
}

impl PlannedPoint {
    fn of(p: &SweepPoint) -> Self {
        Self {
            index: p.index,
            hash: p.hash.clone(),
            values: p.values.clone(),
        }
    }
}

/// A sweep's output folder.
#[derive(Debug, Clone)]
pub struct SweepDir {
    /// The folder.
    pub path: PathBuf,
}

impl SweepDir {
    /// The folder at `path` (nothing is created until something is written).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }

    /// `DIR/plan.json`.
    pub fn plan_file(&self) -> PathBuf {
        self.path.join("plan.json")
    }

    /// `DIR/results.csv`.
    pub fn results_file(&self) -> PathBuf {
        self.path.join("results.csv")
    }

    fn parts_dir(&self) -> PathBuf {
        self.path.join("parts")
    }

    fn shard_dir(&self, shard: Shard) -> PathBuf {
        self.parts_dir()
            .join(format!("shard-{}-of-{}", shard.k, shard.n))
    }

    /// Whether the folder already holds results of this shard (its parts), which a new run must
    /// not mix with (the other shards of a shared folder are theirs to write).
    pub fn has_results_of(&self, shard: Shard) -> bool {
        std::fs::read_dir(self.shard_dir(shard)).is_ok_and(|mut d| {
            d.any(|e| e.is_ok_and(|e| e.path().extension().is_some_and(|x| x == PART_EXTENSION)))
        })
    }

    /// Writes `plan.json`; if the folder has one it must be the same plan (points and hashes),
    /// since parts of two plans must never mix.
    pub fn write_plan(&self, record: &PlanRecord) -> anyhow::Result<()> {
        if self.plan_file().exists() {
            let old = self.read_plan()?;
            if old.parameters != record.parameters || old.points != record.points {
                bail!(
                    "{} holds another plan's sweep ({}): use another --out folder",
                    self.path.display(),
                    old.plan
                );
            }
            return Ok(());
        }
        // Written as it is serialized: a large plan's record is not held twice.
        let written = write_atomic(&self.plan_file(), Existing::Refuse, |w| {
            serde_json::to_writer_pretty(&mut *w, record)?;
            w.write_all(b"\n")
        });
        match written {
            // Another shard of a shared folder wrote it first: it must be the same plan.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => self.write_plan(record),
            other => other.with_context(|| self.plan_file().display().to_string()),
        }
    }

    /// Reads `plan.json`.
    pub fn read_plan(&self) -> anyhow::Result<PlanRecord> {
        let file = self.plan_file();
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("{}: no sweep plan here", file.display()))?;
        serde_json::from_str(&text).with_context(|| format!("{}: not a sweep plan", file.display()))
    }

    /// Writes one finished chunk's rows as a part file (never over an existing one).
    pub fn write_part(&self, shard: Shard, rows: &[ResultRow]) -> anyhow::Result<PathBuf> {
        let first = rows.iter().map(|r| r.index).min().unwrap_or(0);
        let file = self
            .shard_dir(shard)
            .join(format!("chunk-{first:06}.jsonl"));
        let mut text = String::new();
        for r in rows {
            text.push_str(&serde_json::to_string(r)?);
            text.push('\n');
        }
        write_atomic(&file, Existing::Refuse, |w| w.write_all(text.as_bytes()))
            .with_context(|| file.display().to_string())?;
        Ok(file)
    }

    /// Every row in the folder's part files, in file order.
    pub fn read_rows(&self) -> anyhow::Result<Vec<ResultRow>> {
        let mut files = Vec::new();
        if self.parts_dir().exists() {
            for shard in sorted_entries(&self.parts_dir())? {
                if shard.is_dir() {
                    files.extend(
                        sorted_entries(&shard)?
                            .into_iter()
                            .filter(|f| f.extension().is_some_and(|e| e == PART_EXTENSION)),
                    );
                }
            }
        }
        let mut rows = Vec::new();
        for f in files {
            let text = std::fs::read_to_string(&f).with_context(|| f.display().to_string())?;
            for (n, line) in text.lines().enumerate() {
                rows.push(serde_json::from_str(line).with_context(|| {
                    format!("{}:{}: not a sweep result row", f.display(), n + 1)
                })?);
            }
        }
        Ok(rows)
    }

    /// Writes `results.csv` from rows (replacing the folder's previous one, which is derived
    /// from the parts and never the only copy of anything).
    pub fn write_results(&self, plan: &PlanRecord, rows: &[ResultRow]) -> anyhow::Result<PathBuf> {
        let csv = results_csv(&plan.parameters, rows)?;
        let file = self.results_file();
        write_atomic(&file, Existing::Replace, |w| w.write_all(csv.as_bytes()))
            .with_context(|| file.display().to_string())?;
        Ok(file)
    }
}

fn sorted_entries(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| dir.display().to_string())?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    v.sort();
    Ok(v)
}

/// What a set of rows lacks against its plan.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Coverage {
    /// Indices of the plan with no row.
    pub missing: Vec<usize>,
    /// Indices with more than one row.
    pub doubled: Vec<usize>,
    /// Rows whose index the plan does not have, or whose hash is not the plan's for that index.
    pub foreign: Vec<usize>,
}

impl Coverage {
    /// Whether every point is there exactly once, and nothing else.
    pub fn complete(&self) -> bool {
        self.missing.is_empty() && self.doubled.is_empty() && self.foreign.is_empty()
    }
}

/// Checks rows against the plan: every point exactly once, each with the plan's hash.
pub fn coverage(plan: &PlanRecord, rows: &[ResultRow]) -> Coverage {
    let mut seen: BTreeMap<usize, usize> = BTreeMap::new();
    let mut c = Coverage::default();
    for r in rows {
        match plan.points.get(r.index) {
            Some(p) if p.index == r.index && p.hash == r.hash => {
                *seen.entry(r.index).or_default() += 1
            }
            _ => c.foreign.push(r.index),
        }
    }
    for p in &plan.points {
        match seen.get(&p.index) {
            None => c.missing.push(p.index),
            Some(&n) if n > 1 => c.doubled.push(p.index),
            _ => {}
        }
    }
    c
}

/// Compact text of a list of indices: `0-4, 7, 9-10`.
pub fn index_ranges(indices: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let start = indices[i];
        let mut end = start;
        while i + 1 < indices.len() && indices[i + 1] == end + 1 {
            i += 1;
            end = indices[i];
        }
        out.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        i += 1;
    }
    out.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(n: usize) -> PlanRecord {
        PlanRecord {
            plan: "p.sweep.ron".into(),
            parameters: vec!["x".into()],
            points: (0..n)
                .map(|i| PlannedPoint {
                    index: i,
                    hash: format!("{i:016x}"),
                    values: vec![("x".into(), ParameterValue::Number(i as f64))],
                })
                .collect(),
        }
    }

    fn row(i: usize) -> ResultRow {
        ResultRow {
            index: i,
            hash: format!("{i:016x}"),
            values: vec![("x".into(), ParameterValue::Number(i as f64))],
            cells: vec![("y".into(), serde_json::json!(i as f64 * 2.0))],
            simulated_s: 1.0,
            wall_s: 0.1,
        }
    }

    #[test]
    fn coverage_names_what_is_missing_doubled_or_foreign() {
        let p = plan(6);
        let mut rows: Vec<ResultRow> = [0, 1, 1, 3, 5].into_iter().map(row).collect();
        rows.push(ResultRow {
            hash: "ffffffffffffffff".into(),
            ..row(4)
        });
        rows.push(row(9));
        let c = coverage(&p, &rows);
        assert_eq!(c.missing, [2, 4]);
        assert_eq!(c.doubled, [1]);
        assert_eq!(c.foreign, [4, 9]);
        assert!(!c.complete());
        assert_eq!(index_ranges(&[0, 1, 2, 5, 7, 8]), "0-2, 5, 7-8");
    }

    #[test]
    fn parts_round_trip_and_a_second_plan_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let d = SweepDir::new(dir.path().join("s"));
        let p = plan(4);
        d.write_plan(&p).unwrap();
        d.write_plan(&p).unwrap(); // the same plan again: fine
        assert!(d.write_plan(&plan(5)).is_err());
        let a = Shard::new(0, 2).unwrap();
        let b = Shard::new(1, 2).unwrap();
        d.write_part(a, &[row(0), row(2)]).unwrap();
        d.write_part(b, &[row(1), row(3)]).unwrap();
        // a part is never written twice
        assert!(d.write_part(a, &[row(0)]).is_err());
        let rows = d.read_rows().unwrap();
        assert!(coverage(&p, &rows).complete());
        assert_eq!(rows.len(), 4);
        let file = d.write_results(&p, &rows).unwrap();
        let text = std::fs::read_to_string(file).unwrap();
        assert!(
            text.starts_with("index,hash,x,y\n0,0000000000000000,0,0.0\n"),
            "{text}"
        );
    }
}
