//! The paper's cornering comparison: SA, OD, SPC-TVD and Rav-TVD on the fixed 5 degree left steer at
//! 60 km/h, each TVD with the actuator that tightens the turn (actuator 2 turns left, see README).

use std::path::{Path, PathBuf};

use super::vehicle_runs::{
    actuator_label, engaged_actuator, final_steer_deg, fmt_opt, run_paper_files, trajectory,
};
use crate::analysis::RunResult;
use crate::driveline::DrivelineKind;
use crate::plot::{Panel, save_panels};

/// Long enough for every car to settle on its circle (the SA and OD scenes' own duration).
pub const DURATION_S: f64 = 20.0;
/// The paper's scenes of the four drivelines on the 5 degree turn: the SA / OD comparison's, and
/// each TVD's actuation case with the actuator that tightens a left turn (actuator 2).
const CASE_FILES: [&str; 4] = [
    "sa_vs_od_5deg_sa",
    "sa_vs_od_5deg_od",
    "actuation_spctvd_5deg_c2",
    "actuation_ravtvd_5deg_b2",
];

pub struct CorneringCase {
    pub kind: DrivelineKind,
    pub actuation: String,
    pub result: RunResult,
}

/// Runs the four cases, each its scene file run for [`DURATION_S`]; the driveline and its
/// actuator are read from the scene.
pub fn run() -> anyhow::Result<Vec<CorneringCase>> {
    let runs = run_paper_files(&CASE_FILES, "cornering", DURATION_S)?;
    Ok(runs
        .into_iter()
        .map(|result| {
            let kind = result.scene.driveline.kind();
            CorneringCase {
                kind,
                actuation: actuator_label(kind, engaged_actuator(&result.scene)),
                result,
            }
        })
        .collect())
}

pub fn to_json(cases: &[CorneringCase]) -> serde_json::Value {
    serde_json::Value::Array(
        cases
            .iter()
            .map(|c| {
                serde_json::json!({
                    "driveline": c.kind.code(),
                    "actuation": c.actuation,
                    "radius_m": c.result.summary.radius_m,
                })
            })
            .collect(),
    )
}

pub fn format_report(cases: &[CorneringCase]) -> String {
    let steer_deg = cases
        .first()
        .map_or(0.0, |c| final_steer_deg(&c.result.scene));
    let mut s = format!(
        "Cornering, {steer_deg} degree left steer at 60 km/h (paper: SPC-TVD tightest, then \
         Rav-TVD, both tighter than OD and SA; the paper gives no numbers here)\n"
    );
    for c in cases {
        let r = &c.result.summary;
        s.push_str(&format!(
            "{:<8} actuation {:<5} radius {:>8} m (v/r {:>8} m), outcome {}\n",
            c.kind.code(),
            c.actuation,
            fmt_opt(r.radius_m, 2),
            fmt_opt(r.radius_yaw_m, 2),
            r.outcome.label()
        ));
    }
    s
}

pub fn write_outputs(cases: &[CorneringCase], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let series = cases
        .iter()
        .map(|c| trajectory(format!("{} ({})", c.kind.code(), c.actuation), &c.result))
        .collect();
    let path = dir.join("cornering.png");
    save_panels(
        &path,
        &[Panel::new(
            "Trajectories, 5 degree left steer, 60 km/h",
            "x (m)",
            "y (m)",
            series,
        )
        .equal_axes()],
        1,
        (900, 900),
    )?;
    Ok(vec![path])
}
