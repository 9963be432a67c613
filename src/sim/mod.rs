//! The simulation plugin: the same systems run headless (`tvdsim run`) and under the window.
//!
//! One physics tick in `FixedUpdate`, in named, ordered sets:
//! 1. [`SimSet::Command`]: exactly one source writes this tick's [`command::DriveCommand`];
//! 2. [`SimSet::Vehicle`]: suspension rays, then tires + driveline (implicitly coupled), then the
//!    summed forces onto the rapier body;
//! 3. rapier's own sets (sync, step, writeback) with `TimestepMode::Fixed` at the same step;
//! 4. [`SimSet::Telemetry`]: one sample of the new state, outcome detection, the stop decision.

pub mod circle_fit;
pub mod command;
pub mod csv_out;
pub mod metrics;
pub mod runner;
pub mod summary;
pub mod telemetry;

use std::time::Duration;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

use command::{CommandSource, DriveCommand};
use telemetry::{Sample, sample_car};

use serde::{Deserialize, Serialize};

use crate::replay::record::Recording;
use crate::scene::schema::Scene;
use crate::vehicle::car::Car;
use crate::vehicle::{spawn, systems};

#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum SimSet {
    Command,
    Vehicle,
    Telemetry,
}

/// The scene being simulated and the quantities derived from it once.
#[derive(Resource, Debug, Clone)]
pub struct SimSettings {
    pub scene: Scene,
    pub step: Duration,
    /// Ticks of the whole run, launch included.
    pub total_ticks: u64,
    pub sample_every_ticks: u64,
}

impl SimSettings {
    pub fn new(scene: Scene) -> Self {
        let step = Duration::from_nanos((scene.step_s * 1e9).round() as u64);
        let dt = step.as_secs_f64();
        let total_ticks = ((scene.maneuver.launch_s + scene.duration_s) / dt).round() as u64;
        let sample_every_ticks = ((scene.output.sample_every_s / dt).round() as u64).max(1);
        Self {
            scene,
            step,
            total_ticks,
            sample_every_ticks,
        }
    }

    pub fn dt_s(&self) -> f64 {
        self.step.as_secs_f64()
    }

    /// Scene time (s) at the start of tick `tick` (0 = start of the measured part).
    pub fn time_at(&self, tick: u64) -> f64 {
        tick as f64 * self.dt_s() - self.scene.maneuver.launch_s
    }
}

/// Ticks done so far.
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct SimClock {
    pub tick: u64,
}

/// What the run has seen, and whether it is over.
#[derive(Resource, Debug, Clone, Default)]
pub struct SimStatus {
    pub finished: bool,
    pub diverged_at_s: Option<f64>,
    pub rollover_at_s: Option<f64>,
    pub spin_at_s: Option<f64>,
    pub stop_reason: String,
}

/// The telemetry of the run: the latest sample every tick, a history at the scene's sample rate.
#[derive(Resource, Debug, Clone, Default)]
pub struct Telemetry {
    pub latest: Option<Sample>,
    pub latest_velocity: DVec3,
    pub history: Vec<Sample>,
    pub shaft_names: Vec<String>,
    /// (t, y) at the scene's requested times.
    pub y_at: Vec<(f64, Option<f64>)>,
    pub heading_at_zero_deg: Option<f64>,
}

impl Telemetry {
    /// Empty telemetry for a run of this scene with this car.
    pub fn for_run(settings: &SimSettings, car: &Car) -> Self {
        Self {
            shaft_names: car
                .driveline
                .shaft_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            y_at: settings
                .scene
                .output
                .y_at_s
                .iter()
                .map(|&t| (t, None))
                .collect(),
            ..default()
        }
    }
}

/// Starts the simulation over with a new scene and car (the window's restart, scene loading and
/// driveline changes): the old car is despawned, clock, status and telemetry are reset.
#[derive(Message, Clone)]
pub struct Restart {
    pub settings: SimSettings,
    pub car: Car,
    pub cause: RunCause,
}

