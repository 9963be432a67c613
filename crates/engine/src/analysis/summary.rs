//! The JSON summary of one run (`tvdsim run --json` prints one per scene).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::scene::{Outcome, Side};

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
    /// Simulated time at which the run went non-finite, or its driveline solve failed, if it did.
    pub diverged_at_s: Option<f64>,
    /// The driveline solver's health over the whole run.
    pub driveline_solver: SolverHealth,
    /// The driveline's energy over the measured part: drive in, tire work, each actuator's slip.
    pub driveline_energy: DrivelineEnergy,
    /// A maneuver scene's metrics, keyed by their snake-case names with units (e.g.
    /// `understeer_gradient_deg_per_g`, `yaw_ratio_1_00s`; see `analysis::maneuver`); a metric the
    /// run could not produce is null. Absent (and left out of the JSON) for a schedules scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<BTreeMap<String, Option<f64>>>,
    /// Cones down in a double lane change (absent for every other maneuver); which ones in
    /// `maneuver.cones_down`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cones_down: Option<usize>,
    /// The maneuver kind's own results: its steer instants, the driver's path error, the
    /// lane change's entry and cones (absent for the schedules, so their summaries read as
    /// before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maneuver: Option<ManeuverSummary>,
}

/// What a maneuver kind's run gives beyond the common summary, for the maneuver metrics.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ManeuverSummary {
    /// The kind's name (`SteadyCircle`, `StepSteer`, ...).
    pub kind: String,
    /// Beginning of steer, BOS (s, scene time), where the kind defines it.
    pub beginning_of_steer_s: Option<f64>,
    /// Completion of steer, COS (s, scene time), where the kind defines it.
    pub completion_of_steer_s: Option<f64>,
    /// The steering ratio that turned the kind's steering-wheel angles into road-wheel angles.
    pub steering_ratio: f64,
    /// Largest |distance of the CG from the driver's path| from t = 0 on (m), for the
    /// path-following kinds.
    pub max_path_error_m: Option<f64>,
    /// Speed when the CG crossed the lane change's entry gate (km/h).
    pub entry_speed_kmh: Option<f64>,
    /// Scene time of that crossing (s).
    pub entry_t_s: Option<f64>,
    /// The cones down, in the order they were first touched.
    pub cones_down: Vec<ConeDown>,
    /// Why the kind ended the run, if it did (the steady circle lost, the course passed).
    pub end_reason: Option<String>,
}

/// One cone the car touched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConeDown {
    /// The cone's number in the course (`scene::Course::cones`).
    pub id: usize,
    /// The lane it marks (1, 3 or 5).
    pub lane: u8,
    /// Which edge of the lane.
    pub side: Side,
    /// Where it stood (m, world ISO x, y).
    pub xy_m: [f64; 2],
    /// Scene time of the first touch (s).
    pub t_s: f64,
}

/// Ticks on which the driveline solver had to give up something (see `driveline::StepReport`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SolverHealth {
    /// Steps whose stick/slip search hit its pass limit unsettled.
    pub unsettled_steps: u64,
    /// Scene time of the first one (s).
    pub first_unsettled_at_s: Option<f64>,
    /// Scene time at which the KKT solve failed (the run stopped there as diverged).
    pub solve_failed_at_s: Option<f64>,
}

/// The driveline's energy over the measured part (t >= 0), from its step reports.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DrivelineEnergy {
    /// The two actuators' names (B1, C2, ...; a1 / a2 when there are none).
    pub actuators: [String; 2],
    /// Drive torque times propshaft speed, integrated (kJ).
    pub drive_in_kj: f64,
    /// Work the wheel shafts delivered to the tires (tire torque and rolling resistance, kJ).
    pub tire_work_kj: f64,
    /// Change of the driveline shafts' kinetic energy (kJ).
    pub kinetic_energy_change_kj: f64,
    /// Each actuator's slip heat (kJ).
    pub slip_energy_kj: [f64; 2],
    /// Each actuator's mean slip power over the measured part (W).
    pub mean_slip_power_w: [f64; 2],
    /// Each actuator's peak slip power (W).
    pub peak_slip_power_w: [f64; 2],
    /// drive in - (tire work + slip + kinetic energy change), kJ: rounding-level when the
    /// driveline's power balances.
    pub balance_residual_kj: f64,
}
