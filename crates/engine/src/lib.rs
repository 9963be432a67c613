//! tvdsim's headless engine: the car, the simulation plugin and its hook sets, scenes, replays,
//! what a run means, and every command's work that needs no window (checks, the paper's studies,
//! sweeps, the standard maneuvers, and the writers of CSV, MCAP and PNG files: [`export`]).
//!
//! It builds on Bevy without a renderer (`std`, `multi_threaded`, `bevy_log`: ECS, app, time,
//! transforms) and `bevy_rapier3d` with `dim3` only; its normal dependency tree holds no wgpu,
//! naga, winit, egui or bevy_render. The window (`tvdsim`'s `window` feature), the Python package
//! and the FMUs sit on top of it and add the same [`sim::SimPlugin`] (the last two through
//! [`sim::Stepper`] and [`sim::BatchStepper`]).
//!
//! # The layer rule
//!
//! Imports point down only. Below this crate, Cargo holds it: the model crates re-exported here
//! as [`files`], [`driveline`] and [`tire`] know nothing of Bevy, rapier or the engine. Inside it,
//! a module may use the modules of the layers below its own, never one above (the test
//! `layers_import_only_downward` reads the sources and holds this):
//!
//! | layer | modules | what it is |
//! |---|---|---|
//! | 0 | [`files`], [`driveline`], [`tire`] | the model crates: safe files, the driveline network, the tire |
//! | 1 | [`vehicle`] | the car: parameters, command, per-car state, the tick's systems |
//! | 2 | [`scene`] | scene files: the schema a run is made of, loading and validation |
//! | 3 | [`sim`] | the simulation plugin with its hook sets, telemetry, the headless runner, the external stepping of one car or many ([`sim::Stepper`], [`sim::BatchStepper`]) |
//! | 4 | [`analysis`], [`export`] | what a run means: circle fit, metrics, outcome, summary; the writers: telemetry CSV, MCAP, PNG plots |
//! | 5 | [`replay`] | recording, the replay file, re-simulation |
//! | 6 | [`check`], [`study`], [`sweep`], [`maneuvers`] | scene expectations and JUnit; the paper's studies; design sweeps; the standard maneuvers' comparison |
//!
//! A feature that must run inside the physics tick (recording, a controller, a window view) joins
//! one of [`sim::SimSystems`]' hook sets from its own plugin; sim never names another module's
//! systems. Each module declares its submodules privately and re-exports what others may use.

#![warn(missing_docs)]

pub use tvdsim_driveline as driveline;
pub use tvdsim_files as files;
pub use tvdsim_tire as tire;

/// A field's dotted path below `root` and a reference to its value, both from the one field
/// expression: `field!(s.vehicle.mass_kg)` is `("vehicle.mass_kg", &s.vehicle.mass_kg)` and
/// `field!(self.front)` is `("front", &self.front)`, so the name in a validation error cannot
/// drift from the field it is about. Used by each model's own `validate` and by the scene's.
// Defined before the modules: a macro is in scope only after its definition.
macro_rules! field {
    ($root:ident . $first:ident $(. $rest:ident)*) => {
        (
            concat!(stringify!($first) $(, ".", stringify!($rest))*),
            &$root.$first $(.$rest)*,
        )
    };
}

pub mod analysis;
pub mod check;
pub mod export;
pub mod maneuvers;
pub mod replay;
pub mod scene;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod vehicle;
