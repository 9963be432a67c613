//! A maneuver scene's metrics from its run: the telemetry's samples turned into the plain slices
//! the pure functions of [`super::maneuver`] take, keyed by the names `RunSummary.metrics` and
//! `tvdsim maneuvers --json` use. And [`resolve_control`]: the passive car's own understeer
//! gradient for a controller told to use it.

use std::collections::BTreeMap;

use super::maneuver as m;
use crate::scene::{ManeuverKind, Scene, SteadyCircle, min_launch_s};
use crate::sim::Sample;
use crate::vehicle::{SurfaceSpec, YawController};

/// The metrics of a run, by name; a metric the run could not produce is `None`.
pub type MetricMap = BTreeMap<String, Option<f64>>;

/// The metrics of a maneuver scene's run (`None` for a schedules scene). Uses the measured part
/// (t >= 0). Every kind also gets `actuator_energy_j`, and a controlled run
/// `yaw_rate_rms_error_degps` (against the controller's own reference, from the first tick the
/// controller runs; a passive run against the reference the controller would have followed,
/// rebuilt from its history).
///
/// `controller` is the yaw controller of the car that ran (its single-track model, friction and
/// target), the one a passive run's reference is rebuilt with. A passive run whose scene gives no
/// target gradient is measured against the car's own: the gradient this run measured when it is
/// a steady circle (ISO 4138, the passive car's own understeer), else the controller's fallback,
/// the single-track model's (see [`YawController::target_gradient_rad_per_mps2`]).
pub fn maneuver_metrics(
    scene: &Scene,
    history: &[Sample],
    controller: &YawController,
) -> Option<MetricMap> {
    if scene.maneuver.kind.is_schedules() {
        return None;
    }
    let h: Vec<&Sample> = history.iter().filter(|s| s.t_s >= 0.0).collect();
    let col = |f: &dyn Fn(&Sample) -> f64| h.iter().map(|s| f(s)).collect::<Vec<f64>>();
    let t = col(&|s| s.t_s);
    let steer = col(&|s| s.command.steer_deg);
    let yaw = col(&|s| s.yaw_rate_degps);
    let ay = col(&|s| s.lateral_accel_mps2);
    let ratio = scene.vehicle.steering_ratio;
    let mut out = MetricMap::new();
    // The understeer gradient this run measured (a steady circle's), deg/g.
    let mut measured_gradient = None;
    let mut put = |k: &str, v: Option<f64>| {
        out.insert(k.to_string(), v.filter(|v| v.is_finite()));
    };
    match &scene.maneuver.kind {
        ManeuverKind::Schedules => return None,
        ManeuverKind::SteadyCircle(_) => {
            let speed = col(&|s| s.speed_kmh / 3.6);
            let beta = col(&|s| s.sideslip_deg);
            let r = m::steady_circle_metrics(
                &m::SteadyCircleSignals {
                    t_s: &t,
                    lateral_accel_mps2: &ay,
                    steer_deg: &steer,
                    yaw_rate_degps: &yaw,
                    speed_mps: &speed,
                    sideslip_deg: &beta,
                },
                scene.vehicle.wheelbase_m,
            );
            measured_gradient = r
                .map(|r| r.understeer_gradient_deg_per_g)
                .filter(|k| k.is_finite());
            put("understeer_gradient_deg_per_g", measured_gradient);
            put(
                "linear_range_limit_mps2",
                r.and_then(|r| r.linear_limit_mps2),
            );
            put(
                "max_lateral_accel_mps2",
                r.map(|r| r.max_lateral_accel_mps2),
            );
            put(
                "sideslip_gradient_deg_per_g",
                r.map(|r| r.sideslip_gradient_deg_per_g),
            );
        }
        ManeuverKind::StepSteer(_) => {
            let r = m::step_steer_metrics(&t, &steer, &yaw, m::STEADY_WINDOW_S);
            put(
                "yaw_rate_response_time_s",
                r.map(|r| r.yaw_rate_response_time_s),
            );
            put(
                "yaw_rate_peak_response_time_s",
                r.and_then(|r| r.yaw_rate_peak_time_s),
            );
            put(
                "yaw_rate_overshoot_pct",
                r.map(|r| r.yaw_rate_overshoot_pct),
            );
            put(
                "steady_yaw_gain_degps_per_deg",
                r.map(|r| r.steady_yaw_gain_degps_per_deg),
            );
            // The steady lateral acceleration the amplitude search aims at 4 m/s^2.
            let end = t.last().copied().unwrap_or(0.0);
            let steady: Vec<f64> = t
                .iter()
                .zip(&ay)
                .filter(|(ti, _)| **ti >= end - m::STEADY_WINDOW_S)
                .map(|(_, a)| a.abs())
                .collect();
            put(
                "steady_lateral_accel_mps2",
                (!steady.is_empty()).then(|| steady.iter().sum::<f64>() / steady.len() as f64),
            );
        }
        ManeuverKind::SlowlyIncreasingSteer(_) => {
            let sw: Vec<f64> = steer.iter().map(|d| d * ratio).collect();
            put(
                "steering_wheel_angle_a_deg",
                m::slowly_increasing_steer_a_deg(&sw, &ay),
            );
        }
        ManeuverKind::SineWithDwell(_) => {
            let sw: Vec<f64> = steer.iter().map(|d| d * ratio).collect();
            let (x, y, heading) = (col(&|s| s.x_m), col(&|s| s.y_m), col(&|s| s.heading_deg));
            let r = m::sine_with_dwell_metrics(&m::SineWithDwellSignals {
                t_s: &t,
                steer_wheel_deg: &sw,
                yaw_rate_degps: &yaw,
                x_m: &x,
                y_m: &y,
                heading_deg: &heading,
            });
            put("yaw_ratio_1_00s", r.and_then(|r| r.yaw_ratio_1_00s));
            put("yaw_ratio_1_75s", r.and_then(|r| r.yaw_ratio_1_75s));
            put(
                "lateral_displacement_m",
                r.and_then(|r| r.lateral_displacement_m),
            );
        }
        ManeuverKind::DoubleLaneChange(_) => {}
    }
    let power: Vec<[f64; 2]> = h
        .iter()
        .map(|s| [s.actuators[0].slip_power_w, s.actuators[1].slip_power_w])
        .collect();
    put(
        "actuator_energy_j",
        Some(m::actuator_energy_j(&t, &power, 0.0)),
    );
    if scene.control.is_on() {
        let r_ref = col(&|s| s.yaw_rate_ref_degps);
        let on: Vec<usize> = (0..h.len()).filter(|&k| h[k].command.yaw_control).collect();
        let from = on.first().map_or(f64::INFINITY, |&k| t[k]);
        put(
            "yaw_rate_rms_error_degps",
            m::yaw_rate_rms_error_degps(&t, &yaw, &r_ref, from),
        );
    } else {
        // A passive run is measured against the reference the controller would have followed,
        // so passive and controlled errors compare; with no target given, against the car's
        // own gradient, the one this run measured if it measured one.
        let mut ctl = controller.clone();
        if ctl.spec.understeer_gradient_deg_per_g.is_none() {
            ctl.spec.understeer_gradient_deg_per_g = measured_gradient;
        }
        let r_ref = controller_reference_series_degps(&ctl, history);
        let r_ref: Vec<f64> = history
            .iter()
            .zip(r_ref)
            .filter(|(s, _)| s.t_s >= 0.0)
            .map(|(_, r)| r)
            .collect();
        put(
            "yaw_rate_rms_error_degps",
            m::yaw_rate_rms_error_degps(&t, &yaw, &r_ref, 0.0),
        );
    }
    Some(out)
}

