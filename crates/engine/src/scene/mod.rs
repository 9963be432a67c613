//! Scene files (`scenes/*.ron`): the schema, and loading with exact error positions.
//!
//! The reader is split by concern: [`load`](load_scene) is the API, `validate` the semantic
//! ranges, `finite` the walk that finds non-finite numbers, `positions` the light RON lexer that
//! places every error at its file:line:col and field, `hints` what a field allows, `driveline`
//! the driveline's kind-first syntax and its old form, `tire` the tire a scene names (its
//! scaling factors, and the warnings for a tire that does not fit the car), `files` the files a
//! scene reads ([`scene_files`]) and where their text comes from ([`FileSource`]), `preset` the
//! vehicle presets and vehicle files a scene's `vehicle` may name.

mod course;
mod driveline;
mod files;
mod finite;
mod hints;
mod load;
mod maneuvers;
mod positions;
mod preset;
mod schema;
mod tire;
mod validate;

#[cfg(test)]
mod driveline_tests;
#[cfg(test)]
mod maneuvers_tests;
#[cfg(test)]
mod surface_tests;
#[cfg(test)]
mod tests;

pub use crate::vehicle::{ControlMode, ControlSpec};
pub use course::{CONE_RADIUS_M, CONE_SPACING_M, CarOutline, Cone, Course, Lane, Side};
pub use driveline::upgrade_old_drivelines;
pub use files::{
    Disk, EmbeddedFile, EmbeddedFiles, FileRef, FileSource, MAX_EMBEDDED_FILE_BYTES,
    MAX_EMBEDDED_FILES, scene_files,
};
pub use hints::{driveline_kinds, outcomes};
pub use load::{
    FILE_FIELD, SceneError, load_scene, parse_scene, parse_scene_file, ron_options, scene_text,
};
pub(crate) use load::{allowed_suffix, text_size};
pub use maneuvers::{
    DoubleLaneChange, LAUNCH_ACCEL_MPS2, LAUNCH_SETTLE_S, ManeuverKind, SineWithDwell,
    SlowlyIncreasingSteer, SteadyCircle, SteerDirection, StepSteer, launch_distance_m,
    launch_speed_kmh, min_launch_s,
};
pub use preset::{
    PRESET_FIELD, PRESETS_DIR, VEHICLE_FILE_FIELD, VehicleFile, find_preset, load_vehicle_file,
    preset_names, presets_dir,
};
pub use schema::{
    Expectations, Interpolation, ManeuverSpec, Outcome, OutputSpec, Scene, Schedule, TireSpec,
};
pub use tire::{
    AxleTire, BUILTIN_LKY, NOMINAL_LOAD_BAND, RADIUS_TOLERANCE, TireFitWarning, TireScaling,
    axle_tire_fit_warnings, builtin_tire, tire_fit_warnings,
};
pub use validate::{
    FieldError, MAX_ACTUATOR_FORCE_N, MAX_DURATION_S, MAX_LAUNCH_S, MAX_STEER_DEG, MAX_STEP_S,
    MAX_TARGET_SPEED_KMH, MAX_TICKS, MIN_STEP_S, validate_scene,
};
