//! What a run means: the circle fit of its trajectory, its metrics and outcome, and the summary
//! `tvdsim run --json` prints. Reads sim's telemetry; knows nothing of replays, checks or windows.

mod circle_fit;
pub mod maneuver;
mod maneuver_run;
mod metrics;
mod run;
mod summary;

pub use circle_fit::{Circle, fit_circle};
pub use maneuver_run::{
    MetricMap, circle_duration_s, controller_reference_series_degps, maneuver_metrics,
    passive_circle_scene, reference_yaw_rate_series_degps,
};
pub use metrics::{MAX_RADIUS_M, Radii, STRAIGHT_TURN_DEG, radii, steady_part, summarize};
pub use run::{RunResult, resolve_control, run_scene, run_scene_from, run_scene_with, run_scenes};
pub use summary::{ConeDown, DrivelineEnergy, ManeuverSummary, RunSummary, SolverHealth};
