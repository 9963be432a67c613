//! The standard handling maneuvers' metrics, as pure functions on plain slices of a run's signals
//! (no Bevy, no telemetry types): ISO 4138 steady circle, ISO 7401 step steer, FMVSS 126 / UN R140
//! sine with dwell and the slowly increasing steer that sizes it, ISO 3888-2's lane-change verdict,
//! and the closed-loop measures (yaw-rate RMS error, actuator energy). Each function's doc comment
//! names its standard and clause; each has a unit test on a synthetic signal with a known answer.

mod signal;
mod sine_with_dwell;
mod steady_circle;
mod step_steer;
mod tracking;

pub use signal::{
    Line, first_crossing, fit_line, integral, moving_average, rms_difference, value_at,
};
pub use sine_with_dwell::{
    A_FIT_RANGE_G, A_LATERAL_ACCEL_G, BOS_THRESHOLD_DEG, DISPLACEMENT_FROM_A,
    LATERAL_DISPLACEMENT_MIN_M, SineWithDwellMetrics, SineWithDwellSignals, YAW_RATIO_1_00S_MAX,
    YAW_RATIO_1_75S_MAX, sine_with_dwell_metrics, sine_with_dwell_pass,
    slowly_increasing_steer_a_deg,
};
pub use steady_circle::{
    G_MPS2, KNEE_BIN_MPS2, KNEE_DEVIATION_DEG, LINEAR_FIT_MAX_MPS2, LINEAR_FIT_MIN_MPS2,
    MAX_AY_WINDOW_S, SteadyCircleMetrics, SteadyCircleSignals, steady_circle_metrics,
};
pub use step_steer::{
    PEAK_MIN_OVERSHOOT_PCT, RESPONSE_FRACTION, STEADY_WINDOW_S, StepSteerMetrics,
    step_steer_metrics,
};
pub use tracking::{actuator_energy_j, double_lane_change_pass, yaw_rate_rms_error_degps};
