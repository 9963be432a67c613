//! [`Stepper`]: one car driven from outside, tick by tick (a Python controller, a Gymnasium
//! environment, an FMU's communication step), on the same app and schedules as a headless run.
//!
//! The outside writes a [`StepCommand`] and asks for a number of physics ticks; the stepper
//! checks the command ([`CommandError`] names the field and what is allowed: a bad value never
//! reaches the physics), holds it over those ticks, and leaves the state in its telemetry's latest
//! [`Sample`]. The command sets, in the scene's units:
//! - the mean front road-wheel steer angle (degrees, positive left, within the steer lock
//!   +/-[`MAX_STEER_DEG`]);
//! - the drive ([`Drive`]): a target speed the speed controller holds (km/h, 0 to
//!   [`MAX_TARGET_SPEED_KMH`]), a throttle (a fraction -1..1 of the car's drive-torque limit
//!   `max_drive_torque_nm`), or a drive torque at the propshaft (N m, within that limit either
//!   way; applied as given, bit for bit: `DriveCommand::drive_torque_nm`, not a throttle
//!   fraction, which could round);
//! - the actuators ([`Actuators`]): each one's press-on force (N, 0 to [`MAX_ACTUATOR_FORCE_N`]),
//!   a yaw-moment request (N m, positive turning left, any finite value) that the yaw
//!   controller's allocator (`vehicle::allocate`) turns into forces, each at most the scene's
//!   `control.max_actuator_force_n`, or the yaw-rate controller of the scene's `control` (the
//!   closed loop, as `control: (mode: YawRate)` runs it). On SA and OD, which have no actuator,
//!   each of the three leaves the car passive.
//!
//! Determinism: a stepper runs the headless app [`super::headless_app`] builds, started as
//! [`super::run_to_end`] starts it (the pad stepped, then the car), and each tick is one run of
//! `FixedMain`'s schedules (`FixedFirst` to `FixedLast`) with [`Time<Fixed>`] advanced by the
//! scene's step, as Bevy's fixed loop runs them inside `app.update()`; what an update does
//! besides (the frame's time, transform propagation, which the headless rapier does inside the
//! tick again) changes no bit. So the same scene with the same commands gives, bit for bit, the
//! telemetry a headless run gives (the timeline's own commands fed tick by tick: `run_to_end`'s
//! telemetry; any commands, recorded by the replay recorder: what `replay::resimulate` gives),
//! however the ticks are grouped into steps, and [`Stepper::reset`] gives what a new stepper
//! gives. A step costs its ticks and nothing else: no frame is run per step.
//!
//! A step of 0 ticks is refused ([`StepError::ZeroTicks`]): a control period that rounds to no
//! tick is a caller's mistake better seen at once. A stepper is `Send` (it keeps the app's world,
//! not the `App`), so a binding may step it with its interpreter's lock released.
//!
//! A run ends as a headless run does ([`SimStatus`]: diverged, rolled over, spun, the scene's
//! `stop_after_turn_deg`, its `duration_s` reached); a step stops at the tick that ends it, and
//! the next step is refused ([`StepError::RunOver`]) until [`Stepper::reset`].

use std::time::Duration;

use bevy::app::FixedMainScheduleOrder;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

use bevy_rapier3d::prelude::RapierConfiguration;

use super::restart::{Restart, RunCause, RunGeneration};
use super::runner::{build_car, headless_app};
use super::settings::{SimClock, SimSettings};
use super::snapshot::CarSnapshot;
use super::source::CommandSource;
use super::stop::SimStatus;
use super::telemetry::{Sample, Telemetry};
use crate::scene::{
    MAX_ACTUATOR_FORCE_N, MAX_STEER_DEG, MAX_TARGET_SPEED_KMH, Scene, validate_scene,
};
use crate::vehicle::{Car, DriveCommand, PadSurface};

/// What drives the car forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The speed controller holds this speed (km/h, 0 to [`MAX_TARGET_SPEED_KMH`]).
    TargetSpeedKmh(f64),
    /// A fraction of the car's drive-torque limit `max_drive_torque_nm` (-1..1; negative brakes
    /// through the drive).
    Throttle(f64),
    /// The drive torque at the propshaft (N m, within +/- `max_drive_torque_nm`), applied as
    /// given.
    TorqueNm(f64),
}

