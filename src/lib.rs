//! tvdsim: an interactive 3-D simulator of torque vectoring drivelines.
//!
//! # The layer rule
//!
//! Imports point down only; a module may use the modules of the layers below it, never one above
//! (the test `layers_import_only_downward` in `tests/layers.rs` reads the sources and holds this):
//!
//! | layer | modules | what it is |
//! |---|---|---|
//! | 0 | [`files`] | reading and naming files safely (size caps, safe file stems, atomic writes) |
//! | 1 | [`driveline`], [`tire`], [`plot`], [`mcap_export`] | plain models and utilities, no Bevy types |
//! | 2 | [`vehicle`] | the car: parameters, command, per-car state, the tick's systems |
//! | 3 | [`scene`] | scene files: the schema a run is made of, loading and validation |
//! | 4 | [`sim`] | the simulation plugin with its hook sets, telemetry, the headless runner |
//! | 5 | [`analysis`] | what a run means: circle fit, metrics, outcome, summary |
//! | 6 | [`replay`] | recording, the replay file, re-simulation |
//! | 7 | [`check`], [`study`], [`sweep`], [`maneuvers`] | scene expectations and JUnit; the paper's studies; design sweeps; the standard maneuvers' comparison |
//! | 8 | [`gui`] | the window: visuals, input and panels on the same simulation plugin |
//! | 9 | [`cli`] | the command line: every command, the window's among them |
//!
//! A feature that must run inside the physics tick (recording, a controller, a window view) joins
//! one of [`sim::SimSystems`]' hook sets from its own plugin; sim never names another module's
//! systems. Inside a layer-1 or layer-2 module, submodules are private and the module root
//! re-exports what others may use.

#![warn(missing_docs)]

pub mod analysis;
pub mod check;
pub mod cli;
pub mod driveline;
pub mod files;
pub mod gui;
pub mod maneuvers;
pub mod mcap_export;
pub mod plot;
pub mod replay;
pub mod scene;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod tire;
pub mod vehicle;
