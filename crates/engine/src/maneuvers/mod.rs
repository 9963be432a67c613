//! `tvdsim maneuvers`: the standard maneuvers (ISO 4138 steady circle, ISO 7401 step steer, FMVSS
//! 126 sine with dwell, ISO 3888-2 double lane change) for every driveline, passive and with the
//! yaw-rate controller, on dry and wet (and split-mu for the step steer), on all cores; their
//! metrics (from `analysis::maneuver`) as rows, tables, per-run CSVs and PNG plots.
//!
//! The orchestration, per driveline: the passive dry steady circle measures the understeer
//! gradient the controller then targets, and the slowly increasing steer finds A; the step steer's
//! amplitude for 4 m/s^2 is found per car on dry, passive (one run at the kind's default, then the
//! amplitude scaled by 4 m/s^2 over the steady lateral acceleration it gave: the linear range's
//! proportionality) and used for all of that driveline's step steers, so they share one input;
//! the sine with dwell runs 1.5 A to the last amplitude in steps of 0.5 A, both directions; the lane
//! change steps its entry speed.

mod lane_change;
mod plan;
mod plots;
mod table;

pub use plan::{
    LANE_CHANGE_SPEED_STEP_KMH, LANE_CHANGE_SPEEDS_KMH, Maneuver, Row, STEP_STEER_TARGET_MPS2,
    SuiteOptions, run_suite, sine_amplitudes_deg,
};
pub use table::tables;
