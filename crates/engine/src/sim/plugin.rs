//! [`SimPlugin`]: resources, rapier at the scene's step, and the tick's ordered system sets.

use std::time::Duration;

use bevy::ecs::schedule::{
    InternedSystemSet, LogLevel, ScheduleBuildSettings, ScheduleConfigs, ScheduleLabel,
    SingleThreadedExecutor,
};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

use super::restart::{
    CarTemplate, PadQueryable, PendingRestart, Restart, RunCause, RunGeneration, RunStarted,
    mark_pad_queryable, restart,
};
use super::settings::{SimClock, SimSettings, StopAtTick};
use super::source::{CommandSource, timeline_command};
use super::stop::{SimStatus, running};
use super::telemetry::{Telemetry, take_sample};
use crate::vehicle::{self, Car, DriveCommand};

/// The simulation's system sets, in tick order. `Command`, `CommandReady`, `Sampled` (in
/// `FixedUpdate`) and `RunStarted` (in `PreUpdate`) are hooks, empty by default, for features
/// outside sim; the others hold sim's own systems.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSystems {
    /// The scene's maneuver writes the command (while [`CommandSource::Timeline`]).
    Timeline,
    /// Hook: a source other than the timeline writes the command (only while its
    /// [`CommandSource`] is in force).
    Command,
    /// Hook: the tick's command is final; read it here.
    CommandReady,
    /// The car: suspension, tires and driveline, forces onto the body.
    Vehicle,
    /// After rapier's step: the clock, this tick's sample, the stop decision.
    Sample,
    /// Hook: this tick's sample is taken; read it here.
    Sampled,
    /// `PreUpdate`: a pending restart starts its run.
    Restart,
    /// Hook, `PreUpdate`: after [`SimSystems::Restart`], where [`RunStarted`] can be read.
    RunStarted,
}

/// Adds everything the physics needs; the headless runner and the window both add it.
pub struct SimPlugin {
    /// The first run's settings.
    pub settings: SimSettings,
    /// The first run's car.
    pub car: Car,
}

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        physics_tick(app, self.settings.step, |sets| sets.run_if(running));
        app.insert_resource(self.settings.clone())
            .insert_resource(CarTemplate(self.car.clone()))
            .insert_resource(Telemetry::for_run(&self.settings, &self.car))
            .init_resource::<SimClock>()
            .init_resource::<SimStatus>()
            .init_resource::<DriveCommand>()
            .init_resource::<CommandSource>()
            .init_resource::<StopAtTick>()
            .init_resource::<RunGeneration>()
            .add_message::<Restart>()
            .add_message::<RunStarted>()
            .insert_resource(PendingRestart(Some(Restart::new(
                self.settings.scene.clone(),
                self.car.clone(),
                RunCause::Start,
            ))))
            .configure_sets(
                PreUpdate,
                (SimSystems::Restart, SimSystems::RunStarted).chain(),
            )
            .add_systems(PreUpdate, restart.in_set(SimSystems::Restart))
            .add_systems(
                FixedUpdate,
                (
                    timeline_command
                        .in_set(SimSystems::Timeline)
                        .run_if(resource_equals(CommandSource::Timeline)),
                    take_sample.in_set(SimSystems::Sample),
                ),
            );
    }

    fn finish(&self, app: &mut App) {
        deterministic_schedules(app);
    }
}