impl Restart {
    /// A restart with `car` on `scene`, its settings derived from the scene.
    pub fn new(scene: Scene, car: Car, cause: RunCause) -> Self {
        Self {
            settings: SimSettings::new(scene),
            car,
            cause,
        }
    }
}

/// What started a run: a replay keeps it per segment, and playback lists them as events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunCause {
    /// The app's first run.
    Start,
    /// The same scene from its start (the R key).
    Reset,
    /// Parameters or the driveline changed in the control panel.
    Settings,
    /// A scene file was loaded.
    Scene,
}

impl RunCause {
    pub fn describe(self) -> &'static str {
        match self {
            Self::Start => "start",
            Self::Reset => "reset",
            Self::Settings => "new parameters",
            Self::Scene => "scene loaded",
        }
    }
}

/// Counts the runs started so far (1 after the first car is on the pad): a restart is done once
/// this has moved on.
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunGeneration(pub u64);

/// Ends the run after this many ticks (a replay segment ends where its recording did).
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct StopAtTick(pub Option<u64>);

/// A restart waiting for rapier to drop the old body (its removal is synced in PostUpdate).
#[derive(Resource, Default)]
struct PendingRestart(Option<Restart>);

/// Whether rapier has stepped since the pad was spawned. Its query structures (the broad phase's
/// tree) only hold a collider after a step, and a car whose first suspension rays missed the pad
/// would start differently from one spawned later: every car, the first one too, waits for this.
#[derive(Resource, Default)]
struct PadQueryable(bool);

fn mark_pad_queryable(mut queryable: ResMut<PadQueryable>) {
    queryable.0 = true;
}

/// Starts every run, the first one too, so that a run is the same bit for bit however it began
/// (a replay re-simulates each segment of a drive in a fresh app). A restart takes two frames:
/// first the old car is despawned and the physics held, so rapier removes its body; then the new
/// car starts on a world with only the pad in it, exactly like a fresh app's once it has stepped.
#[allow(clippy::too_many_arguments)]
fn restart(
    mut commands: Commands,
    mut restarts: MessageReader<Restart>,
    mut pending: ResMut<PendingRestart>,
    pad_queryable: Res<PadQueryable>,
    mut status: ResMut<SimStatus>,
    cars: Query<Entity, With<Car>>,
    mut rapier_config: Query<&mut RapierConfiguration>,
    mut time_fixed: ResMut<Time<Fixed>>,
    mut timestep: ResMut<TimestepMode>,
    mut source: ResMut<CommandSource>,
    mut command: ResMut<DriveCommand>,
    mut recording: Option<ResMut<Recording>>,
    clock: Res<SimClock>,
    mut generation: ResMut<RunGeneration>,
) {
    if let Some(r) = restarts.read().last().cloned() {
        for e in &cars {
            commands.entity(e).despawn();
        }
        status.finished = true;
        for mut c in &mut rapier_config {
            c.physics_pipeline_active = false;
        }
        // A new scene's maneuver plays out unless something takes over again.
        *source = CommandSource::Timeline;
        *command = DriveCommand::default();
        pending.0 = Some(r);
        return;
    }
    if !cars.is_empty() || !pad_queryable.0 {
        return;
    }
    let Some(r) = pending.0.take() else {
        return;
    };
    time_fixed.set_timestep(r.settings.step);
    *timestep = TimestepMode::Fixed {
        dt: r.settings.dt_s() as f32,
        substeps: 1,
    };
    for mut c in &mut rapier_config {
        c.physics_pipeline_active = true;
    }
    if let Some(rec) = recording.as_deref_mut() {
        rec.begin_segment(r.settings.scene.clone(), r.cause, clock.tick);
    }
    generation.0 += 1;
    commands.insert_resource(Telemetry::for_run(&r.settings, &r.car));
    commands.insert_resource(SimClock::default());
    commands.insert_resource(SimStatus::default());
    commands.insert_resource(CarTemplate(r.car.clone()));
    commands.insert_resource(r.settings);
    spawn::spawn_car(&mut commands, r.car);
}

