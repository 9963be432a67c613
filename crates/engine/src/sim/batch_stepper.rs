//! [`BatchStepper`]: many cars driven from outside in one app, one call a step for all of them
//! (a vectorized Gymnasium environment), on the batch engine's sets ([`super::run_batch`]).
//!
//! Each car keeps its run to itself, as a batch car does: its own command ([`CarCommand`]) and
//! surface ([`CarSurface`]) on its entity, its own settings, clock, status and telemetry in its
//! slot ([`BatchCar`]), and the same per-run arithmetic as the single-car app. Cars never touch
//! each other (their collision group meets only the pad's, the suspension rays see fixed
//! colliders only), so each car's run is, bit for bit, the one a [`super::Stepper`] of its scene
//! with the same commands gives, whatever the others do; [`BatchStepper::reset_car`] puts a fresh
//! car of a scene in one slot (the environment's autoreset) without disturbing the others. A
//! car whose run has ended is despawned at once (it costs nothing while the others run on) and
//! keeps its last state until its slot is reset; its commands are checked but not used.
//!
//! The commands, their units and ranges are [`StepCommand`]'s. All scenes of a batch share one
//! physics step (one rapier step for every car).

use std::time::Duration;

use bevy::prelude::*;
use bevy_rapier3d::prelude::Velocity;

use super::plugin::{SimSystems, physics_tick};
use super::runner::{build_car, finish_headless, headless_base};
use super::settings::{SimClock, SimSettings, StopAtTick};
use super::snapshot::CarSnapshot;
use super::stepper::{StepCommand, StepError, StepOutcome, run_ticks, start_with_the_pad, update};
use super::stop::SimStatus;
use super::telemetry::{RunState, Sample, Telemetry, sample_tick};
use crate::scene::{Scene, validate_scene};
use crate::vehicle::{Car, CarCommand, CarSurface, DriveCommand, spawn_car};

/// One car's run in a [`BatchStepper`]: what a [`super::Stepper`] keeps in its app's resources.
pub struct BatchCar {
    settings: SimSettings,
    clock: SimClock,
    status: SimStatus,
    telemetry: Telemetry,
    /// The car as it starts (its limits check the commands).
    car: Car,
    /// The car's entity while its run is on.
    entity: Option<Entity>,
}

impl BatchCar {
    /// The state after the last tick (`None` before the first).
    pub fn sample(&self) -> Option<&Sample> {
        self.telemetry.latest.as_ref()
    }

    /// Ticks run since this car's run started.
    pub fn tick(&self) -> u64 {
        self.clock.tick
    }

    /// Scene time after the last tick (s; `-launch_s` before the first tick).
    pub fn time_s(&self) -> f64 {
        self.settings.time_at(self.clock.tick)
    }

    /// What the run has seen and whether it is over.
    pub fn status(&self) -> &SimStatus {
        &self.status
    }

    /// The run's telemetry.
    pub fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    /// The car's scene.
    pub fn scene(&self) -> &Scene {
        &self.settings.scene
    }

    /// The car as it starts its run.
    pub fn car(&self) -> &Car {
        &self.car
    }
}

/// The batch's runs, by slot.
#[derive(Resource, Default)]
struct Slots(Vec<BatchCar>);

/// A batch car's slot, on its entity.
#[derive(Component, Clone, Copy)]
struct Slot(usize);

/// Many cars stepped from outside in one app; see the module docs. It is `Send`, as
/// [`super::Stepper`] is.
pub struct BatchStepper {
    world: World,
    step: Duration,
}

impl BatchStepper {
    /// A batch of one car per scene (each checked as a scene file is), in order, every car on
    /// the pad and no tick run. Fails, naming the scene, when a scene is not valid, its car
    /// cannot be built, or its step differs from the first scene's; and when there is no scene.
    pub fn new(scenes: &[Scene]) -> anyhow::Result<Self> {
        let Some(first) = scenes.first() else {
            anyhow::bail!("a batch needs one scene or more (got none)");
        };
        let step = SimSettings::new(first.clone()).step;
        let cars = scenes
            .iter()
            .enumerate()
            .map(|(i, scene)| car_of(i, scene, step))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let mut app = headless_base();
        physics_tick(&mut app, step, |sets| sets);
        app.init_resource::<Slots>()
            .add_systems(FixedUpdate, sample_cars.in_set(SimSystems::Sample));
        finish_headless(&mut app);
        let world = start_with_the_pad(app);
        let mut batch = Self { world, step };
        for (scene, car) in scenes.iter().zip(cars) {
            batch.world.resource_mut::<Slots>().0.push(BatchCar {
                settings: SimSettings::new(scene.clone()),
                clock: SimClock::default(),
                status: SimStatus::default(),
                telemetry: Telemetry::default(),
                car,
                entity: None,
            });
        }
        for i in 0..scenes.len() {
            batch.spawn(i);
        }
        update(&mut batch.world);
        Ok(batch)
    }