/// What sets the actuators (the brakes or clutches of a TVD driveline).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuators {
    /// Each actuator's press-on force (N, actuator 1 and 2, each 0 to
    /// [`MAX_ACTUATOR_FORCE_N`]).
    ForcesN([f64; 2]),
    /// A yaw moment (N m, positive turning left; finite) for the allocator to make.
    YawMomentNm(f64),
    /// The scene's yaw-rate controller (its `control` field; its target understeer gradient as
    /// the scene gives it, else the car's single-track model's: resolve it first, with
    /// `analysis::resolve_control`, to run what `tvdsim run` runs).
    YawControl,
}

/// One command from outside, held over a step's ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCommand {
    /// Mean front road-wheel steer angle (degrees, positive left; within +/-[`MAX_STEER_DEG`]).
    pub steer_deg: f64,
    /// Speed, throttle or drive torque.
    pub drive: Drive,
    /// Forces, a yaw-moment request or the scene's controller.
    pub actuators: Actuators,
}

impl Default for StepCommand {
    /// Straight ahead, the speed controller holding 0 km/h, the actuators open.
    fn default() -> Self {
        Self {
            steer_deg: 0.0,
            drive: Drive::TargetSpeedKmh(0.0),
            actuators: Actuators::ForcesN([0.0; 2]),
        }
    }
}

/// A command value out of its range (or not a number), with the field and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("command field {field} = {value} is out of range (allowed: {allowed})")]
pub struct CommandError {
    /// The field (`steer_deg`, `target_speed_kmh`, `throttle`, `drive_torque_nm`,
    /// `actuator_n[0]`, `actuator_n[1]`, `yaw_moment_nm`).
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What the field allows.
    pub allowed: String,
}

impl StepCommand {
    /// The command as the vehicle systems read it, checked ([`check_drive_command`];
    /// `max_drive_torque_nm`: the car's drive-torque limit, for a drive torque).
    pub fn to_drive_command(&self, max_drive_torque_nm: f64) -> Result<DriveCommand, CommandError> {
        let mut c = DriveCommand {
            steer_deg: self.steer_deg,
            ..DriveCommand::default()
        };
        match self.drive {
            Drive::TargetSpeedKmh(v) => c.target_speed_kmh = v,
            Drive::Throttle(f) => c.throttle = Some(f),
            Drive::TorqueNm(t) => c.drive_torque_nm = Some(t),
        }
        match self.actuators {
            Actuators::ForcesN(f) => c.actuator_n = f,
            Actuators::YawMomentNm(m) => c.yaw_moment_nm = Some(m),
            Actuators::YawControl => c.yaw_control = true,
        }
        check_drive_command(&c, max_drive_torque_nm)?;
        Ok(c)
    }

    /// The step command a drive command amounts to, as the vehicle systems read it: the drive
    /// torque before the throttle before the target speed, the yaw controller before a
    /// yaw-moment request before the forces.
    pub fn from_drive_command(c: &DriveCommand) -> Self {
        Self {
            steer_deg: c.steer_deg,
            drive: match (c.drive_torque_nm, c.throttle) {
                (Some(t), _) => Drive::TorqueNm(t),
                (None, Some(f)) => Drive::Throttle(f),
                (None, None) => Drive::TargetSpeedKmh(c.target_speed_kmh),
            },
            actuators: match (c.yaw_control, c.yaw_moment_nm) {
                (true, _) => Actuators::YawControl,
                (false, Some(m)) => Actuators::YawMomentNm(m),
                (false, None) => Actuators::ForcesN(c.actuator_n),
            },
        }
    }
}