/// What the single-car app ([`SimPlugin`]) and a batch ([`super::run_batch`]) share: the fixed
/// step, rapier at that step, the pad (spawned at `Startup`; cars wait for [`PadQueryable`]), the
/// vehicle's systems, and the tick's sets in order around rapier's. `gate` decorates the sets
/// before and after rapier (the single-car app runs them only while its run is on; a batch's
/// cars finish one by one, so it leaves them as they are). The source of each car's command
/// (`SimSystems::Timeline`) and its sample (`SimSystems::Sample`) are the caller's.
pub(super) fn physics_tick(
    app: &mut App,
    step: Duration,
    gate: impl Fn(ScheduleConfigs<InternedSystemSet>) -> ScheduleConfigs<InternedSystemSet>,
) {
    app.insert_resource(Time::<Fixed>::from_duration(step))
        .insert_resource(TimestepMode::Fixed {
            dt: step.as_secs_f64() as f32,
            substeps: 1,
        })
        .init_resource::<PadQueryable>();
    if app.world().contains_resource::<LeanRapier>() {
        lean_rapier(app);
    } else {
        app.add_plugins(RapierPhysicsPlugin::<NoUserData>::default().in_fixed_schedule());
    }
    app.configure_sets(
        FixedUpdate,
        gate(
            (
                SimSystems::Timeline,
                SimSystems::Command,
                SimSystems::CommandReady,
                SimSystems::Vehicle,
            )
                .chain()
                .before(PhysicsSet::SyncBackend),
        ),
    )
    .configure_sets(
        FixedUpdate,
        gate(
            (SimSystems::Sample, SimSystems::Sampled)
                .chain()
                .after(PhysicsSet::Writeback),
        ),
    )
    .add_systems(Startup, spawn_world)
    .add_systems(
        FixedUpdate,
        (
            mark_pad_queryable
                .after(PhysicsSet::StepSimulation)
                .run_if(|q: Res<PadQueryable>| !q.0),
            (
                vehicle::suspension_rays,
                vehicle::tires_and_driveline,
                vehicle::apply_body_forces,
                vehicle::gate_body_shells,
            )
                .chain()
                .in_set(SimSystems::Vehicle),
        ),
    );
}

/// Present (inserted before [`SimPlugin`] or a batch is built) in a headless app: rapier runs with
/// only the systems that do something there ([`lean_rapier`]).
#[derive(Resource)]
pub(super) struct LeanRapier;

/// Rapier in `FixedUpdate` for a headless app: its own sets in their order and the same systems
/// the default setup (`RapierPhysicsPlugin::get_systems`) runs, in the same order, less those that
/// can do nothing in a headless run, whose ten are each a system run a tick (its queries'
/// archetype checks, its change detection) and some of them a command sync point:
/// - `setup_rapier_configuration`: gives a context without one its configuration; the one context
///   got it at `PreStartup`, from the same system.
/// - `update_character_controls`: no entity has a character controller.
/// - `on_add_entity_with_parent`, `on_change_context`: move entities between rapier contexts;
///   there is one.
/// - `init_joints`, `apply_joint_user_changes`: nothing has a joint.
/// - `apply_scale`: rescales a collider whose `Transform` scale changed; no scale ever differs
///   from 1 (the car's and the pad's shapes are spawned at scale 1 and only moved by rapier).
/// - `apply_initial_rigid_body_impulses`: nothing has an `ExternalImpulse`.
/// - `update_colliding_entities`: nothing has `CollidingEntities`.
/// - `writeback_mass_properties`: writes `ReadMassProperties`, which nothing reads.
///
/// What is kept is everything a run goes through: transform propagation (a new car's and its
/// collider's `GlobalTransform` before rapier takes them in), removals, the bodies' and colliders'
/// creation, the user changes (this tick's `ExternalForce` among them), the step, and the bodies'
/// writeback. Results are the default setup's, bit for bit (the reference replays, recorded in
/// the window, verify headless; `tests/batch.rs`); the window keeps the default setup.
fn lean_rapier(app: &mut App) {
    use bevy::transform::systems::{propagate_parent_transforms, sync_simple_transforms};
    use bevy_rapier3d::plugin::systems;
    use bevy_rapier3d::plugin::{RapierBevyComponentApply, RapierTransformPropagateSet};
    app.add_plugins(
        RapierPhysicsPlugin::<NoUserData>::default()
            .in_fixed_schedule()
            .with_default_system_setup(false),
    )
    .configure_sets(
        FixedUpdate,
        (
            PhysicsSet::SyncBackend,
            PhysicsSet::StepSimulation,
            PhysicsSet::Writeback,
        )
            .chain()
            .before(TransformSystems::Propagate),
    )
    .configure_sets(
        FixedUpdate,
        RapierTransformPropagateSet.in_set(PhysicsSet::SyncBackend),
    )
    .configure_sets(
        FixedUpdate,
        RapierBevyComponentApply.in_set(PhysicsSet::SyncBackend),
    )
    .add_systems(
        FixedUpdate,
        (
            (sync_simple_transforms, propagate_parent_transforms)
                .chain()
                .in_set(RapierTransformPropagateSet),
            (
                (
                    systems::sync_removals,
                    systems::init_rigid_bodies,
                    systems::init_colliders,
                )
                    .chain()
                    .in_set(PhysicsSet::SyncBackend),
                systems::apply_collider_user_changes.in_set(RapierBevyComponentApply),
                systems::apply_rigid_body_user_changes.in_set(RapierBevyComponentApply),
            )
                .chain(),
        )
            .chain(),
    )
    .add_systems(
        FixedUpdate,
        systems::step_simulation::<NoUserData>.in_set(PhysicsSet::StepSimulation),
    )
    .add_systems(
        FixedUpdate,
        systems::writeback_rigid_bodies.in_set(PhysicsSet::Writeback),
    )
    .add_systems(Startup, unoptimised_broad_phase);
}