    /// Cars in the batch.
    pub fn len(&self) -> usize {
        self.slots().len()
    }

    /// Whether the batch has no car (never: [`Self::new`] needs one).
    pub fn is_empty(&self) -> bool {
        self.slots().is_empty()
    }

    /// The batch's physics step (s), every car's.
    pub fn step_s(&self) -> f64 {
        self.step.as_secs_f64()
    }

    /// Car `i`'s run (`None` past the last car).
    pub fn car(&self, i: usize) -> Option<&BatchCar> {
        self.slots().get(i)
    }

    /// Every car's run, in slot order.
    pub fn cars(&self) -> impl Iterator<Item = &BatchCar> {
        self.slots().iter()
    }

    /// Runs `ticks` physics ticks of every car whose run is on, car `i` holding `commands[i]`;
    /// a car whose run ends on the way stops at that tick, the others run on. Refused before
    /// anything changes when a command is out of range (naming its car), when there is not one
    /// command per car, and when `ticks == 0`. The outcome's `ticks` is the number of ticks run,
    /// `finished` whether every car's run is over.
    pub fn step(&mut self, commands: &[StepCommand], ticks: u32) -> Result<StepOutcome, StepError> {
        let cars = self.len();
        if commands.len() != cars {
            return Err(StepError::CommandCount {
                commands: commands.len(),
                cars,
            });
        }
        let checked = self
            .slots()
            .iter()
            .zip(commands)
            .enumerate()
            .map(|(car, (run, c))| {
                c.to_drive_command(run.car.params.max_drive_torque_nm)
                    .map_err(|error| StepError::CarCommand { car, error })
            })
            .collect::<Result<Vec<DriveCommand>, StepError>>()?;
        if ticks == 0 {
            return Err(StepError::ZeroTicks);
        }
        let world = &mut self.world;
        let entities: Vec<Option<Entity>> = world
            .resource::<Slots>()
            .0
            .iter()
            .map(|r| r.entity)
            .collect();
        for (entity, command) in entities.into_iter().zip(checked) {
            if let Some(mut c) = entity.and_then(|e| world.get_mut::<CarCommand>(e)) {
                c.0 = command;
            }
        }
        let ran = run_ticks(world, ticks, |w| {
            w.resource::<Slots>().0.iter().all(|r| r.entity.is_none())
        });
        let finished = self.slots().iter().all(|r| r.status.finished);
        Ok(StepOutcome {
            ticks: ran,
            finished,
        })
    }

    /// Replaces car `i` with a fresh car of `scene` (checked as a scene file is; its step must be
    /// the batch's), its run from the start, bit for bit as a new [`super::Stepper`] of that
    /// scene would begin; the other cars are not disturbed. Fails, changing nothing, when there
    /// is no car `i` or the scene is refused.
    pub fn reset_car(&mut self, i: usize, scene: &Scene) -> anyhow::Result<()> {
        let cars = self.len();
        anyhow::ensure!(
            i < cars,
            "no car {i}: the batch has {cars} cars (0 to {})",
            cars - 1
        );
        let car = car_of(i, scene, self.step)?;
        let world = &mut self.world;
        let old = std::mem::replace(
            &mut world.resource_mut::<Slots>().0[i],
            BatchCar {
                settings: SimSettings::new(scene.clone()),
                clock: SimClock::default(),
                status: SimStatus::default(),
                telemetry: Telemetry::default(),
                car,
                entity: None,
            },
        );
        if let Some(e) = old.entity {
            world.despawn(e);
        }
        self.spawn(i);
        // As the single-car app starts a run: the car spawned in one update, its first tick later.
        update(&mut self.world);
        Ok(())
    }

    /// Car `i`'s whole state now ([`CarSnapshot`]), to go on from later in any slot of a batch
    /// or in a stepper. Fails when there is no car `i` or its run is over (its car is off the
    /// pad).
    pub fn snapshot_car(&self, i: usize) -> anyhow::Result<CarSnapshot> {
        let cars = self.len();
        let run = self
            .slots()
            .get(i)
            .ok_or_else(|| anyhow::anyhow!("no car {i}: the batch has {cars} cars"))?;
        let world = &self.world;
        let entity = run.entity.ok_or_else(|| {
            anyhow::anyhow!("car {i}: its run is over, its car is off the pad (nothing to take)")
        })?;
        let (car, transform, velocity) = CarSnapshot::car_of(world, entity)
            .ok_or_else(|| anyhow::anyhow!("car {i}: its entity holds no car"))?;
        Ok(CarSnapshot {
            settings: run.settings.clone(),
            clock: run.clock,
            status: run.status.clone(),
            telemetry: run.telemetry.clone(),
            command: world
                .get::<CarCommand>(entity)
                .map_or_else(DriveCommand::default, |c| c.0),
            car,
            transform,
            velocity,
        })
    }

