//! tvdsim's vehicle and driveline as FMI 2.0 Co-Simulation FMUs.
//!
//! One library serves both kinds: `tvdsim fmu` packs it as `binaries/linux64/tvdsim_fmu.so` with
//! a `modelDescription.xml` ([`model_description`]) and the model's files in `resources/`
//! ([`write_fmu`]); at `fmi2Instantiate` the library reads `resources/` and becomes the vehicle of
//! the packaged scene ([`VehicleModel`]) or the packaged driveline ([`DrivelineModel`]).
//!
//! The C interface is written by hand ([`ffi`]: `extern "C"` functions with the FMI 2.0 names and
//! signatures, `#[repr(C)]` types): the standard's header is small and fixed, so the build needs
//! no bindgen or libclang and no FMI crate (the ones on crates.io either generate bindings at
//! build time or wrap their own model struct and leave out the FMU state, reset and logging as
//! we need them). Every entry point catches panics (`catch_unwind`), so bad input is an
//! `fmi2Error` or `fmi2Discard` with a message through the importer's logger, never a crash.
//!
//! Each instance owns its own engine world ([`tvdsim_engine::sim::Stepper`]): many instances
//! live in one process, each with its own state. `fmi2Reset` and `fmi2GetFMUstate`/
//! `fmi2SetFMUstate` are supported (a vehicle's state is a `CarSnapshot`); serialising the state
//! is not (`canSerializeFMUstate="false"`).

#![warn(missing_docs)]

mod actuator_torque;
mod description;
mod driveline;
pub mod ffi;
mod instance;
mod package;
mod params;
mod ticks;
mod variables;
mod vehicle;

pub use description::{MODEL_IDENTIFIER, guid_of, model_description};
pub use driveline::DrivelineModel;
pub use package::{FmuKind, PackError, read_driveline, write_fmu, write_unpacked};
pub use variables::{Causality, Kind, UNITS, Variable, slip_state_code as slip_code};
pub use vehicle::{VehicleModel, hub_torques};

/// Why a call failed: the message for the importer's log, and whether the instance can go on
/// (`fmi2Discard`: this step could not be done) or not (`fmi2Error`).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// What is wrong and what is allowed.
    pub message: String,
    /// `fmi2Discard` rather than `fmi2Error`.
    pub discard: bool,
}

impl ModelError {
    /// An `fmi2Error`.
    pub fn error(message: String) -> Self {
        Self {
            message,
            discard: false,
        }
    }

    /// An `fmi2Discard`.
    pub fn discard(message: String) -> Self {
        Self {
            message,
            discard: true,
        }
    }
}

/// What a communication step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepDone {
    /// Whether it reached its end (a run that ends on the way stops short).
    pub complete: bool,
    /// Why the run ended, when it has.
    pub reason: String,
}
