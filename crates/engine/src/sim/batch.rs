//! The batch runner: many scenes as many cars in one headless App on the shared pad, so that
//! Bevy's schedule (executor, rapier's sync systems, query and resource look-ups) and rapier's
//! own per-step work are paid once a tick for all of them instead of once per car.
//!
//! Each car keeps its run to itself: its own [`CarCommand`] and [`CarSurface`] on its entity
//! (which the vehicle systems read in place of the single-car app's resources), and its own
//! [`CarRun`] slot with the settings, clock, status and telemetry (maneuver trace, course and
//! cones among them) that are resources in the single-car app. The tick's arithmetic is the same
//! functions the single-car app runs ([`timeline_step`], [`sample_tick`], the vehicle systems),
//! and cars never touch each other (the cars' collision group meets only the pad's, and the
//! suspension rays see fixed colliders only), so every car's telemetry is bit for bit the one
//! of its scene run alone (the test `a_batch_gives_each_car_its_solo_run_bit_for_bit`). A car
//! whose run is over is despawned at once and costs nothing while the others run on.
//!
//! Scenes with different physics steps cannot share a rapier step: [`run_batch`] groups them by
//! step and runs one app per group.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy_rapier3d::prelude::Velocity;

use super::plugin::{SimSystems, physics_tick};
use super::restart::PadQueryable;
use super::runner::{finish_headless, headless_base};
use super::settings::{SimClock, SimSettings, StopAtTick};
use super::source::timeline_step;
use super::stop::SimStatus;
use super::telemetry::{RunState, Telemetry, sample_tick};
use crate::scene::Scene;
use crate::vehicle::{Car, CarCommand, CarSurface, spawn_car};

/// Cars in one batch for the callers that run many scenes (the sweep, the paper's studies). Each
/// car's cost is its own but for the app's per-tick cost (Bevy's schedule, rapier's pipeline),
/// which the batch shares. Callgrind, instructions per car-tick of a 5 s sweep
/// (`benches/profiles/cg/`): 36.1 k at 16 cars, 34.6 k at 32, 33.8 k at 64. Before the body
/// shells were gated (`vehicle::gate_body_shells`) rapier's broad phase met every pair of cars
/// (all start at the origin) and grew as N squared, which had stopped the gain at 16; now it
/// does not. 32 takes most of what is left, at half the memory a batch's telemetry holds at 64
/// (every car keeps its history until the batch ends).
pub const BATCH_CARS: usize = 32;

/// One car's run in a batch: what the single-car app keeps in its resources.
#[derive(Component)]
struct CarRun {
    /// The car's place in the batch's input.
    slot: usize,
    settings: SimSettings,
    clock: SimClock,
    status: SimStatus,
    telemetry: Telemetry,
}

/// The batch's cars waiting for the pad (every car starts on a pad rapier has stepped with, as
/// the single-car app's first car does), and the finished runs by slot.
#[derive(Resource, Default)]
struct BatchSlots {
    waiting: Vec<(usize, SimSettings, Car)>,
    finished: Vec<Option<(Telemetry, SimStatus, u64)>>,
    running: usize,
}

/// A batch car's run that has reached its end.
pub struct BatchRun {
    /// The run's telemetry.
    pub telemetry: Telemetry,
    /// How the run ended.
    pub status: SimStatus,
    /// Ticks the car ran (the launch included).
    pub ticks: u64,
    /// This car's share of the batch's wall-clock time, start-up included (s): the batch's time
    /// split in proportion to the ticks each car ran.
    pub wall_time_s: f64,
    /// (simulated s, this car's share of the stepping wall s), as
    /// [`super::FinishedRun::stepping_s`]; `None` when the batch fitted in one update.
    pub stepping_s: Option<(f64, f64)>,
    /// Names of the driveline's actuators ("B1", "C2", ...; "a1"/"a2" when it has none).
    pub actuator_names: [String; 2],
}

/// Runs every (scene, car) to its end, the scenes of one physics step as cars of one app, and
/// returns the runs in input order. Once the [`super::Interrupt`] in force is requested the
/// batch stops where it is: the cars still running (or waiting) come back cut short.
pub fn run_batch(runs: Vec<(Scene, Car)>) -> Vec<BatchRun> {
    let mut groups: BTreeMap<Duration, Vec<(usize, SimSettings, Car)>> = BTreeMap::new();
    for (slot, (scene, car)) in runs.into_iter().enumerate() {
        let settings = SimSettings::new(scene);
        groups
            .entry(settings.step)
            .or_default()
            .push((slot, settings, car));
    }
    let mut out: Vec<Option<BatchRun>> = Vec::new();
    for (step, group) in groups {
        for (slot, run) in run_group(step, group) {
            if out.len() <= slot {
                out.resize_with(slot + 1, || None);
            }
            out[slot] = Some(run);
        }
    }
    out.into_iter()
        .map(|r| r.expect("every slot of the batch ran"))
        .collect()
}

/// The app of a batch whose scenes all have the same physics step (not yet updated; each update
/// runs 100 ms of every car's run), for a benchmark; [`run_batch`] runs it to the end. Fails,
/// naming the two scenes, when their steps differ.
pub fn batch_headless_app(runs: Vec<(Scene, Car)>) -> anyhow::Result<App> {
    let group: Vec<(usize, SimSettings, Car)> = runs
        .into_iter()
        .enumerate()
        .map(|(slot, (scene, car))| (slot, SimSettings::new(scene), car))
        .collect();
    let step = group.first().map_or(Duration::from_millis(5), |g| g.1.step);
    if let Some((_, other, _)) = group.iter().find(|g| g.1.step != step) {
        anyhow::bail!(
            "batch: scene {} has step_s {} s, the first scene {} s; a batch's scenes share one \
             step",
            other.scene.name,
            other.dt_s(),
            step.as_secs_f64()
        );
    }
    let slots = group.len();
    Ok(batch_app(step, group, slots))
}

