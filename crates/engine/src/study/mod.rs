//! The paper's studies: each one runs, reports a table (ours beside the paper's where the digest
//! gives a value), returns its JSON and writes its CSV and PNG files. The vehicle studies take their
//! cases from `scenes/paper/` ([`paper_scene`]), the one home of the paper's setup.

mod actuation;
mod cornering;
mod fig5;
mod paper_scenes;
mod sa_od;
mod table3;
mod table4;
mod vehicle_runs;

use std::path::{Path, PathBuf};

pub use paper_scenes::{PAPER_SCENES, paper_scene};

use crate::driveline::RavRatios;
use crate::driveline::{ConfigAnalysis, analyse_all, format_table1};
use crate::files::{Existing, write_atomic};

/// What a study produced.
pub struct StudyOutput {
    /// The study's name.
    pub name: &'static str,
    /// Its result as JSON (a table is an array of rows).
    pub json: serde_json::Value,
    /// Its report as text, ours beside the paper's values.
    pub report: String,
    /// The files it wrote.
    pub files: Vec<PathBuf>,
}

/// One study `tvdsim paper` knows: its name, a line saying what it is, and how to run it.
pub struct Study {
    /// The name `--study` takes.
    pub name: &'static str,
    /// What it computes, in one line.
    pub about: &'static str,
    run: fn(&Path) -> anyhow::Result<StudyOutput>,
}

/// Every study, in the order `tvdsim paper` runs and lists them: the one list, for the listing,
/// the check of a name and the dispatch alike.
pub const STUDIES: &[Study] = &[
    Study {
        name: "table1",
        about: "the twelve Ravigneaux arrangements and their lever-derived TVD verdicts",
        run: |_| {
            let ratios = RavRatios::PAPER;
            let rows: Vec<_> = analyse_all(&ratios)
                .iter()
                .map(ConfigAnalysis::to_json)
                .collect();
            Ok(StudyOutput {
                name: "table1",
                json: serde_json::Value::Array(rows),
                report: format_table1(&ratios),
                files: vec![],
            })
        },
    },
    Study {
        name: "fig5",
        about: "equation (7) under the Table 2 torques, each brake from 1 s to 2 s",
        run: |out| {
            let cases = fig5::run();
            finish(
                "fig5",
                &cases,
                out,
                fig5::write_outputs,
                fig5::to_json,
                fig5::format_report,
            )
        },
    },
    Study {
        name: "sa_od",
        about: "SA vs OD on the 5 degree turn: rear tire speeds, traction, loads, tracks",
        run: |out| {
            let runs = sa_od::run()?;
            finish(
                "sa_od",
                &runs[..],
                out,
                sa_od::write_outputs,
                sa_od::to_json,
                sa_od::format_report,
            )
        },
    },
    Study {
        name: "actuation",
        about: "SPC-TVD and Rav-TVD: no / first / second actuator, no steer and 5 degrees",
        run: |out| {
            let cases = actuation::run()?;
            finish(
                "actuation",
                &cases[..],
                out,
                actuation::write_outputs,
                actuation::to_json,
                actuation::format_report,
            )
        },
    },
    Study {
        name: "table3",
        about: "Rav-TVD sensitivity: i_sl, i_ss and brake forces +/-10 %, y at 5 s",
        run: |out| {
            let rows = table3::run()?;
            finish(
                "table3",
                &rows[..],
                out,
                table3::write_outputs,
                table3::to_json,
                table3::format_report,
            )
        },
    },
    Study {
        name: "table4",
        about: "Rav-TVD radius of curvature over speed and steer, no brake / B1 / B2",
        run: |out| {
            let cases = table4::run()?;
            finish(
                "table4",
                &cases[..],
                out,
                table4::write_outputs,
                table4::to_json,
                table4::format_report,
            )
        },
    },
    Study {
        name: "cornering",
        about: "SA, OD, SPC-TVD and Rav-TVD on the 5 degree, 60 km/h turn",
        run: |out| {
            let cases = cornering::run()?;
            finish(
                "cornering",
                &cases[..],
                out,
                cornering::write_outputs,
                cornering::to_json,
                cornering::format_report,
            )
        },
    },
];