/// Checks the values of a drive command that the vehicle systems read (those of its
/// [`StepCommand::from_drive_command`]; the others are not read): each finite and in its range,
/// a drive torque within +/- `max_drive_torque_nm`.
pub fn check_drive_command(c: &DriveCommand, max_drive_torque_nm: f64) -> Result<(), CommandError> {
    // `allowed` is only written out for an error: a command is checked every step, and the
    // text of every bound each time was a few thousand instructions a step.
    fn check(
        field: &'static str,
        value: f64,
        (lo, hi): (f64, f64),
        allowed: impl FnOnce() -> String,
    ) -> Result<(), CommandError> {
        if (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(CommandError {
                field,
                value,
                allowed: allowed(),
            })
        }
    }
    let StepCommand {
        steer_deg,
        drive,
        actuators,
    } = StepCommand::from_drive_command(c);
    let steer_lock = || {
        format!(
            "-{MAX_STEER_DEG} <= steer_deg <= {MAX_STEER_DEG} degrees at the road wheels, \
             the steer lock"
        )
    };
    check(
        "steer_deg",
        steer_deg,
        (-MAX_STEER_DEG, MAX_STEER_DEG),
        steer_lock,
    )?;
    match drive {
        Drive::TargetSpeedKmh(v) => {
            check("target_speed_kmh", v, (0.0, MAX_TARGET_SPEED_KMH), || {
                format!("0 <= target_speed_kmh <= {MAX_TARGET_SPEED_KMH} km/h")
            })?;
        }
        Drive::Throttle(f) => check("throttle", f, (-1.0, 1.0), || {
            "-1 <= throttle <= 1 (a fraction of the drive-torque limit)".into()
        })?,
        Drive::TorqueNm(t) => {
            let max = max_drive_torque_nm;
            check("drive_torque_nm", t, (-max, max), || {
                format!("-{max} <= drive_torque_nm <= {max} N m, the car's drive-torque limit")
            })?;
        }
    }
    match actuators {
        Actuators::ForcesN(f) => {
            for (i, field) in ["actuator_n[0]", "actuator_n[1]"].into_iter().enumerate() {
                check(field, f[i], (0.0, MAX_ACTUATOR_FORCE_N), || {
                    format!("0 <= {field} <= {MAX_ACTUATOR_FORCE_N} N (a press-on force)")
                })?;
            }
        }
        Actuators::YawMomentNm(m) => check("yaw_moment_nm", m, (f64::MIN, f64::MAX), || {
            "a finite yaw moment in N m (the allocator limits the forces)".into()
        })?,
        Actuators::YawControl => {}
    }
    Ok(())
}

