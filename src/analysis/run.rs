//! A scene run to its end and summarised: what `tvdsim run`, the checks and the studies use.

use bevy::prelude::*;

use super::metrics::summarize;
use super::summary::RunSummary;
use crate::scene::Scene;
use crate::sim::{Sample, build_car, run_to_end};

/// Everything a finished run produced.
pub struct RunResult {
    /// The scene that ran.
    pub scene: Scene,
    /// Its summary (outcome, radius, y at the requested times ...).
    pub summary: RunSummary,
    /// The telemetry history at the scene's sample rate.
    pub history: Vec<Sample>,
    /// Driveline shaft names, in the order of `Sample::shafts_radps`.
    pub shaft_names: Vec<String>,
    /// Names of the two actuators ("B1", "C2", ...).
    pub actuator_names: [String; 2],
}

/// Runs a scene to its end. `progress` is called with the fraction done after every update.
pub fn run_scene(scene: &Scene, progress: impl FnMut(f64)) -> anyhow::Result<RunResult> {
    run_scene_with(scene, progress, |_| {}).map(|(r, _)| r)
}

/// Like [`run_scene`], with `setup` adding plugins and resources to the app first (a recorder, a
/// replay feed), and the finished app returned so they can be read back.
pub fn run_scene_with(
    scene: &Scene,
    progress: impl FnMut(f64),
    setup: impl FnOnce(&mut App),
) -> anyhow::Result<(RunResult, App)> {
    let car = build_car(scene)?;
    let run = run_to_end(scene, car, progress, setup);
    let summary = summarize(
        scene,
        scene.driveline.kind().code(),
        &run.telemetry,
        &run.status,
        run.wall_time_s,
        run.stepping_s,
    );
    let result = RunResult {
        scene: scene.clone(),
        summary,
        history: run.telemetry.history,
        shaft_names: run.telemetry.shaft_names,
        actuator_names: run.actuator_names,
    };
    Ok((result, run.app))
}
