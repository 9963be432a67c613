//! The headless runner: one Bevy App with MinimalPlugins (no window, no GPU) per scene, stepped as
//! fast as the machine allows.

use std::time::{Duration, Instant};

use bevy::app::ScheduleRunnerPlugin;
use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

use super::plugin::{LeanRapier, SimPlugin, deterministic_schedules};
use super::settings::{SimClock, SimSettings};
use super::stop::SimStatus;
use super::telemetry::Telemetry;
use crate::scene::{Scene, TireSpec};
use crate::tire::TireModel;
use crate::vehicle::{Axle, Car};

/// Virtual time handed to the app per update: many fixed ticks per update keeps Bevy's per-frame
/// overhead out of the physics cost, and stays under `Time<Virtual>`'s 250 ms clamp.
pub(super) const CHUNK: Duration = Duration::from_millis(100);

/// Builds the car of a scene: each axle's tire ([`axle_tire`] of
/// [`crate::scene::TireSpec::for_axle`]; one tire for both is read once), vehicle, driveline and
/// yaw controller.
pub fn build_car(scene: &Scene) -> anyhow::Result<Car> {
    let front = axle_tire(&scene.tire.for_axle(Axle::Front))?;
    let rear = if scene.tire.is_per_axle() {
        axle_tire(&scene.tire.for_axle(Axle::Rear))?
    } else {
        front.clone()
    };
    Ok(
        Car::with_axle_tires(&scene.vehicle, &scene.driveline, [front, rear])?
            .with_control(&scene.control),
    )
}

/// One axle's tire model from its single-tire spec (the built-in set, or the .tir file, already
/// resolved by [`crate::scene::load_scene`] against the scene file's folder, with the scene's
/// scaling factors: [`TireSpec::coefficients`]).
pub fn axle_tire(spec: &TireSpec) -> anyhow::Result<TireModel> {
    Ok(TireModel::new(spec.coefficients()?))
}

/// Builds the headless app for a scene (not yet updated). `setup` adds to it before it is finished:
/// the plugins and resources of a recorder, a replay feed or a test.
pub fn headless_app(scene: &Scene, car: Car, setup: impl FnOnce(&mut App)) -> App {
    let mut app = headless_base();
    app.add_plugins(SimPlugin {
        settings: SimSettings::new(scene.clone()),
        car,
    });
    setup(&mut app);
    finish_headless(&mut app);
    app
}

/// What every headless app (a scene's, a batch's) starts from: Bevy's minimal plugins without
/// their runner (the caller updates the app) and transforms, [`CHUNK`] of virtual time per
/// update, and rapier's systems for a headless run ([`LeanRapier`]).
pub(super) fn headless_base() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.build().disable::<ScheduleRunnerPlugin>(),
        TransformPlugin,
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(CHUNK))
    .insert_resource(LeanRapier);
    app
}

/// Finishes a headless app once everything is added: its plugins finished, the fixed schedules
/// deterministic, and every schedule on one thread (one car is far too little work to share
/// between threads: the multi-threaded executor's hand-offs cost more than the systems
/// themselves, and parallel scenes or batches use the other cores).
pub(super) fn finish_headless(app: &mut App) {
    app.finish();
    app.cleanup();
    deterministic_schedules(app);
    for (_, schedule) in app.world_mut().resource_mut::<Schedules>().iter_mut() {
        schedule.set_executor(SingleThreadedExecutor::new());
    }
}

/// A headless run that has reached its end.
pub struct FinishedRun {
    /// The app as the run left it (a recorder's resources can be read back from it).
    pub app: App,
    /// The run's telemetry, taken out of the app.
    pub telemetry: Telemetry,
    /// How the run ended.
    pub status: SimStatus,
    /// Wall-clock time of the whole run, start-up included (s).
    pub wall_time_s: f64,
    /// (simulated s, wall s) over the stepping only, after the first update (which also builds the
    /// schedules); `None` when the run fitted in one update.
    pub stepping_s: Option<(f64, f64)>,
    /// Names of the driveline's actuators ("B1", "C2", ...; "a1"/"a2" when it has none).
    pub actuator_names: [String; 2],
}

/// Runs a headless app to the end of its run, or until the [`super::Interrupt`] in force is
/// requested (then the run is cut short where it is). `progress` is called with the fraction
/// done after every update.
pub fn run_to_end(
    scene: &Scene,
    car: Car,
    mut progress: impl FnMut(f64),
    setup: impl FnOnce(&mut App),
) -> FinishedRun {
    let actuator_names = std::array::from_fn(|a| {
        car.driveline
            .actuators
            .get(a)
            .map_or_else(|| format!("a{}", a + 1), |x| x.name.clone())
    });
    let mut app = headless_app(scene, car, setup);
    let start = Instant::now();
    let settings = SimSettings::new(scene.clone());
    let total = settings.total_ticks.max(1);
    // The real-time factor is taken over the stepping only: the first update also runs Startup and
    // builds every schedule, a one-off cost of milliseconds that says nothing about the physics.
    let mut stepping_from: Option<(Instant, u64)> = None;
    loop {
        app.update();
        let world = app.world();
        let tick = world.resource::<SimClock>().tick;
        if world.resource::<SimStatus>().finished || super::interrupt::requested() {
            break;
        }
        stepping_from.get_or_insert((Instant::now(), tick));
        progress(tick as f64 / total as f64);
    }
    let wall_time_s = start.elapsed().as_secs_f64();
    let end_tick = app.world().resource::<SimClock>().tick;
    let stepping_s = stepping_from.map(|(t0, tick0)| {
        (
            (end_tick - tick0) as f64 * settings.dt_s(),
            t0.elapsed().as_secs_f64(),
        )
    });
    let world = app.world_mut();
    let telemetry = std::mem::take(&mut *world.resource_mut::<Telemetry>());
    let status = world.resource::<SimStatus>().clone();
    FinishedRun {
        app,
        telemetry,
        status,
        wall_time_s,
        stepping_s,
        actuator_names,
    }
}