/// A study's results turned into its output: files, JSON and report.
fn finish<C: ?Sized>(
    name: &'static str,
    cases: &C,
    out_dir: &Path,
    write_outputs: fn(&C, &Path) -> anyhow::Result<Vec<PathBuf>>,
    to_json: fn(&C) -> serde_json::Value,
    format_report: fn(&C) -> String,
) -> anyhow::Result<StudyOutput> {
    Ok(StudyOutput {
        name,
        files: write_outputs(cases, out_dir)?,
        json: to_json(cases),
        report: format_report(cases),
    })
}

/// The study of this name.
pub fn find(name: &str) -> Option<&'static Study> {
    STUDIES.iter().find(|s| s.name == name)
}

/// The names of every study, comma-separated (for "allowed:" in messages).
pub fn names() -> String {
    STUDIES
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether a study of this name exists.
pub fn is_known(name: &str) -> bool {
    find(name).is_some()
}

/// Runs one study by name, writing its files under `out_dir`: its plots and, for a study whose
/// result is a table (a JSON array of rows), `<name>.csv` with one column per field.
pub fn run(name: &str, out_dir: &Path) -> anyhow::Result<StudyOutput> {
    let study = find(name)
        .ok_or_else(|| anyhow::anyhow!("unknown study '{name}' (allowed: {})", names()))?;
    let mut out = (study.run)(out_dir)?;
    if let Some(rows) = out.json.as_array() {
        let path = out_dir.join(format!("{}.csv", out.name));
        write_rows_csv(rows, &path)?;
        out.files.push(path);
    }
    Ok(out)
}

/// Runs the named studies in the order given (every study, in [`STUDIES`]' order, when `names`
/// is empty), writing their files under `out_dir`; `each` sees each study's output as it
/// finishes. Returns what `tvdsim paper --json` prints: an object of each study's JSON by name.
/// An unknown name fails when its turn comes, naming the known ones.
pub fn run_studies(
    names: &[String],
    out_dir: &Path,
    mut each: impl FnMut(&StudyOutput),
) -> anyhow::Result<serde_json::Value> {
    let names: Vec<&str> = if names.is_empty() {
        STUDIES.iter().map(|st| st.name).collect()
    } else {
        names.iter().map(String::as_str).collect()
    };
    let mut obj = serde_json::Map::new();
    for name in names {
        let out = run(name, out_dir)?;
        each(&out);
        obj.insert(out.name.to_string(), out.json);
    }
    Ok(serde_json::Value::Object(obj))
}

/// Flattens JSON rows into CSV: nested arrays become `key_0`, `key_1`, ...
fn write_rows_csv(rows: &[serde_json::Value], path: &Path) -> anyhow::Result<()> {
    fn cells(v: &serde_json::Value, key: &str, out: &mut Vec<(String, String)>) {
        match v {
            serde_json::Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    cells(item, &format!("{key}_{i}"), out);
                }
            }
            serde_json::Value::String(s) => out.push((key.to_string(), s.clone())),
            serde_json::Value::Null => out.push((key.to_string(), String::new())),
            other => out.push((key.to_string(), other.to_string())),
        }
    }
    write_atomic(path, Existing::Replace, |out| {
        let mut w = csv::Writer::from_writer(out);
        for (k, row) in rows.iter().enumerate() {
            let mut flat = Vec::new();
            for (key, v) in row.as_object().into_iter().flatten() {
                cells(v, key, &mut flat);
            }
            if k == 0 {
                w.write_record(flat.iter().map(|(key, _)| key))?;
            }
            w.write_record(flat.iter().map(|(_, v)| v))?;
        }
        w.flush()
    })?;
    Ok(())
}