/// Why a step was refused (nothing was changed: no tick ran, the command in force is the last
/// one accepted).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A command value out of its range.
    #[error("{0}")]
    Command(#[from] CommandError),
    /// A batch car's command value out of its range.
    #[error("car {car}: {error}")]
    CarCommand {
        /// The car's index in the batch.
        car: usize,
        /// What is wrong with its command.
        error: CommandError,
    },
    /// A step of no ticks.
    #[error("ticks = 0 (allowed: 1 or more physics ticks a step)")]
    ZeroTicks,
    /// The run had ended before the step.
    #[error("the run is over after {ticks} ticks ({reason}): reset it to step again")]
    RunOver {
        /// Ticks the run had taken.
        ticks: u64,
        /// Why it ended (`SimStatus::stop_reason`).
        reason: String,
    },
    /// A batch step with a command count other than the batch's car count.
    #[error("{commands} commands for {cars} cars (allowed: one command per car)")]
    CommandCount {
        /// Commands given.
        commands: usize,
        /// Cars in the batch.
        cars: usize,
    },
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepOutcome {
    /// Ticks run: those asked for, fewer when the run ended on the way.
    pub ticks: u32,
    /// Whether the run has ended ([`SimStatus`] says how).
    pub finished: bool,
}

/// One car stepped from outside; see the module docs. It is `Send` (its app's world, without
/// the `App` around it, whose runner is not), so a caller may step it on another thread.
pub struct Stepper {
    world: World,
    scene: Scene,
    car: Car,
}

impl Stepper {
    /// A stepper on `scene` (checked as a scene file is), its car on the pad and no tick run:
    /// [`Self::time_s`] is `-launch_s`.
    pub fn new(scene: &Scene) -> anyhow::Result<Self> {
        Self::with_setup(scene, |_| {})
    }

    /// [`Self::new`] with `setup` adding to the app before it is finished, as
    /// [`super::headless_app`]'s does: a recorder (`replay::ReplayPlugin` and a `Recording`,
    /// read back through [`Self::world`]), a test's systems. It must leave the command source
    /// alone (the stepper is its [`CommandSource::Driver`]).
    pub fn with_setup(scene: &Scene, setup: impl FnOnce(&mut App)) -> anyhow::Result<Self> {
        validate_scene(scene).map_err(|e| anyhow::anyhow!("scene {}: {e}", scene.name))?;
        let car = build_car(scene)?;
        let app = headless_app(scene, car.clone(), |app| {
            app.insert_resource(CommandSource::Driver);
            setup(app);
        });
        let mut world = start_with_the_pad(app);
        // The car comes on the pad in the next update's restart, with no tick run.
        update(&mut world);
        anyhow::ensure!(
            world.resource::<RunGeneration>().0 == 1,
            "scene {}: the car did not start",
            scene.name
        );
        Ok(Self {
            world,
            scene: scene.clone(),
            car,
        })
    }

    /// Runs `ticks` physics ticks (each the scene's `step_s`) holding `command`, fewer if the run
    /// ends on the way; the state is then [`Self::sample`]. A bad command, `ticks == 0` or a run
    /// that is over is refused before anything changes.
    pub fn step(&mut self, command: &StepCommand, ticks: u32) -> Result<StepOutcome, StepError> {
        let command = command.to_drive_command(self.car.params.max_drive_torque_nm)?;
        self.step_drive_command(command, ticks)
    }

    /// [`Self::step`] with a drive command as the vehicle systems read it (a scene's own
    /// timeline commands, a recorded one), held as given (the telemetry's `Sample::command`
    /// shows it) once [`check_drive_command`] has passed it.
    pub fn step_drive_command(
        &mut self,
        command: DriveCommand,
        ticks: u32,
    ) -> Result<StepOutcome, StepError> {
        check_drive_command(&command, self.car.params.max_drive_torque_nm)?;
        if ticks == 0 {
            return Err(StepError::ZeroTicks);
        }
        let world = &mut self.world;
        let status = world.resource::<SimStatus>();
        if status.finished {
            return Err(StepError::RunOver {
                ticks: world.resource::<SimClock>().tick,
                reason: status.stop_reason.clone(),
            });
        }
        *world.resource_mut::<DriveCommand>() = command;
        let ticks = run_ticks(world, ticks, |w| w.resource::<SimStatus>().finished);
        Ok(StepOutcome {
            ticks,
            finished: self.status().finished,
        })
    }

    /// The state after the last tick (`None` before the first).
    pub fn sample(&self) -> Option<&Sample> {
        self.telemetry().latest.as_ref()
    }

    /// Ticks run since the run started.
    pub fn tick(&self) -> u64 {
        self.world.resource::<SimClock>().tick
    }

    /// Scene time after the last tick (s; 0 = the start of the measured part, `-launch_s` before
    /// the first tick): the time the next tick starts at.
    pub fn time_s(&self) -> f64 {
        self.world.resource::<SimSettings>().time_at(self.tick())
    }

    /// What the run has seen (diverged, rolled over, spun) and whether it is over, and why.
    pub fn status(&self) -> &SimStatus {
        self.world.resource::<SimStatus>()
    }

    /// The run's telemetry: the history at the scene's `output.sample_every_s`, the latest
    /// sample, the energy tally.
    pub fn telemetry(&self) -> &Telemetry {
        self.world.resource::<Telemetry>()
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The car as it starts each run (its parameters: `params.max_drive_torque_nm`, the
    /// driveline's actuators).
    pub fn car(&self) -> &Car {
        &self.car
    }

    /// Starts the scene over, bit for bit as a new stepper of it would (the window's reset: a
    /// recorder keeps the run before as a finished segment and opens a new one).
    pub fn reset(&mut self) {
        let restart = Restart::new(self.scene.clone(), self.car.clone(), RunCause::Reset)
            .with_source(CommandSource::Driver);
        self.world.write_message(restart);
        // The old car is despawned and the physics held; one tick lets rapier drop its body;
        // then the new car starts on a world with only the pad in it.
        update(&mut self.world);
        run_ticks(&mut self.world, 1, |_| false);
        update(&mut self.world);
    }

    /// The car's whole state now ([`CarSnapshot`]), to go on from later with [`Self::restore`]
    /// (here or in a batch). Fails while no car is on the pad (between the two frames of a
    /// reset).
    pub fn snapshot(&self) -> anyhow::Result<CarSnapshot> {
        let world = &self.world;
        let (car, transform, velocity) = self
            .car_entity()
            .and_then(|e| CarSnapshot::car_of(world, e))
            .ok_or_else(|| anyhow::anyhow!("no car on the pad to take a snapshot of"))?;
        Ok(CarSnapshot {
            settings: world.resource::<SimSettings>().clone(),
            clock: *world.resource::<SimClock>(),
            status: world.resource::<SimStatus>().clone(),
            telemetry: world.resource::<Telemetry>().clone(),
            command: *world.resource::<DriveCommand>(),
            car,
            transform,
            velocity,
        })
    }

    /// Puts the car in the state of `snapshot` (of this stepper's scene, taken here or from a
    /// batch car): its run goes on from there as it went on from the snapshot, to the rounding
    /// the snapshot module describes. Fails, changing nothing, for another scene's snapshot.
    pub fn restore(&mut self, snapshot: &CarSnapshot) -> anyhow::Result<()> {
        anyhow::ensure!(
            snapshot.settings.scene == self.scene,
            "the snapshot is of scene {}, the stepper's is {} (a stepper restores its own \
             scene's snapshots)",
            snapshot.settings.scene.name,
            self.scene.name
        );
        if let Some(e) = self.car_entity() {
            self.world.despawn(e);
        }
        let world = &mut self.world;
        world.insert_resource(snapshot.settings.clone());
        world.insert_resource(snapshot.clock);
        world.insert_resource(snapshot.status.clone());
        world.insert_resource(snapshot.telemetry.clone());
        world.insert_resource(snapshot.command);
        world.insert_resource(PadSurface(snapshot.settings.scene.surface.clone()));
        // A run that had ended stopped the physics; the snapshot's runs on unless it had too.
        let mut configs = world.query::<&mut RapierConfiguration>();
        for mut c in configs.iter_mut(world) {
            c.physics_pipeline_active = !snapshot.status.finished;
        }
        snapshot.spawn(world, ());
        Ok(())
    }

    fn car_entity(&self) -> Option<Entity> {
        let world = &self.world;
        world
            .try_query_filtered::<Entity, With<Car>>()
            .and_then(|mut q| q.iter(world).next())
    }

    /// The app's world: a recorder's resources, the car's entity.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The app's world, to change (a test's resources); the command source and the schedules
    /// are the stepper's.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }
}

impl std::fmt::Debug for Stepper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stepper")
            .field("scene", &self.scene.name)
            .field("tick", &self.tick())
            .field("status", self.status())
            .finish_non_exhaustive()
    }
}

/// The start every headless app makes ([`super::run_to_end`]'s first two updates): `Startup`
/// (the pad) at zero virtual time, then one chunk of pad-only ticks, the first of which makes the
/// pad queryable. Later updates add no virtual time: ticks run only through [`run_ticks`]. The
/// app's world comes out of it, to be updated by [`update`].
pub(super) fn start_with_the_pad(mut app: App) -> World {
    app.update();
    app.update();
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::ZERO));
    std::mem::take(app.world_mut())
}