/// Turns rapier's incremental BVH optimiser off in a headless app's broad phase (before the pad
/// or any car is in it). The optimiser rebuilds subtrees so that large scenes keep a good tree for
/// their queries; here the tree holds the pad and one leaf per car (17 at most in a batch), every
/// car's pairs but the pad's are filtered by collision group, and the suspension rays do not walk
/// the tree (`vehicle::ground_ray`), so its work bought nothing: 0.6-0.7 k instructions per
/// car-tick in a 16-car batch (callgrind, 5 s and 30 s sweeps). The tree's shape only decides the
/// order in which candidate pairs are found, and each car meets only the pad, so the results are
/// the same bit for bit (`the_lean_headless_rapier_gives_the_default_setups_run_bit_for_bit`, the
/// reference replays, the sweeps' `results.csv`). The window keeps rapier's default.
fn unoptimised_broad_phase(mut contexts: Query<&mut RapierContextSimulation>) {
    use bevy_rapier3d::rapier::geometry::{BroadPhaseBvh, BvhOptimizationStrategy};
    for mut c in &mut contexts {
        c.broad_phase = BroadPhaseBvh::with_optimization_strategy(BvhOptimizationStrategy::None);
    }
}

/// The pad only: the first car comes through the restart path once rapier has stepped with it.
fn spawn_world(mut commands: Commands) {
    vehicle::spawn_pad(&mut commands);
}

