//! The paper's cornering comparison: SA, OD, SPC-TVD and Rav-TVD on the fixed 5 degree left steer at
//! 60 km/h, each TVD with the actuator that tightens the turn (actuator 2 turns left, see README).

use std::path::{Path, PathBuf};

use super::vehicle_runs::{
    FULL_FORCE_N, actuate, actuator_label, base_scene, engaged, fmt_opt, run_plan, trajectory,
};
use crate::driveline::DrivelineKind;
use crate::plot::{Panel, save_panels};
use crate::sim::runner::RunResult;

pub const STEER_DEG: f64 = 5.0;
pub const DURATION_S: f64 = 20.0;
const KINDS: [DrivelineKind; 4] = [
    DrivelineKind::SolidAxle,
    DrivelineKind::OpenDiff,
    DrivelineKind::SpcTvd,
    DrivelineKind::RavTvd,
];

pub struct CorneringCase {
    pub kind: DrivelineKind,
    pub actuation: String,
    pub result: RunResult,
}

pub fn run() -> anyhow::Result<Vec<CorneringCase>> {
    let plan: Vec<(DrivelineKind, Option<usize>)> = KINDS
        .iter()
        .map(|&k| (k, k.has_actuators().then_some(1)))
        .collect();
    let runs = run_plan(plan, |&(kind, act)| {
        let mut s = base_scene(format!("cornering-{}", kind.code()), kind, DURATION_S);
        s.maneuver.steer_deg = engaged(STEER_DEG);
        actuate(&mut s, act, FULL_FORCE_N);
        s
    })?;
    Ok(runs
        .into_iter()
        .map(|((kind, act), result)| CorneringCase {
            kind,
            actuation: actuator_label(kind, act),
            result,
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
    let mut s = format!(
        "Cornering, {STEER_DEG} degree left steer at 60 km/h (paper: SPC-TVD tightest, then \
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