/// One frame of a headless app's world, as `App::update` runs it (a headless app has no sub-app):
/// `Main`, then the change trackers cleared.
pub(super) fn update(world: &mut World) {
    world.run_schedule(Main);
    world.clear_trackers();
}

/// Runs up to `ticks` fixed-step ticks, as Bevy's fixed loop runs them (`Time<Fixed>` advanced by
/// its step, the generic `Time` set to it, then `FixedMain`'s schedules in their order,
/// `FixedMainScheduleOrder`), stopping before a tick when `done` says so; returns the ticks run.
/// The schedules are taken out of `Schedules` once for the call, not once a tick each as
/// `FixedMain`'s own runner does (its map look-ups and moves of the schedules were 6 % of a
/// single car's tick); `FixedMain` itself holds nothing but that runner.
pub(super) fn run_ticks(world: &mut World, ticks: u32, done: impl Fn(&World) -> bool) -> u32 {
    let step = world.resource::<Time<Fixed>>().timestep();
    let labels = world.resource::<FixedMainScheduleOrder>().labels.clone();
    let mut schedules: Vec<Schedule> = {
        let mut all = world.resource_mut::<Schedules>();
        labels
            .iter()
            .filter_map(|&label| all.remove(label))
            .collect()
    };
    let mut ran = 0;
    while ran < ticks && !done(world) {
        let mut fixed = world.resource_mut::<Time<Fixed>>();
        fixed.advance_by(step);
        let generic = fixed.as_generic();
        *world.resource_mut::<Time>() = generic;
        for schedule in &mut schedules {
            schedule.run(world);
        }
        ran += 1;
    }
    let mut all = world.resource_mut::<Schedules>();
    for schedule in schedules {
        all.insert(schedule);
    }
    *world.resource_mut::<Time>() = world.resource::<Time<Virtual>>().as_generic();
    ran
}