    /// Puts car `i` in the state of `snapshot` (taken from a batch car or a stepper; its step
    /// must be the batch's): its run goes on from there, the other cars undisturbed. Fails,
    /// changing nothing, when there is no car `i` or the steps differ.
    pub fn restore_car(&mut self, i: usize, snapshot: &CarSnapshot) -> anyhow::Result<()> {
        let cars = self.len();
        anyhow::ensure!(i < cars, "no car {i}: the batch has {cars} cars");
        anyhow::ensure!(
            snapshot.settings.step == self.step,
            "the snapshot's step_s is {} s, the batch's {} s",
            snapshot.settings.dt_s(),
            self.step.as_secs_f64()
        );
        // The car as it starts: kept for the same scene, built for another.
        let same_scene = self.slots()[i].settings.scene == snapshot.settings.scene;
        let template = if same_scene {
            self.slots()[i].car.clone()
        } else {
            car_of(i, &snapshot.settings.scene, self.step)?
        };
        let world = &mut self.world;
        if let Some(e) = world.resource::<Slots>().0[i].entity {
            world.despawn(e);
        }
        world.resource_mut::<Slots>().0[i] = BatchCar {
            settings: snapshot.settings.clone(),
            clock: snapshot.clock,
            status: snapshot.status.clone(),
            telemetry: snapshot.telemetry.clone(),
            car: template,
            entity: None,
        };
        if !snapshot.status.finished {
            let surface = CarSurface(snapshot.settings.scene.surface.clone());
            let entity = snapshot.spawn(world, (Slot(i), CarCommand(snapshot.command), surface));
            world.resource_mut::<Slots>().0[i].entity = Some(entity);
        }
        Ok(())
    }

    /// The app's world.
    pub fn world(&self) -> &World {
        &self.world
    }

    fn slots(&self) -> &[BatchCar] {
        &self.world.resource::<Slots>().0
    }

    /// Spawns slot `i`'s car with a fresh run (its telemetry made for its scene and car).
    fn spawn(&mut self, i: usize) {
        let world = &mut self.world;
        let (car, surface) = {
            let mut slots = world.resource_mut::<Slots>();
            let run = &mut slots.0[i];
            run.telemetry = Telemetry::for_run(&run.settings, &run.car);
            (
                run.car.clone(),
                CarSurface(run.settings.scene.surface.clone()),
            )
        };
        let mut commands = world.commands();
        let entity = spawn_car(&mut commands, car);
        commands
            .entity(entity)
            .insert((Slot(i), CarCommand::default(), surface));
        world.flush();
        world.resource_mut::<Slots>().0[i].entity = Some(entity);
    }
}

impl std::fmt::Debug for BatchStepper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let cars: Vec<(&str, u64, bool)> = self
            .cars()
            .map(|c| (c.scene().name.as_str(), c.tick(), c.status().finished))
            .collect();
        f.debug_struct("BatchStepper")
            .field("step_s", &self.step_s())
            .field("cars (scene, tick, finished)", &cars)
            .finish_non_exhaustive()
    }
}

/// Car `i`'s scene checked and its car built, in a batch of step `step`.
fn car_of(i: usize, scene: &Scene, step: Duration) -> anyhow::Result<Car> {
    validate_scene(scene).map_err(|e| anyhow::anyhow!("car {i}, scene {}: {e}", scene.name))?;
    let own = SimSettings::new(scene.clone()).step;
    anyhow::ensure!(
        own == step,
        "car {i}, scene {}: step_s {} s, the batch's {} s (a batch's scenes share one step)",
        scene.name,
        own.as_secs_f64(),
        step.as_secs_f64()
    );
    build_car(scene).map_err(|e| e.context(format!("car {i}, scene {}", scene.name)))
}

/// Each running car's sample and stop decision ([`sample_tick`], as the single-car app takes
/// it); a car whose run is over is despawned (with its colliders).
fn sample_cars(
    mut commands: Commands,
    mut slots: ResMut<Slots>,
    cars: Query<(Entity, &Slot, &CarCommand, &Car, &Transform, &Velocity)>,
) {
    for (entity, slot, command, car, tf, vel) in &cars {
        let run = &mut slots.0[slot.0];
        let state = RunState {
            settings: &run.settings,
            clock: &mut run.clock,
            status: &mut run.status,
            telemetry: &mut run.telemetry,
            stop_at: StopAtTick::default(),
        };
        if sample_tick(state, &command.0, car, tf, vel) {
            run.entity = None;
            commands.entity(entity).despawn();
        }
    }
}