/// The fixed-step schedules run on one thread (one car is far too little work to share between
/// threads: the hand-offs cost more than the systems, and other scenes or the renderer want the
/// cores) and refuse to build with an unordered pair of systems whose order could change a result
/// (ambiguity detection as an error, as avian's physics schedule does), since replays promise bit
/// for bit. [`SimPlugin`] applies it when the app finishes building; a schedule added later can
/// be given it by calling this again.
pub fn deterministic_schedules(app: &mut App) {
    use bevy::app::{FixedFirst, FixedLast, FixedPostUpdate, FixedPreUpdate};
    let labels = [
        FixedFirst.intern(),
        FixedPreUpdate.intern(),
        FixedUpdate.intern(),
        FixedPostUpdate.intern(),
        FixedLast.intern(),
    ];
    let mut schedules = app.world_mut().resource_mut::<Schedules>();
    for label in labels {
        if let Some(schedule) = schedules.get_mut(label) {
            schedule.set_executor(SingleThreadedExecutor::new());
            schedule.set_build_settings(ScheduleBuildSettings {
                ambiguity_detection: LogLevel::Error,
                ..schedule.get_build_settings()
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use std::panic::{AssertUnwindSafe, catch_unwind};

    use super::*;
    use crate::scene::Scene;
    use crate::sim::{SimSettings, SimStatus, Telemetry, build_car, headless_app};

    fn steer_left(mut c: ResMut<DriveCommand>) {
        c.steer_deg = 1.0;
    }

    fn steer_right(mut c: ResMut<DriveCommand>) {
        c.steer_deg = -1.0;
    }

    /// Runs a few updates of a headless app whose `Command` hook has both writers, ordered or not.
    fn run_with_two_writers(ordered: bool) -> std::thread::Result<()> {
        let scene = Scene::default();
        let car = build_car(&scene).unwrap();
        let mut app = headless_app(&scene, car, |app| {
            if ordered {
                app.add_systems(
                    FixedUpdate,
                    (steer_left, steer_right)
                        .chain()
                        .in_set(SimSystems::Command),
                );
            } else {
                app.add_systems(
                    FixedUpdate,
                    (steer_left, steer_right).in_set(SimSystems::Command),
                );
            }
        });
        catch_unwind(AssertUnwindSafe(|| {
            for _ in 0..3 {
                app.update();
            }
        }))
    }

    /// The names of the systems in `app`'s `FixedUpdate` (after an update built it).
    fn fixed_update_systems(app: &App) -> Vec<String> {
        let schedules = app.world().resource::<Schedules>();
        let schedule = schedules.get(FixedUpdate).expect("FixedUpdate exists");
        schedule
            .systems()
            .expect("the schedule is built")
            .map(|(_, system)| format!("{}", system.name()))
            .collect()
    }

    /// The app a window builds around [`SimPlugin`] (rapier's default system setup), without the
    /// window: the reference the headless app's leaner rapier must equal.
    fn default_setup_app(scene: &Scene, car: Car, setup: impl FnOnce(&mut App)) -> App {
        use bevy::app::ScheduleRunnerPlugin;
        use bevy::time::TimeUpdateStrategy;
        let mut app = App::new();
        app.add_plugins((
            MinimalPlugins.build().disable::<ScheduleRunnerPlugin>(),
            TransformPlugin,
            SimPlugin {
                settings: SimSettings::new(scene.clone()),
                car,
            },
        ))
        .insert_resource(TimeUpdateStrategy::ManualDuration(
            std::time::Duration::from_millis(100),
        ));
        setup(&mut app);
        app.finish();
        app.cleanup();
        app
    }

    /// Rapier's systems that can do nothing in a headless run (`lean_rapier` says why).
    const IDLE_HEADLESS: [&str; 10] = [
        "::setup_rapier_configuration",
        "::update_character_controls",
        "::on_add_entity_with_parent",
        "::on_change_context",
        "::init_joints",
        "::apply_joint_user_changes",
        "::apply_scale",
        "::apply_initial_rigid_body_impulses",
        "::update_colliding_entities",
        "::writeback_mass_properties",
    ];

    /// Rapier's systems a run goes through.
    const KEPT: [&str; 9] = [
        "::sync_simple_transforms",
        "::propagate_parent_transforms",
        "::sync_removals",
        "::init_rigid_bodies",
        "::init_colliders",
        "::apply_collider_user_changes",
        "::apply_rigid_body_user_changes",
        "::step_simulation<()>",
        "::writeback_rigid_bodies",
    ];

    #[test]
    fn the_headless_tick_runs_none_of_rapiers_systems_that_do_nothing_there() {
        let scene = Scene::default();
        let car = build_car(&scene).unwrap();
        let mut lean = headless_app(&scene, car.clone(), |_| {});
        let mut full = default_setup_app(&scene, car, |_| {});
        // The first update builds the schedules, the second runs fixed ticks.
        for _ in 0..2 {
            lean.update();
            full.update();
        }
        let (lean, full) = (fixed_update_systems(&lean), fixed_update_systems(&full));
        let count =
            |systems: &[String], name: &str| systems.iter().filter(|s| s.ends_with(name)).count();
        for name in IDLE_HEADLESS {
            // The window's default setup has each (so the names are rapier's own) ...
            assert_eq!(count(&full, name), 1, "{name} in {full:#?}");
            // ... and the headless tick none.
            assert_eq!(count(&lean, name), 0, "{name} in {lean:#?}");
        }
        for name in KEPT {
            assert_eq!(count(&full, name), 1, "{name} in {full:#?}");
            assert_eq!(count(&lean, name), 1, "{name} in {lean:#?}");
        }
        // Nothing else of rapier's or Bevy's runs headless but the kept ones and sync points.
        let other: Vec<&String> = lean
            .iter()
            .filter(|s| {
                !s.starts_with(concat!(env!("CARGO_CRATE_NAME"), "::"))
                    && !s.ends_with("apply_deferred")
                    && !KEPT.iter().any(|k| s.ends_with(k))
            })
            .collect();
        assert!(other.is_empty(), "{other:#?}");
    }

    /// The car's pose and velocity, every tick, as bits.
    #[derive(Resource, Default)]
    struct BodyTrace(Vec<[u32; 13]>);

    fn trace_body(mut trace: ResMut<BodyTrace>, cars: Query<(&Transform, &Velocity), With<Car>>) {
        for (tf, v) in &cars {
            let mut bits = [0u32; 13];
            let values = tf
                .translation
                .to_array()
                .into_iter()
                .chain(tf.rotation.to_array())
                .chain(v.linear.to_array())
                .chain(v.angular.to_array());
            for (b, x) in bits.iter_mut().zip(values) {
                *b = x.to_bits();
            }
            trace.0.push(bits);
        }
    }

    /// Runs `scene` to its end in `app`, restarting it once (a reset, as the window's R key does)
    /// after `reset_after` updates; returns the body's trace and the final telemetry's text.
    fn run_with_reset(mut app: App, scene: &Scene, reset_after: usize) -> (Vec<[u32; 13]>, String) {
        let car = build_car(scene).unwrap();
        for update in 0..10_000 {
            app.update();
            if update == reset_after {
                app.world_mut().write_message(Restart::new(
                    scene.clone(),
                    car.clone(),
                    RunCause::Reset,
                ));
            }
            if update > reset_after + 2 && app.world().resource::<SimStatus>().finished {
                break;
            }
        }
        let world = app.world();
        (
            world.resource::<BodyTrace>().0.clone(),
            format!("{:?}", world.resource::<Telemetry>()),
        )
    }

    #[test]
    fn the_lean_headless_rapier_gives_the_default_setups_run_bit_for_bit() {
        let add_trace = |app: &mut App| {
            app.init_resource::<BodyTrace>()
                .add_systems(FixedUpdate, trace_body.in_set(SimSystems::Sampled));
        };
        let mut spinner = Scene {
            duration_s: 4.0,
            ..Scene::default()
        };
        spinner.maneuver.launch_s = 3.0;
        spinner.maneuver.target_speed_kmh = crate::scene::Schedule::constant(110.0);
        spinner.maneuver.steer_deg = crate::scene::Schedule {
            initial: 0.0,
            points: vec![(0.5, 25.0)],
            ..crate::scene::Schedule::default()
        };
        for scene in [Scene::default(), spinner] {
            let car = build_car(&scene).unwrap();
            let lean = run_with_reset(headless_app(&scene, car.clone(), add_trace), &scene, 7);
            let full = run_with_reset(default_setup_app(&scene, car, add_trace), &scene, 7);
            // Two runs' worth of ticks (the reset's), each one's pose and velocity the same.
            assert!(lean.0.len() > 200, "{} ticks", lean.0.len());
            assert!(lean.0 == full.0, "{}: the bodies part", scene.name);
            assert_eq!(lean.1, full.1, "{}", scene.name);
        }
    }

    #[test]
    fn two_unordered_writers_of_the_command_stop_the_app_from_starting() {
        // Which writer wins would depend on the executor's order: a replay could no longer
        // promise bit for bit, so the fixed schedule refuses to build.
        assert!(run_with_two_writers(false).is_err());
        // The same two, ordered, are fine: the failure above is the ambiguity, nothing else.
        assert!(run_with_two_writers(true).is_ok());
    }
}
