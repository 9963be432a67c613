//! The headless runner: one Bevy App with MinimalPlugins (no window, no GPU) per scene, stepped as
//! fast as the machine allows; scenes run in parallel, one App per worker thread.

use std::time::{Duration, Instant};

use bevy::app::ScheduleRunnerPlugin;
use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

use super::summary::RunSummary;
use super::telemetry::Sample;
use super::{SimPlugin, SimSettings, SimStatus, Telemetry, metrics};
use crate::scene::schema::Scene;
use crate::tire::TireModel;
use crate::vehicle::car::Car;

/// Everything a finished run produced.
pub struct RunResult {
    pub scene: Scene,
    pub summary: RunSummary,
    pub history: Vec<Sample>,
    pub shaft_names: Vec<String>,
    pub actuator_names: [String; 2],
}

/// Virtual time handed to the app per update: many fixed ticks per update keeps Bevy's per-frame
/// overhead out of the physics cost, and stays under `Time<Virtual>`'s 250 ms clamp.
const CHUNK: Duration = Duration::from_millis(100);

/// Builds the car of a scene: its tire (the built-in set, or the .tir file, already resolved by
/// [`crate::scene::load_scene`] against the scene file's folder), vehicle and driveline.
pub fn build_car(scene: &Scene) -> anyhow::Result<Car> {
    let mut tire = match &scene.tire.file {
        None => TireModel::default(),
        Some(f) => TireModel::from_tir_file(std::path::Path::new(f))?,
    };
    tire.coefficients.lky *= scene.tire.cornering_stiffness_scale;
    Ok(Car::new(&scene.vehicle, &scene.driveline, tire)?)
}

/// Builds the headless app for a scene (not yet updated).
pub fn headless_app(scene: &Scene, car: Car) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.build().disable::<ScheduleRunnerPlugin>(),
        TransformPlugin,
        SimPlugin {
            settings: SimSettings::new(scene.clone()),
            car,
        },
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(CHUNK));
    // One car is far too little work to share between threads: the multi-threaded executor's
    // hand-offs cost more than the systems themselves, and parallel scenes use the other cores.
    for (_, schedule) in app.world_mut().resource_mut::<Schedules>().iter_mut() {
        schedule.set_executor(SingleThreadedExecutor::new());
    }
    app.finish();
    app.cleanup();
    app
}

/// Runs a scene to its end. `progress` is called with the fraction done after every update.
pub fn run_scene(scene: &Scene, progress: impl FnMut(f64)) -> anyhow::Result<RunResult> {
    run_scene_with(scene, progress, |_| {}).map(|(r, _)| r)
}

/// Like [`run_scene`], with `setup` adding resources to the app first (a recorder, a replay feed),
/// and the finished app returned so they can be read back.
pub fn run_scene_with(
    scene: &Scene,
    mut progress: impl FnMut(f64),
    setup: impl FnOnce(&mut App),
) -> anyhow::Result<(RunResult, App)> {
    let car = build_car(scene)?;
    let actuator_names = std::array::from_fn(|a| {
        car.driveline
            .actuators
            .get(a)
            .map_or_else(|| format!("a{}", a + 1), |x| x.name.clone())
    });
    let mut app = headless_app(scene, car);
    setup(&mut app);
    let start = Instant::now();
    let settings = SimSettings::new(scene.clone());
    let total = settings.total_ticks.max(1);
    // The real-time factor is taken over the stepping only: the first update also runs Startup and
    // builds every schedule, a one-off cost of milliseconds that says nothing about the physics.
    let mut stepping_from: Option<(Instant, u64)> = None;
    loop {
        app.update();
        let world = app.world();
        let tick = world.resource::<super::SimClock>().tick;
        if world.resource::<SimStatus>().finished {
            break;
        }
        stepping_from.get_or_insert((Instant::now(), tick));
        progress(tick as f64 / total as f64);
    }
    let wall = start.elapsed().as_secs_f64();
    let end_tick = app.world().resource::<super::SimClock>().tick;
    let stepping = stepping_from.map(|(t0, tick0)| {
        (
            (end_tick - tick0) as f64 * settings.dt_s(),
            t0.elapsed().as_secs_f64(),
        )
    });
    let world = app.world_mut();
    let telemetry = std::mem::take(&mut *world.resource_mut::<Telemetry>());
    let status = world.resource::<SimStatus>().clone();
    let summary = metrics::summarize(
        scene,
        scene.driveline.kind().code(),
        &telemetry,
        &status,
        wall,
        stepping,
    );
    let result = RunResult {
        scene: scene.clone(),
        summary,
        history: telemetry.history,
        shaft_names: telemetry.shaft_names,
        actuator_names,
    };
    Ok((result, app))
}
