//! The paper's actuator cases for SPC-TVD and Rav-TVD: no steer and 5 degree left steer, each with
//! no actuation (NA), actuator 1 and actuator 2 from 0.2 s.

use std::path::{Path, PathBuf};

use super::paper_scenes::paper_scene;
use super::vehicle_runs::{
    actuator_label, engaged_actuator, final_steer_deg, fmt_opt, run_plan, trajectory,
};
use crate::analysis::RunResult;
use crate::driveline::DrivelineKind;
use crate::export::plot::{Panel, save_panels};

const KINDS: [DrivelineKind; 2] = [DrivelineKind::SpcTvd, DrivelineKind::RavTvd];
const STEERS_DEG: [f64; 2] = [0.0, 5.0];
const ACTUATIONS: [Option<usize>; 3] = [None, Some(0), Some(1)];

pub struct Case {
    pub kind: DrivelineKind,
    pub steer_deg: f64,
    pub actuation: Option<usize>,
    pub result: RunResult,
}

/// The scene file of each case, in the report's order: SPC-TVD then Rav-TVD, no steer then
/// 5 degrees, no actuation then actuator 1 then 2.
fn case_files() -> Vec<String> {
    KINDS
        .iter()
        .flat_map(|&k| {
            STEERS_DEG.iter().flat_map(move |&d| {
                ACTUATIONS.iter().map(move |&a| {
                    let kind = k.code().replace('-', "").to_lowercase();
                    let act = actuator_label(k, a).to_lowercase();
                    format!("actuation_{kind}_{d}deg_{act}")
                })
            })
        })
        .collect()
}

/// Runs the twelve cases, each exactly its scene file; what a case is (driveline, steer, actuator)
/// is read from the scene, so a file and its row cannot disagree.
pub fn run() -> anyhow::Result<Vec<Case>> {
    let runs = run_plan(case_files(), |file| paper_scene(file))?;
    Ok(runs
        .into_iter()
        .map(|(_, result)| Case {
            kind: result.scene.driveline.kind(),
            steer_deg: final_steer_deg(&result.scene),
            actuation: engaged_actuator(&result.scene),
            result,
        })
        .collect())
}

/// How the actuation changed the turn relative to the same driveline's NA run at this steer.
fn behaviour(c: &Case, cases: &[Case]) -> String {
    let r = &c.result.summary;
    if r.outcome.label() != "circle" && r.outcome.label() != "straight" {
        return r.outcome_reason.clone();
    }
    let y = r.y_at.first().and_then(|(_, y)| *y).unwrap_or(0.0);
    if c.steer_deg == 0.0 {
        return match c.actuation {
            None => "drives straight".to_string(),
            Some(_) if y > 0.0 => "turns left".to_string(),
            Some(_) => "turns right".to_string(),
        };
    }
    let na = cases
        .iter()
        .find(|o| o.kind == c.kind && o.steer_deg == c.steer_deg && o.actuation.is_none())
        .and_then(|o| o.result.summary.radius_m);
    match (c.actuation, r.radius_m, na) {
        (None, _, _) => "neutral (reference)".to_string(),
        (Some(_), Some(rad), Some(na)) if rad < na => {
            "tighter: toward the steer (over-steer)".into()
        }
        (Some(_), Some(_), Some(_)) => "wider: against the steer (under-steer)".into(),
        _ => "-".to_string(),
    }
}

pub fn to_json(cases: &[Case]) -> serde_json::Value {
    serde_json::Value::Array(
        cases
            .iter()
            .map(|c| {
                serde_json::json!({
                    "driveline": c.kind.code(),
                    "steer_deg": c.steer_deg,
                    "actuation": actuator_label(c.kind, c.actuation),
                    "y_at_5s_m": c.result.summary.y_at.first().and_then(|(_, y)| *y),
                    "radius_m": c.result.summary.radius_m,
                    "outcome": c.result.summary.outcome.label(),
                    "behaviour": behaviour(c, cases),
                })
            })
            .collect(),
    )
}

pub fn format_report(cases: &[Case]) -> String {
    let mut s = String::from(
        "SPC-TVD and Rav-TVD actuators (paper: NA drives straight, the two actuators turn the car \
         opposite ways; with 5 degree steer NA is neutral, one over- and one under-steers)\n",
    );
    for c in cases {
        let r = &c.result.summary;
        s.push_str(&format!(
            "{:<8} steer {:>3} {:<5} y(5 s) {:>8} m radius {:>8} m  {}\n",
            c.kind.code(),
            c.steer_deg,
            actuator_label(c.kind, c.actuation),
            fmt_opt(r.y_at.first().and_then(|(_, y)| *y), 3),
            fmt_opt(r.radius_m, 1),
            behaviour(c, cases)
        ));
    }
    s
}

pub fn write_outputs(cases: &[Case], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let panels: Vec<Panel> = KINDS
        .iter()
        .flat_map(|&k| {
            STEERS_DEG.iter().map(move |&d| {
                let series = cases
                    .iter()
                    .filter(|c| c.kind == k && c.steer_deg == d)
                    .map(|c| trajectory(actuator_label(k, c.actuation), &c.result))
                    .collect();
                let p = Panel::new(
                    &format!("{} steer {d} deg", k.code()),
                    "x (m)",
                    "y (m)",
                    series,
                );
                if d == 0.0 { p } else { p.equal_axes() }
            })
        })
        .collect();
    let path = dir.join("actuation.png");
    save_panels(&path, &panels, 2, (1400, 1100))?;
    Ok(vec![path])
}
