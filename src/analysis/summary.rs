//! The JSON summary of one run (`tvdsim run --json` prints one per scene).

use serde::{Deserialize, Serialize};

use crate::scene::Outcome;

/// One run in numbers: how it ended, where the car got to, the radius it turned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The scene's name.
    pub scene: String,
    /// The driveline's code (SA, OD, SPC-TVD, STC-TVD, Rav-TVD).
    pub driveline: String,
    /// How the run ended.
    pub outcome: Outcome,
    /// Why the outcome was chosen (for spin/rollover/diverged: what happened and when).
    pub outcome_reason: String,
    /// Simulated time of the measured part (s, from t = 0), and the launch before it.
    pub sim_time_s: f64,
    /// Launch before t = 0 (s).
    pub launch_s: f64,
    /// Wall-clock time of the whole run, start-up included.
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second while stepping (after the first update, which also
    /// builds the schedules; the whole run when it fits in one update).
    pub real_time_factor: f64,
    /// [x, y] at the end (m), world frame: x forward at t = 0, y to the left.
    pub final_position_m: [f64; 2],
    /// Unwrapped heading at the end (degrees, positive = turned left).
    pub final_heading_deg: f64,
    /// Speed at the end (km/h).
    pub final_speed_kmh: f64,
    /// (t_s, y_m) for each requested time (null y if the run ended before t).
    pub y_at: Vec<(f64, Option<f64>)>,
    /// Circle fit of the steady part of the trajectory; null if straight.
    pub radius_m: Option<f64>,
    /// Mean speed / mean yaw rate over the same part; null if straight.
    pub radius_yaw_m: Option<f64>,
    /// Degrees of heading the steady part covers.
    pub steady_arc_deg: f64,
    /// Largest |lateral acceleration| over the measured part (m/s^2).
    pub peak_lateral_accel_mps2: f64,
    /// Simulated time at which the run went non-finite, if it did.
    pub diverged_at_s: Option<f64>,
}
