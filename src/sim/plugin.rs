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
        .add_plugins(RapierPhysicsPlugin::<NoUserData>::default().in_fixed_schedule())
        .init_resource::<PadQueryable>()
        .configure_sets(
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
                )
                    .chain()
                    .in_set(SimSystems::Vehicle),
            ),
        );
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
    use crate::sim::{build_car, headless_app};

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

    #[test]
    fn two_unordered_writers_of_the_command_stop_the_app_from_starting() {
        // Which writer wins would depend on the executor's order: a replay could no longer
        // promise bit for bit, so the fixed schedule refuses to build.
        assert!(run_with_two_writers(false).is_err());
        // The same two, ordered, are fine: the failure above is the ambiguity, nothing else.
        assert!(run_with_two_writers(true).is_ok());
    }
}
