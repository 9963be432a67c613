//! tvdsim: an interactive 3-D simulator of torque vectoring drivelines.
//!
//! This package is the top of the workspace: the command line ([`cli`]) and, behind the default
//! `window` feature, the window ([`gui`]: visuals, input, panels, the lever diagram, plots and
//! playback, on the engine's same simulation plugin). Everything below it lives in its own crate
//! and is re-exported here under its module name: the headless engine (`tvdsim-engine`: [`vehicle`],
//! [`scene`], [`sim`], [`analysis`], [`export`], [`replay`], [`check`], [`study`], [`sweep`],
//! [`maneuvers`]) and the model crates it builds on ([`files`], [`driveline`], [`tire`]). Imports
//! point down only, and Cargo holds the rule between crates.
//!
//! Built with `--no-default-features`, tvdsim is headless: no renderer, window or egui is
//! compiled, and the commands that need a window exit with code 2 and name the build that has it.

#![warn(missing_docs)]

pub use tvdsim_engine::{
    analysis, check, driveline, export, files, maneuvers, replay, scene, sim, study, sweep, tire,
    vehicle,
};

pub mod cli;
#[cfg(feature = "window")]
pub mod gui;
pub mod window_options;