/// A car ready to be spawned (built before the app so parameter errors surface first).
#[derive(Resource, Clone)]
pub struct CarTemplate(pub Car);

/// Adds everything the physics needs; the headless runner and the window both add it.
pub struct SimPlugin {
    pub settings: SimSettings,
    pub car: Car,
}

/// How long after a roll-over or spin the run goes on before stopping (s): long enough to see the
/// car land or come to rest in the output.
const AFTER_ROLLOVER_S: f64 = 1.5;
const AFTER_SPIN_S: f64 = 3.0;
/// A car sliding more than this sideslip angle at speed is spinning.
const SPIN_SIDESLIP_DEG: f64 = 45.0;
const SPIN_MIN_SPEED_KMH: f64 = 10.0;

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        let dt = self.settings.dt_s();
        app.insert_resource(Time::<Fixed>::from_duration(self.settings.step))
            .insert_resource(TimestepMode::Fixed {
                dt: dt as f32,
                substeps: 1,
            })
            .add_plugins(RapierPhysicsPlugin::<NoUserData>::default().in_fixed_schedule())
            .insert_resource(self.settings.clone())
            .insert_resource(CarTemplate(self.car.clone()))
            .insert_resource(Telemetry::for_run(&self.settings, &self.car))
            .init_resource::<SimClock>()
            .init_resource::<SimStatus>()
            .init_resource::<DriveCommand>()
            .init_resource::<CommandSource>()
            .configure_sets(
                FixedUpdate,
                (SimSet::Command, SimSet::Vehicle)
                    .chain()
                    .before(PhysicsSet::SyncBackend)
                    .run_if(running),
            )
            .configure_sets(
                FixedUpdate,
                SimSet::Telemetry
                    .after(PhysicsSet::Writeback)
                    .run_if(running),
            )
            .add_message::<Restart>()
            .insert_resource(PendingRestart(Some(Restart::new(
                self.settings.scene.clone(),
                self.car.clone(),
                RunCause::Start,
            ))))
            .init_resource::<StopAtTick>()
            .init_resource::<RunGeneration>()
            .init_resource::<PadQueryable>()
            .add_systems(Startup, spawn_world)
            .add_systems(PreUpdate, restart)
            .add_systems(
                FixedUpdate,
                mark_pad_queryable
                    .after(PhysicsSet::StepSimulation)
                    .run_if(|q: Res<PadQueryable>| !q.0),
            )
            .add_systems(
                FixedUpdate,
                (
                    timeline_command
                        .in_set(SimSet::Command)
                        .run_if(resource_equals(CommandSource::Timeline)),
                    (
                        systems::suspension_rays,
                        systems::tires_and_driveline,
                        systems::apply_body_forces,
                    )
                        .chain()
                        .in_set(SimSet::Vehicle),
                    record_tick.in_set(SimSet::Telemetry),
                ),
            )
            .add_systems(
                FixedUpdate,
                (
                    crate::replay::record::feed_command
                        .in_set(SimSet::Command)
                        .after(timeline_command)
                        .run_if(resource_exists::<crate::replay::record::ReplayFeed>),
                    crate::replay::record::record_command
                        .in_set(SimSet::Vehicle)
                        .before(systems::suspension_rays)
                        .run_if(resource_exists::<crate::replay::record::Recording>),
                    crate::replay::record::record_sample
                        .in_set(SimSet::Telemetry)
                        .after(record_tick)
                        .run_if(resource_exists::<crate::replay::record::Recording>),
                ),
            );
    }
}

fn running(status: Res<SimStatus>) -> bool {
    !status.finished
}

/// The pad only: the first car comes through [`restart`] once rapier has stepped with the pad.
fn spawn_world(mut commands: Commands) {
    spawn::spawn_pad(&mut commands);
}