/// Runs one group of the same step in one app.
fn run_group(step: Duration, group: Vec<(usize, SimSettings, Car)>) -> Vec<(usize, BatchRun)> {
    let names: Vec<(usize, [String; 2])> = group
        .iter()
        .map(|(slot, _, car)| (*slot, actuator_names(car)))
        .collect();
    let slots = names.iter().map(|(s, _)| s + 1).max().unwrap_or(0);
    let mut app = batch_app(step, group, slots);
    let start = Instant::now();
    let mut stepping_from: Option<Instant> = None;
    let mut interrupted = false;
    loop {
        app.update();
        let batch = app.world().resource::<BatchSlots>();
        if batch.waiting.is_empty() && batch.running == 0 {
            break;
        }
        if super::interrupt::requested() {
            interrupted = true;
            break;
        }
        stepping_from.get_or_insert_with(Instant::now);
    }
    let wall_s = start.elapsed().as_secs_f64();
    let stepping_wall_s = stepping_from.map(|t0| t0.elapsed().as_secs_f64());
    let mut batch = app.world_mut().resource_mut::<BatchSlots>();
    let finished = std::mem::take(&mut batch.finished);
    let total_ticks: u64 = finished.iter().flatten().map(|(_, _, t)| *t).sum();
    let share = |ticks: u64| {
        if total_ticks > 0 {
            ticks as f64 / total_ticks as f64
        } else {
            0.0
        }
    };
    let dt = step.as_secs_f64();
    let mut finished = finished;
    names
        .into_iter()
        .map(|(slot, actuator_names)| {
            // Only an interrupted batch leaves cars unfinished; their runs are cut short.
            let (telemetry, status, ticks) = finished[slot].take().unwrap_or_else(|| {
                assert!(interrupted, "car {slot} of the batch did not finish");
                Default::default()
            });
            let run = BatchRun {
                telemetry,
                status,
                ticks,
                wall_time_s: wall_s * share(ticks),
                stepping_s: stepping_wall_s.map(|w| (ticks as f64 * dt, w * share(ticks))),
                actuator_names,
            };
            (slot, run)
        })
        .collect()
}

fn actuator_names(car: &Car) -> [String; 2] {
    std::array::from_fn(|a| {
        car.driveline
            .actuators
            .get(a)
            .map_or_else(|| format!("a{}", a + 1), |x| x.name.clone())
    })
}

/// The headless app of one batch: the pad, rapier at the step, the tick's sets as
/// [`super::SimPlugin`] orders them, and the batch's own per-car systems.
fn batch_app(step: Duration, group: Vec<(usize, SimSettings, Car)>, slots: usize) -> App {
    let mut app = headless_base();
    physics_tick(&mut app, step, |sets| sets);
    app.insert_resource(BatchSlots {
        waiting: group,
        finished: (0..slots).map(|_| None).collect(),
        running: 0,
    })
    .add_systems(PreUpdate, spawn_cars)
    .add_systems(
        FixedUpdate,
        (
            batch_timeline.in_set(SimSystems::Timeline),
            batch_sample.in_set(SimSystems::Sample),
        ),
    );
    finish_headless(&mut app);
    app
}

/// Spawns the waiting cars once rapier has stepped with the pad, each with its own run.
fn spawn_cars(
    mut commands: Commands,
    mut batch: ResMut<BatchSlots>,
    pad_queryable: Res<PadQueryable>,
) {
    if !pad_queryable.0 || batch.waiting.is_empty() {
        return;
    }
    for (slot, settings, car) in std::mem::take(&mut batch.waiting) {
        let run = CarRun {
            slot,
            telemetry: Telemetry::for_run(&settings, &car),
            clock: SimClock::default(),
            status: SimStatus::default(),
            settings,
        };
        let surface = CarSurface(run.settings.scene.surface.clone());
        let car = spawn_car(&mut commands, car);
        commands
            .entity(car)
            .insert((run, CarCommand::default(), surface));
        batch.running += 1;
    }
}

/// Each car's timeline writes its own command (a batch has no driver and no replay).
fn batch_timeline(mut cars: Query<(&mut CarRun, &mut CarCommand)>) {
    for (mut run, mut command) in &mut cars {
        let run = &mut *run;
        command.0 = timeline_step(&run.settings, run.clock, &mut run.telemetry);
    }
}

/// Each car's sample and stop decision; a finished car hands its run to [`BatchSlots`] and is
/// despawned (with its collider), so it costs nothing while the others run on.
fn batch_sample(
    mut commands: Commands,
    mut batch: ResMut<BatchSlots>,
    mut cars: Query<(
        Entity,
        &mut CarRun,
        &CarCommand,
        &Car,
        &Transform,
        &Velocity,
    )>,
) {
    for (entity, mut run, command, car, tf, vel) in &mut cars {
        let run = &mut *run;
        let state = RunState {
            settings: &run.settings,
            clock: &mut run.clock,
            status: &mut run.status,
            telemetry: &mut run.telemetry,
            stop_at: StopAtTick::default(),
        };
        if sample_tick(state, &command.0, car, tf, vel) {
            let telemetry = std::mem::take(&mut run.telemetry);
            let status = std::mem::take(&mut run.status);
            batch.finished[run.slot] = Some((telemetry, status, run.clock.tick));
            batch.running -= 1;
            commands.entity(entity).despawn();
        }
    }
}
