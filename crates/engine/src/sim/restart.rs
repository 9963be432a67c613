//! Starting runs: the first one and every restart (the window's reset, new settings, a loaded
//! scene; a replay's next segment) go through the same two-frame path, so a run is the same bit for
//! bit however it began.

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::settings::{SimClock, SimSettings};
use super::source::CommandSource;
use super::stop::SimStatus;
use super::telemetry::Telemetry;
use crate::scene::Scene;
use crate::vehicle::{Car, DriveCommand, PadSurface, spawn_car};

/// Starts the simulation over with a new scene and car (the window's restart, scene loading and
/// driveline changes): the old car is despawned, clock, status and telemetry are reset.
#[derive(Message, Clone)]
pub struct Restart {
    /// The new run's settings.
    pub settings: SimSettings,
    /// The car to spawn (built before, so its parameter errors surface where it was asked for).
    pub car: Car,
    /// What asked for the run.
    pub cause: RunCause,
    /// Who writes the new run's command from its first tick.
    pub source: CommandSource,
}

impl Restart {
    /// A restart with `car` on `scene`, its settings derived from the scene; the scene's maneuver
    /// drives it until something takes over (a driver does by writing [`CommandSource::Driver`]).
    pub fn new(scene: Scene, car: Car, cause: RunCause) -> Self {
        Self {
            settings: SimSettings::new(scene),
            car,
            cause,
            source: CommandSource::Timeline,
        }
    }

    /// The same restart, its command written by `source` from the first tick (a replay's next
    /// segment is fed by the replay, never by the timeline for a tick).
    pub fn with_source(self, source: CommandSource) -> Self {
        Self { source, ..self }
    }
}

/// Sent when a run has started (its car is spawned, its clock at zero): a recorder opens a new
/// segment on it. Read it in [`super::SimSystems::RunStarted`].
#[derive(Message, Clone, Debug)]
pub struct RunStarted {
    /// The new run's scene.
    pub scene: Scene,
    /// What started it.
    pub cause: RunCause,
    /// The tick the previous run had reached (0 for the first run).
    pub previous_run_ticks: u64,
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
    /// The cause in words, for event lists.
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

/// The car of the current run as it was spawned (a reset spawns it again).
#[derive(Resource, Clone)]
pub struct CarTemplate(pub Car);

/// A restart waiting for rapier to drop the old body (its removal is synced in PostUpdate).
#[derive(Resource, Default)]
pub(super) struct PendingRestart(pub(super) Option<Restart>);

/// Whether rapier has stepped since the pad was spawned. Its query structures (the broad phase's
/// tree) only hold a collider after a step, and a car whose first suspension rays missed the pad
/// would start differently from one spawned later: every car, the first one too, waits for this.
#[derive(Resource, Default)]
pub(super) struct PadQueryable(pub(super) bool);

pub(super) fn mark_pad_queryable(mut queryable: ResMut<PadQueryable>) {
    queryable.0 = true;
}

/// Starts every run, the first one too, so that a run is the same bit for bit however it began
/// (a replay re-simulates each segment of a drive in a fresh app). A restart takes two frames:
/// first the old car is despawned and the physics held, so rapier removes its body; then the new
/// car starts on a world with only the pad in it, exactly like a fresh app's once it has stepped.
#[allow(clippy::too_many_arguments)]
pub(super) fn restart(
    mut commands: Commands,
    mut restarts: MessageReader<Restart>,
    mut started: MessageWriter<RunStarted>,
    mut pending: ResMut<PendingRestart>,
    pad_queryable: Res<PadQueryable>,
    mut status: ResMut<SimStatus>,
    cars: Query<Entity, With<Car>>,
    mut rapier_config: Query<&mut RapierConfiguration>,
    mut time_fixed: ResMut<Time<Fixed>>,
    mut timestep: ResMut<TimestepMode>,
    mut source: ResMut<CommandSource>,
    mut command: ResMut<DriveCommand>,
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
        // The new run's writer from its first tick: the timeline unless the restart names another.
        *source = r.source;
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
    started.write(RunStarted {
        scene: r.settings.scene.clone(),
        cause: r.cause,
        previous_run_ticks: clock.tick,
    });
    generation.0 += 1;
    commands.insert_resource(Telemetry::for_run(&r.settings, &r.car));
    commands.insert_resource(SimClock::default());
    commands.insert_resource(SimStatus::default());
    commands.insert_resource(CarTemplate(r.car.clone()));
    // The pad's surface is the scene's, from the run's first tick.
    commands.insert_resource(PadSurface(r.settings.scene.surface.clone()));
    commands.insert_resource(r.settings);
    spawn_car(&mut commands, r.car);
}
