//! Closed-loop measures of a run: how well the yaw rate follows the controller's reference, what
//! the actuators spent doing it, and the lane change's verdict.

use super::signal::{integral, rms_difference};

/// Root-mean-square yaw-rate error against the reference (deg/s) over the samples with
/// `t >= from_s`: `sqrt(mean((r - r_ref)^2))`, the tracking measure of yaw-rate control studies
/// (e.g. De Novellis et al., "Comparison of feedback control techniques for torque-vectoring
/// control of fully electric vehicles", IEEE Trans. Veh. Technol. 63(8), 2014, its RMSE of yaw rate).
pub fn yaw_rate_rms_error_degps(
    t_s: &[f64],
    yaw_rate_degps: &[f64],
    yaw_rate_ref_degps: &[f64],
    from_s: f64,
) -> Option<f64> {
    rms_difference(t_s, yaw_rate_degps, yaw_rate_ref_degps, from_s)
}

/// Actuator energy (J): the trapezoidal integral from `from_s` of the summed slip power of the
/// actuators, `sum_i T_i * dw_i` (friction torque times relative speed, the heat each brake or
/// clutch makes, as the telemetry's `slip_power_w` columns give it).
pub fn actuator_energy_j(t_s: &[f64], slip_power_w: &[[f64; 2]], from_s: f64) -> f64 {
    let total: Vec<f64> = slip_power_w.iter().map(|p| p[0] + p[1]).collect();
    integral(t_s, &total, from_s)
}

/// ISO 3888-2:2011 clause 9 (double lane change, obstacle avoidance): a run is valid, the car
/// through the course, when no cone is displaced.
pub fn double_lane_change_pass(cones_down: u32) -> bool {
    cones_down == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_of_a_known_error_and_energy_of_a_known_power() {
        // r - r_ref = 3 sin(2 pi t) over whole periods: RMS 3 / sqrt 2.
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 0.001).collect();
        let r: Vec<f64> = t
            .iter()
            .map(|t| 10.0 + 3.0 * (2.0 * std::f64::consts::PI * t).sin())
            .collect();
        let r_ref = vec![10.0; t.len()];
        let e = yaw_rate_rms_error_degps(&t, &r, &r_ref, 0.0).unwrap();
        assert!((e - 3.0 / 2f64.sqrt()).abs() < 1e-3, "{e}");
        // 500 W on one actuator and 250 W on the other from t = 0.5 s: 750 W x 1.5 s.
        let p: Vec<[f64; 2]> = t.iter().map(|_| [500.0, 250.0]).collect();
        assert!((actuator_energy_j(&t, &p, 0.5) - 1125.0).abs() < 1e-6);
        assert!(double_lane_change_pass(0) && !double_lane_change_pass(1));
    }
}