fn timeline_command(
    settings: Res<SimSettings>,
    clock: Res<SimClock>,
    mut command: ResMut<DriveCommand>,
) {
    *command = DriveCommand::from_maneuver(&settings.scene.maneuver, settings.time_at(clock.tick));
}

/// Advances the clock and takes this tick's sample; systems comparing or logging samples go after it.
#[allow(clippy::too_many_arguments)]
pub fn record_tick(
    settings: Res<SimSettings>,
    mut clock: ResMut<SimClock>,
    mut status: ResMut<SimStatus>,
    mut telemetry: ResMut<Telemetry>,
    command: Res<DriveCommand>,
    stop_at: Res<StopAtTick>,
    cars: Query<(&Car, &Transform, &Velocity)>,
    mut rapier_config: Query<&mut RapierConfiguration>,
) {
    let Ok((car, tf, vel)) = cars.single() else {
        return;
    };
    clock.tick += 1;
    let t = settings.time_at(clock.tick);
    let dt = settings.dt_s();
    let prev = telemetry
        .latest
        .as_ref()
        .map(|s| (s, telemetry.latest_velocity));
    let (sample, v) = sample_car(t, dt, car, tf, vel, &command, prev);
    let finite = sample.is_finite() && !car.non_finite_force;
    if finite {
        if clock.tick.is_multiple_of(settings.sample_every_ticks) || clock.tick == 1 {
            telemetry.history.push(sample.clone());
        }
        for (t_req, y) in telemetry.y_at.iter_mut() {
            if (t - *t_req).abs() < 0.5 * dt {
                *y = Some(sample.y_m);
            }
        }
        if telemetry.heading_at_zero_deg.is_none() && t >= -0.5 * dt {
            telemetry.heading_at_zero_deg = Some(sample.heading_deg);
        }
    }
    let stop = decide_stop(&settings, &mut status, &telemetry, &sample, t, finite).or_else(|| {
        stop_at
            .0
            .is_some_and(|end| clock.tick >= end)
            .then(|| "reached the end of the recording".to_string())
    });
    if finite {
        telemetry.latest = Some(sample);
        telemetry.latest_velocity = v;
    }
    if let Some(reason) = stop {
        status.finished = true;
        status.stop_reason = reason;
        for mut c in &mut rapier_config {
            c.physics_pipeline_active = false;
        }
    }
}

/// Watches for divergence, roll-over and spin, and decides when the run is over.
fn decide_stop(
    settings: &SimSettings,
    status: &mut SimStatus,
    telemetry: &Telemetry,
    s: &Sample,
    t: f64,
    finite: bool,
) -> Option<String> {
    if !finite {
        status.diverged_at_s = Some(t);
        return Some(format!("state went non-finite at t = {t:.3} s"));
    }
    if status.rollover_at_s.is_none() && s.up_z < 0.0 {
        status.rollover_at_s = Some(t);
    }
    if status.spin_at_s.is_none()
        && s.speed_kmh > SPIN_MIN_SPEED_KMH
        && s.sideslip_deg.abs() > SPIN_SIDESLIP_DEG
    {
        status.spin_at_s = Some(t);
    }
    if let Some(tr) = status.rollover_at_s
        && t >= tr + AFTER_ROLLOVER_S
    {
        return Some(format!("rolled over at t = {tr:.2} s"));
    }
    if let Some(ts) = status.spin_at_s
        && t >= ts + AFTER_SPIN_S
    {
        return Some(format!("spun at t = {ts:.2} s"));
    }
    if let (Some(limit), Some(h0)) = (
        settings.scene.stop_after_turn_deg,
        telemetry.heading_at_zero_deg,
    ) && (s.heading_deg - h0).abs() >= limit
    {
        return Some(format!("turned {limit} degrees at t = {t:.2} s"));
    }
    if t >= settings.scene.duration_s - 0.5 * settings.dt_s() {
        return Some("reached the scene's duration".to_string());
    }
    None
}
