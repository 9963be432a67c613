//! Shared pieces of the paper's vehicle studies: scenes built from the paper's defaults, parallel
//! runs (one App per worker thread) and trajectory series for the plots.

use rayon::prelude::*;

use crate::driveline::{DrivelineKind, DrivelineSpec};
use crate::plot::Series;
use crate::scene::schema::{Scene, Schedule};
use crate::sim::runner::{RunResult, run_scene};

/// When the paper's steer and actuators come on (s).
pub const ENGAGE_S: f64 = 0.2;
/// Full press-on force (paper: 7200 N, 230 N m).
pub const FULL_FORCE_N: f64 = 7200.0;

/// A scene with the paper's defaults (60 km/h, launch from -6 s) for one driveline.
pub fn base_scene(name: String, kind: DrivelineKind, duration_s: f64) -> Scene {
    let mut s = Scene {
        name,
        duration_s,
        ..Scene::default()
    };
    s.driveline = DrivelineSpec::default_for(kind);
    s.output.sample_every_s = if duration_s > 60.0 { 0.05 } else { 0.02 };
    s
}

/// A command that steps from 0 to `value` at [`ENGAGE_S`].
pub fn engaged(value: f64) -> Schedule {
    Schedule {
        initial: 0.0,
        points: vec![(ENGAGE_S, value)],
        ..Schedule::default()
    }
}

/// Engages actuator `index` (0 or 1) at `force_n`; `None` leaves both open.
pub fn actuate(scene: &mut Scene, index: Option<usize>, force_n: f64) {
    match index {
        Some(0) => scene.maneuver.actuator1_n = engaged(force_n),
        Some(_) => scene.maneuver.actuator2_n = engaged(force_n),
        None => {}
    }
}

/// The name of actuator `index` of a driveline ("B1", "C2", ...), or "none".
pub fn actuator_label(kind: DrivelineKind, index: Option<usize>) -> String {
    match index {
        None => "none".to_string(),
        Some(i) => {
            let letter = if kind == DrivelineKind::SpcTvd {
                'C'
            } else {
                'B'
            };
            format!("{letter}{}", i + 1)
        }
    }
}

/// Runs the scene of every case of a study's plan on all cores; each case comes back with its run,
/// in plan order.
pub fn run_plan<P: Send>(
    plan: Vec<P>,
    scene_of: impl Fn(&P) -> Scene + Sync,
) -> anyhow::Result<Vec<(P, RunResult)>> {
    plan.into_par_iter()
        .map(|p| {
            let r = run_scene(&scene_of(&p), |_| {})?;
            Ok((p, r))
        })
        .collect()
}

/// The measured part (t >= 0) of a run's trajectory.
pub fn trajectory(label: impl Into<String>, r: &RunResult) -> Series {
    Series::new(
        label,
        r.history
            .iter()
            .filter(|s| s.t_s >= 0.0)
            .map(|s| (s.x_m, s.y_m))
            .collect(),
    )
}

pub fn fmt_opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.decimals$}"))
}
