//! [`CarSnapshot`]: one car's whole state between two ticks, taken from a [`super::Stepper`] or a
//! [`super::BatchStepper`] car and put back into either (`Stepper::snapshot` / `restore`,
//! `BatchStepper::snapshot_car` / `restore_car`), so that many runs can go on from one state: the
//! Gymnasium environments start every episode from the car at speed after its launch, without
//! running the launch again.
//!
//! What it holds is everything a tick reads of the car's run: the run's settings, clock, status
//! and telemetry (the latest sample, which the next one's lateral acceleration and heading are
//! taken from; the maneuver trace; the energy tally), the command in force, the car's own state
//! (driveline, wheels, tires, suspension, controller) and the rigid body's pose and velocity.
//!
//! Restoring spawns the car anew with that state; rapier makes its body at the next tick from
//! the pose and velocity, as it makes every new car's. The pose reaches rapier through Bevy's
//! `GlobalTransform` (an affine matrix, turned back into a rotation by rapier's sync), so a
//! restored run is the run it was taken from only to that rounding of the body's attitude, not
//! bit for bit; two restores of one snapshot, in a stepper or in any slot of a batch, give the
//! same run bit for bit (the tests `a_snapshot_restores_to_the_same_run_wherever_it_is_restored`
//! and `a_restored_run_stays_within_rounding_of_the_run_it_was_taken_from`).

use bevy::prelude::*;
use bevy_rapier3d::prelude::Velocity;

use super::settings::{SimClock, SimSettings};
use super::stop::SimStatus;
use super::telemetry::{Sample, Telemetry};
use crate::scene::Scene;
use crate::vehicle::{Car, DriveCommand, spawn_car};

/// One car's whole state between two ticks; see the module docs.
#[derive(Debug, Clone)]
pub struct CarSnapshot {
    pub(super) settings: SimSettings,
    pub(super) clock: SimClock,
    pub(super) status: SimStatus,
    pub(super) telemetry: Telemetry,
    pub(super) command: DriveCommand,
    pub(super) car: Car,
    pub(super) transform: Transform,
    pub(super) velocity: Velocity,
}

impl CarSnapshot {
    /// The run's scene.
    pub fn scene(&self) -> &Scene {
        &self.settings.scene
    }

    /// Ticks the run had taken.
    pub fn tick(&self) -> u64 {
        self.clock.tick
    }

    /// Scene time the next tick starts at (s).
    pub fn time_s(&self) -> f64 {
        self.settings.time_at(self.clock.tick)
    }

    /// The latest sample (`None` before the first tick).
    pub fn sample(&self) -> Option<&Sample> {
        self.telemetry.latest.as_ref()
    }

    /// The car's parts of a snapshot, from its entity; `None` when the entity is not a car.
    pub(super) fn car_of(world: &World, entity: Entity) -> Option<(Car, Transform, Velocity)> {
        let e = world.get_entity(entity).ok()?;
        Some((
            e.get::<Car>()?.clone(),
            *e.get::<Transform>()?,
            *e.get::<Velocity>()?,
        ))
    }

    /// Spawns the snapshot's car (its body comes at the next tick, from the pose and velocity)
    /// with `extra` components, and returns its entity.
    pub(super) fn spawn(&self, world: &mut World, extra: impl Bundle) -> Entity {
        let mut commands = world.commands();
        let entity = spawn_car(&mut commands, self.car.clone());
        commands.entity(entity).insert((
            self.transform,
            GlobalTransform::from(self.transform),
            self.velocity,
            extra,
        ));
        world.flush();
        entity
    }
}
