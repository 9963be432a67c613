//! Shared pieces of the paper's vehicle studies: their scenes (from `scenes/paper/`), parallel
//! runs (one App per worker thread) and trajectory series for the plots.

use rayon::prelude::*;

use super::paper_scenes::paper_scene;
use crate::analysis::{RunResult, run_scenes};
use crate::driveline::DrivelineKind;
use crate::export::plot::Series;
use crate::scene::{Scene, Schedule};
use crate::sim::BATCH_CARS;

/// When the paper's steer comes on (s), as in its scenes' steer and actuator schedules.
pub const ENGAGE_S: f64 = 0.2;

/// A study's case: the paper's scene `scenes/paper/<file>.ron`, named for the study and run for
/// `duration_s`, sampled every 20 ms (50 ms past a minute, to keep long runs' histories small).
pub fn study_scene(file: &str, name: String, duration_s: f64) -> Scene {
    let mut s = paper_scene(file);
    s.name = name;
    s.duration_s = duration_s;
    s.output.sample_every_s = if duration_s > 60.0 { 0.05 } else { 0.02 };
    s
}

/// Runs each of the paper's scene `files` for `duration_s` on all cores, each named
/// `<prefix>-<driveline>`; the results come back in the files' order.
pub fn run_paper_files(
    files: &[&str],
    prefix: &str,
    duration_s: f64,
) -> anyhow::Result<Vec<RunResult>> {
    let runs = run_plan(files.to_vec(), |file| {
        let mut s = study_scene(file, String::new(), duration_s);
        s.name = format!("{prefix}-{}", s.driveline.kind().code());
        s
    })?;
    Ok(runs.into_iter().map(|(_, r)| r).collect())
}

/// The steer a scene ends up at (degrees), from its schedule.
pub fn final_steer_deg(s: &Scene) -> f64 {
    let steer = &s.maneuver.steer_deg;
    steer.points.last().map_or(steer.initial, |p| p.1)
}

/// Which actuator a scene engages (0 or 1), if any.
pub fn engaged_actuator(s: &Scene) -> Option<usize> {
    let m = &s.maneuver;
    let on = |sch: &Schedule| sch.initial > 0.0 || sch.points.iter().any(|p| p.1 > 0.0);
    [on(&m.actuator1_n), on(&m.actuator2_n)]
        .iter()
        .position(|&a| a)
}

/// A command that steps from 0 to `value` at [`ENGAGE_S`].
pub fn engaged(value: f64) -> Schedule {
    Schedule {
        initial: 0.0,
        points: vec![(ENGAGE_S, value)],
        ..Schedule::default()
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

/// Runs the scene of every case of a study's plan on all cores, as batches of cars in one app
/// each ([`run_scenes`], one batch per core, each car's run the same as alone); each case comes
/// back with its run, in plan order.
pub fn run_plan<P: Send>(
    plan: Vec<P>,
    scene_of: impl Fn(&P) -> Scene + Sync,
) -> anyhow::Result<Vec<(P, RunResult)>> {
    let scenes: Vec<Scene> = plan.iter().map(&scene_of).collect();
    let per_batch = scenes
        .len()
        .div_ceil(rayon::current_num_threads().max(1))
        .clamp(1, BATCH_CARS);
    let runs: Vec<anyhow::Result<RunResult>> = scenes
        .par_chunks(per_batch)
        .flat_map_iter(run_scenes)
        .collect();
    plan.into_iter()
        .zip(runs)
        .map(|(p, r)| Ok((p, r?)))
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
