//! The paper's radius-of-curvature study of the Rav-TVD: no steer at 30, 60, 75 and 90 km/h, and
//! 1, 3, 5 and 7 degrees of steer at 60 km/h, each with no brake, B1 and B2. Each run lasts until
//! the car has turned a full circle or 475 s (the paper's run length) have passed; a run with
//! neither steer nor brake has nothing to turn it and stops after 60 s.

use std::path::{Path, PathBuf};

use super::vehicle_runs::{actuator_label, engaged, fmt_opt, run_plan, study_scene, trajectory};
use crate::analysis::RunResult;
use crate::driveline::DrivelineKind;
use crate::export::plot::{Panel, save_panels};
use crate::scene::{Scene, Schedule};

pub const SPEEDS_KMH: [f64; 4] = [30.0, 60.0, 75.0, 90.0];
pub const STEERS_DEG: [f64; 4] = [1.0, 3.0, 5.0, 7.0];
pub const MAX_DURATION_S: f64 = 475.0;
pub const STRAIGHT_DURATION_S: f64 = 60.0;
const ACTUATIONS: [Option<usize>; 3] = [None, Some(0), Some(1)];
/// The digest's calibration row: 60 km/h, no brake, radius at 1 / 3 / 5 degrees.
const PAPER_RADII_M: [(f64, f64); 3] = [(1.0, 167.1), (3.0, 56.4), (5.0, 37.8)];

pub struct Case {
    pub speed_kmh: f64,
    pub steer_deg: f64,
    pub actuation: Option<usize>,
    pub result: RunResult,
}

/// A case's scene: the Rav-TVD actuation case with its brake (`actuation_ravtvd_0deg_*`), at
/// `speed_kmh`, with `steer_deg` of steer coming on when the paper's does.
fn scene(speed_kmh: f64, steer_deg: f64, act: Option<usize>) -> Scene {
    let idle = steer_deg == 0.0 && act.is_none();
    let label = actuator_label(DrivelineKind::RavTvd, act);
    let mut s = study_scene(
        &format!("actuation_ravtvd_0deg_{}", label.to_lowercase()),
        format!("table4-{speed_kmh}kmh-{steer_deg}deg-{label}"),
        if idle {
            STRAIGHT_DURATION_S
        } else {
            MAX_DURATION_S
        },
    );
    s.maneuver.target_speed_kmh = Schedule::constant(speed_kmh);
    if steer_deg != 0.0 {
        s.maneuver.steer_deg = engaged(steer_deg);
    }
    s.stop_after_turn_deg = Some(360.0);
    s
}

fn plan() -> Vec<(f64, f64, Option<usize>)> {
    let speeds = SPEEDS_KMH
        .iter()
        .flat_map(|&v| ACTUATIONS.iter().map(move |&a| (v, 0.0, a)));
    let steers = STEERS_DEG
        .iter()
        .flat_map(|&d| ACTUATIONS.iter().map(move |&a| (60.0, d, a)));
    speeds.chain(steers).collect()
}

pub fn run() -> anyhow::Result<Vec<Case>> {
    Ok(run_plan(plan(), |&(v, d, a)| scene(v, d, a))?
        .into_iter()
        .map(|((speed_kmh, steer_deg, actuation), result)| Case {
            speed_kmh,
            steer_deg,
            actuation,
            result,
        })
        .collect())
}

fn label(c: &Case) -> String {
    actuator_label(DrivelineKind::RavTvd, c.actuation)
}

pub fn to_json(cases: &[Case]) -> serde_json::Value {
    serde_json::Value::Array(
        cases
            .iter()
            .map(|c| {
                serde_json::json!({
                    "speed_kmh": c.speed_kmh,
                    "steer_deg": c.steer_deg,
                    "actuation": label(c),
                    "radius_m": c.result.summary.radius_m,
                    "outcome": c.result.summary.outcome.label(),
                })
            })
            .collect(),
    )
}

pub fn format_report(cases: &[Case]) -> String {
    let mut s = String::from(
        "Rav-TVD radius of curvature (paper Table 4 cases); a full circle or 475 s. Turns to the \
         left have y > 0; B1 turns right, B2 left (against / toward a left steer).\n",
    );
    s.push_str(&format!(
        "{:>6} {:>6} {:<6} {:>10} {:>10} {:<9} {:>8} {}\n",
        "km/h", "steer", "brake", "radius m", "v/r m", "outcome", "paper m", "note"
    ));
    for c in cases {
        let r = &c.result.summary;
        let paper = PAPER_RADII_M
            .iter()
            .find(|(d, _)| c.actuation.is_none() && c.speed_kmh == 60.0 && *d == c.steer_deg)
            .map(|(_, p)| *p);
        s.push_str(&format!(
            "{:>6} {:>6} {:<6} {:>10} {:>10} {:<9} {:>8} {}\n",
            c.speed_kmh,
            c.steer_deg,
            label(c),
            fmt_opt(r.radius_m, 1),
            fmt_opt(r.radius_yaw_m, 1),
            r.outcome.label(),
            fmt_opt(paper, 1),
            if r.outcome.label() == "circle" {
                format!(
                    "{:.0} s run, fit over a {:.0} deg arc",
                    r.sim_time_s, r.steady_arc_deg
                )
            } else {
                r.outcome_reason.clone()
            }
        ));
    }
    s
}

pub fn write_outputs(cases: &[Case], dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let panel = |title: &str, pick: &dyn Fn(&Case) -> bool, name: &dyn Fn(&Case) -> String| {
        Panel::new(
            title,
            "x (m)",
            "y (m)",
            cases
                .iter()
                .filter(|c| pick(c))
                .map(|c| trajectory(name(c), &c.result))
                .collect(),
        )
        .equal_axes()
    };
    let panels = [
        panel(
            "No steer, speed varied",
            &|c| c.steer_deg == 0.0 && c.actuation.is_some(),
            &|c| format!("{} km/h {}", c.speed_kmh, label(c)),
        ),
        panel("60 km/h, steer varied", &|c| c.steer_deg != 0.0, &|c| {
            format!("{} deg {}", c.steer_deg, label(c))
        }),
    ];
    let path = dir.join("table4.png");
    save_panels(&path, &panels, 2, (1600, 800))?;
    Ok(vec![path])
}
