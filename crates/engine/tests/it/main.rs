//! The engine's integration tests, one test binary (it links once): whole runs, the readers under
//! hostile input, the layer rule, and the models against published data. Each module is one
//! topic; `common` has what they share.

mod alloc_count;
mod common;

mod axles;
mod batch;
mod driveline_run;
mod fuzz;
mod fuzz_regressions;
mod interrupt;
mod layers;
mod maneuver_kinds;
mod passive_reference;
mod presets;
mod replay_files;
mod scene_docs;
mod snapshot;
mod stepper;
mod surface;
mod sweep_plan;
mod sweep_stream;
mod tir_files;
mod tire_reference;
mod vehicle;
mod yaw_control;