/// The yaw-rate reference the scene's controller would follow (deg/s, one value per sample),
/// rebuilt from a run's history with the controller's own functions and parameters (its target
/// gradient, steer lag, grip bound from the friction under the wheels, and its minimum speed),
/// stepped at the sample interval instead of the tick (sampled every tick, the controller's own
/// series); `None` when the car cannot be built (its files are read from disk).
pub fn reference_yaw_rate_series_degps(scene: &Scene, history: &[Sample]) -> Option<Vec<f64>> {
    let ctl = crate::sim::build_car(scene).ok()?.yaw_control;
    Some(controller_reference_series_degps(&ctl, history))
}

/// [`reference_yaw_rate_series_degps`] with the car's controller at hand (its target gradient:
/// [`YawController::target_gradient_rad_per_mps2`]).
pub fn controller_reference_series_degps(ctl: &YawController, history: &[Sample]) -> Vec<f64> {
    use crate::vehicle::{first_order_step, grip_bound_radps, reference_yaw_rate_radps};
    let k = ctl.target_gradient_rad_per_mps2();
    let spec = &ctl.spec;
    let mut shaped: Option<f64> = None;
    let mut last_t = f64::NAN;
    history
        .iter()
        .map(|x| {
            let steer = x.command.steer_deg.to_radians();
            let dt = x.t_s - last_t;
            last_t = x.t_s;
            let s = match shaped {
                Some(prev) if dt > 0.0 => {
                    first_order_step(prev, steer, spec.reference_time_constant_s, dt)
                }
                _ => steer,
            };
            shaped = Some(s);
            let v = x.speed_kmh / 3.6;
            // The mean friction scale under the wheels that touch the road, as the
            // controller takes it.
            let (sum, n) = x
                .wheels
                .iter()
                .filter(|w| w.fz_n > 0.0)
                .fold((0.0, 0u32), |(s, n), w| (s + w.mu_scale, n + 1));
            if v < spec.min_speed_mps || n == 0 {
                return 0.0;
            }
            let mu = sum / f64::from(n);
            let bound = grip_bound_radps(ctl.nominal_mu * mu, spec.grip_fraction, v);
            reference_yaw_rate_radps(v, s, ctl.model.wheelbase_m(), k, bound).to_degrees()
        })
        .collect()
}

/// The passive car's steady circle (ISO 4138) that measures its understeer gradient: the same
/// vehicle, driveline and tire, on dry asphalt, controller off, the circle's defaults.
pub fn passive_circle_scene(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.name = format!("{}-passive-circle", scene.name);
    s.control.mode = crate::vehicle::ControlMode::Off;
    s.surface = SurfaceSpec::default();
    s.maneuver.kind = ManeuverKind::SteadyCircle(SteadyCircle::default());
    s.maneuver.actuator1_n = crate::scene::Schedule::constant(0.0);
    s.maneuver.actuator2_n = crate::scene::Schedule::constant(0.0);
    s.duration_s = circle_duration_s(&SteadyCircle::default());
    s.maneuver.launch_s = s
        .maneuver
        .launch_s
        .max(min_launch_s(SteadyCircle::default().start_speed_kmh));
    s.stop_after_turn_deg = None;
    s.expect = Default::default();
    s
}

/// Long enough for the circle's speed rise to pass 9 m/s^2 (beyond a passenger car's dry limit,
/// so the run ends at the limit, not before it).
pub fn circle_duration_s(k: &SteadyCircle) -> f64 {
    let v0 = k.start_speed_kmh / 3.6;
    let a0 = v0 * v0 / k.radius_m;
    (k.settle_s + (9.0 - a0).max(0.0) / k.lateral_accel_rate_mps2_per_s).min(3600.0)
}
