//! A scene run to its end and summarised: what `tvdsim run`, the checks and the studies use.

use bevy::prelude::*;

use super::maneuver_run::{maneuver_metrics, passive_circle_scene};
use super::metrics::summarize;
use super::summary::RunSummary;
use crate::scene::{Disk, FileSource, Scene};
use crate::sim::{
    Interrupted, Sample, SimStatus, Telemetry, build_car, build_car_with, interrupt_requested,
    run_batch, run_to_end,
};
use crate::vehicle::YawController;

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

/// Runs a scene to its end. `progress` is called with the fraction done after every update. A
/// controlled scene with no target understeer gradient gets the passive car's own first
/// ([`resolve_control`]).
pub fn run_scene(scene: &Scene, progress: impl FnMut(f64)) -> anyhow::Result<RunResult> {
    let scene = resolve_control(scene)?;
    run_scene_with(&scene, progress, |_| {}).map(|(r, _)| r)
}

/// The scene with its controller's target understeer gradient filled in: when the controller is
/// on and `control.understeer_gradient_deg_per_g` is `None`, the passive car's own, measured by
/// its ISO 4138 steady circle ([`passive_circle_scene`]: same vehicle, driveline and tire, dry,
/// controller off). Any other scene comes back unchanged. Fails, naming the field, when the
/// circle yields no gradient or one outside the controller's allowed range.
pub fn resolve_control(scene: &Scene) -> anyhow::Result<Scene> {
    let mut out = scene.clone();
    if !scene.control.is_on() || scene.control.understeer_gradient_deg_per_g.is_some() {
        return Ok(out);
    }
    let circle = passive_circle_scene(scene);
    let run = run_scene_with(&circle, |_| {}, |_| {})?.0;
    let k = run
        .summary
        .metrics
        .as_ref()
        .and_then(|m| m.get("understeer_gradient_deg_per_g").copied().flatten())
        .ok_or_else(|| {
            anyhow::anyhow!(
                "{}: control.understeer_gradient_deg_per_g is None (the passive car's own), but \
                 the passive steady circle gave no gradient (outcome {}); give a value, 0..=10 deg/g",
                scene.name,
                run.summary.outcome.label()
            )
        })?;
    out.control.understeer_gradient_deg_per_g = Some(k);
    if let Err(e) = out.control.validate() {
        anyhow::bail!(
            "{}: the passive car's measured understeer gradient {k:.3} deg/g does not fit \
             control.{}: allowed {}; give control.understeer_gradient_deg_per_g",
            scene.name,
            e.field,
            e.allowed
        );
    }
    Ok(out)
}

/// Like [`run_scene`], with `setup` adding plugins and resources to the app first (a recorder, a
/// replay feed), and the finished app returned so they can be read back. A run that the
/// [`crate::sim::Interrupt`] in force cut short is the error [`Interrupted`].
pub fn run_scene_with(
    scene: &Scene,
    progress: impl FnMut(f64),
    setup: impl FnOnce(&mut App),
) -> anyhow::Result<(RunResult, App)> {
    run_scene_from(scene, &Disk, progress, setup)
}

/// [`run_scene_with`] with the scene's files read from `files` (a replay's embedded copies).
pub fn run_scene_from(
    scene: &Scene,
    files: &dyn FileSource,
    progress: impl FnMut(f64),
    setup: impl FnOnce(&mut App),
) -> anyhow::Result<(RunResult, App)> {
    let car = build_car_with(scene, files)?;
    let controller = car.yaw_control.clone();
    let run = run_to_end(scene, car, progress, setup);
    if interrupt_requested() {
        return Err(Interrupted.into());
    }
    let result = result_of(
        scene,
        &controller,
        run.telemetry,
        &run.status,
        run.wall_time_s,
        run.stepping_s,
        run.actuator_names,
    );
    Ok((result, run.app))
}

/// Runs many scenes to their ends as cars of one app each batch ([`run_batch`]: Bevy's and
/// rapier's per-tick cost shared between them), each result the same as [`run_scene`]'s for that
/// scene alone, in input order. A scene whose controller target must first be measured
/// ([`resolve_control`]) has its passive circle run alone before the batch. Once the
/// [`crate::sim::Interrupt`] in force is requested, every scene's result is the error
/// [`Interrupted`].
pub fn run_scenes(scenes: &[Scene]) -> Vec<anyhow::Result<RunResult>> {
    let mut out: Vec<Option<anyhow::Result<RunResult>>> = Vec::with_capacity(scenes.len());
    let mut batch = Vec::new();
    let mut slots = Vec::new();
    for (i, scene) in scenes.iter().enumerate() {
        match resolve_control(scene).and_then(|s| build_car(&s).map(|car| (s, car))) {
            Ok(run) => {
                batch.push(run);
                slots.push(i);
                out.push(None);
            }
            Err(e) => out.push(Some(Err(e))),
        }
    }
    let resolved: Vec<(Scene, YawController)> = batch
        .iter()
        .map(|(s, car)| (s.clone(), car.yaw_control.clone()))
        .collect();
    let runs = run_batch(batch);
    if interrupt_requested() {
        return scenes.iter().map(|_| Err(Interrupted.into())).collect();
    }
    for ((i, (scene, controller)), run) in slots.into_iter().zip(resolved).zip(runs) {
        out[i] = Some(Ok(result_of(
            &scene,
            &controller,
            run.telemetry,
            &run.status,
            run.wall_time_s,
            run.stepping_s,
            run.actuator_names,
        )));
    }
    out.into_iter()
        .map(|r| r.expect("every scene has a result"))
        .collect()
}

/// The result of a finished run: its summary (with the maneuver's metrics) and history.
fn result_of(
    scene: &Scene,
    controller: &YawController,
    telemetry: Telemetry,
    status: &SimStatus,
    wall_time_s: f64,
    stepping_s: Option<(f64, f64)>,
    actuator_names: [String; 2],
) -> RunResult {
    let mut summary = summarize(
        scene,
        scene.driveline.kind().code(),
        &telemetry,
        status,
        wall_time_s,
        stepping_s,
    );
    summary.metrics = maneuver_metrics(scene, &telemetry.history, controller);
    // The lane change's verdict comes from the course the kind's driver ran (its cones).
    if let (Some(m), Some(c)) = (&mut summary.metrics, summary.cones_down) {
        m.insert("cones_down".into(), Some(c as f64));
        let entry = summary.maneuver.as_ref().and_then(|k| k.entry_speed_kmh);
        m.insert("entry_speed_kmh".into(), entry);
    }
    RunResult {
        scene: scene.clone(),
        summary,
        history: telemetry.history,
        shaft_names: telemetry.shaft_names,
        actuator_names,
    }
}
