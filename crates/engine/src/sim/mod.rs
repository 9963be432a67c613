//! The simulation plugin: the same systems run headless (`tvdsim run`) and under the window.
//!
//! One physics tick in `FixedUpdate`, in the ordered sets of [`SimSystems`]:
//! 1. `Timeline`, then the hook `Command`: exactly one source writes this tick's
//!    [`DriveCommand`](crate::vehicle::DriveCommand), the one [`CommandSource`] names;
//! 2. the hook `CommandReady`: the final command may be read (the recorder logs it);
//! 3. `Vehicle`: suspension rays, then tires + driveline (implicitly coupled), then the summed
//!    forces onto the rapier body;
//! 4. rapier's own sets (sync, step, writeback) with `TimestepMode::Fixed` at the same step;
//! 5. `Sample`: one sample of the new state, outcome detection, the stop decision; then the hook
//!    `Sampled`, where the sample may be read (recorder, playback comparison).
//!
//! [`run_batch`] runs many scenes as many cars in one app on the same sets, each car with its own
//! command, surface and run (settings, clock, status, telemetry) on its entity in place of the
//! single-car app's resources, and the same per-run functions.
//!
//! [`Stepper`] drives one car from outside, tick by tick, with the commands a caller gives (a
//! Python controller, a Gymnasium environment); [`BatchStepper`] many, in one app on the batch's
//! sets. Both give what a headless run with the same commands gives, bit for bit; a
//! [`CarSnapshot`] of either's car is put back into either, for runs that go on from one state.
//!
//! An [`Interrupt`] requested from outside (the Python package's Ctrl-C) ends the headless and
//! batch runs started under it at their next update.
//!
//! In `PreUpdate`, `Restart` starts runs and the hook `RunStarted` follows it (a recorder opens a
//! segment on the [`RunStarted`] message). Features outside sim join the hooks from their own
//! plugins; sim never names their systems. The fixed-step schedules run single-threaded with
//! ambiguity detection as an error, as avian's physics schedule does: two systems whose order
//! could change a result and that nothing orders make the app fail to start, in every test.

mod batch;
mod batch_stepper;
mod interrupt;
mod maneuver;
mod plugin;
mod restart;
mod runner;
mod settings;
mod snapshot;
mod source;
mod stepper;
mod stop;
mod telemetry;

pub use batch::{BATCH_CARS, BatchRun, batch_headless_app, run_batch};
pub use batch_stepper::{BatchCar, BatchStepper};
pub(crate) use interrupt::requested as interrupt_requested;
pub use interrupt::{Interrupt, Interrupted};
pub use maneuver::{ConeHit, ManeuverTrace};
pub use plugin::{SimPlugin, SimSystems, deterministic_schedules};
pub use restart::{CarTemplate, Restart, RunCause, RunGeneration, RunStarted};
pub use runner::{FinishedRun, axle_tire, build_car, headless_app, run_to_end};
pub use settings::{SimClock, SimSettings, StopAtTick};
pub use snapshot::CarSnapshot;
pub use source::{CommandSource, maneuver_command};
pub use stepper::{
    Actuators, CommandError, Drive, StepCommand, StepError, StepOutcome, Stepper,
    check_drive_command,
};
pub use stop::{SPIN_SIDESLIP_DEG, SimStatus};
pub use telemetry::{ActuatorSample, EnergyTally, Sample, Telemetry, WheelSample, sample_car};
