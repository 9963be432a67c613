//! The maneuver kinds run headless on the shipped scenes (`scenes/maneuvers/`): every kind runs,
//! the pure-pursuit driver holds the steady circle, the lane change is clean at a low speed and
//! not at an absurd one, the sine with dwell's steer has the regulation's shape.

use crate::common::repo;
use std::path::Path;

use tvdsim_engine::analysis::{RunResult, run_scene};
use tvdsim_engine::replay::{Replay, first_divergence, record_scene, resimulate};
use tvdsim_engine::scene::{ManeuverKind, Outcome, Scene, load_scene};

fn scene(name: &str) -> Scene {
    load_scene(&repo("scenes/maneuvers").join(format!("{name}.ron"))).expect("scene loads")
}

fn run(scene: &Scene) -> RunResult {
    run_scene(scene, |_| {}).expect("scene runs")
}

#[test]
fn every_shipped_maneuver_scene_runs_headless_with_its_kind() {
    for name in [
        "steady_circle",
        "step_steer",
        "slowly_increasing_steer",
        "sine_with_dwell",
        "double_lane_change",
    ] {
        let mut s = scene(name);
        assert!(!s.maneuver.kind.is_schedules(), "{name}");
        // A short run is enough to see the kind drive: at most 6 s of the measured part.
        s.duration_s = s.duration_s.min(6.0);
        if let ManeuverKind::SineWithDwell(k) = &s.maneuver.kind {
            s.duration_s = k.completion_of_steer_s() + 1.75;
        }
        let r = run(&s);
        assert_ne!(r.summary.outcome, Outcome::Diverged, "{name}");
        let m = r.summary.maneuver.as_ref().expect("a kind's summary");
        assert_eq!(m.kind, s.maneuver.kind.label());
        assert_eq!(m.steering_ratio, 16.0);
    }
}

#[test]
fn the_driver_holds_the_circle_at_low_lateral_acceleration() {
    // 40 m at 20 km/h rising 0.1 m/s^2 per second for 15 s: 0.77 to 2.3 m/s^2, the linear range.
    let mut s = scene("steady_circle");
    s.duration_s = 20.0;
    let r = run(&s);
    let m = r.summary.maneuver.unwrap();
    let err = m.max_path_error_m.unwrap();
    // The stated bound: within 0.25 m of the circle over the measured part (pure pursuit's
    // steady offset grows with the understeer; this model's own run stays within 0.16 m).
    assert!(err < 0.25, "max path error {err} m");
    assert!(m.end_reason.is_none(), "{:?}", m.end_reason);
    let last = r.history.last().unwrap();
    let a = last.lateral_accel_mps2;
    assert!((1.5..3.0).contains(&a), "lateral acceleration {a}");
    // The circle the CG runs on: the fit agrees with 40 m.
    let radius = r.summary.radius_m.unwrap();
    assert!((radius - 40.0).abs() < 0.5, "radius {radius}");
}

#[test]
fn the_steady_circle_ends_when_the_car_can_no_longer_hold_it() {
    let r = run(&scene("steady_circle"));
    let m = r.summary.maneuver.unwrap();
    let reason = m
        .end_reason
        .expect("the run ends at the limit, not at its duration");
    assert!(
        reason.starts_with("left the circle") || reason.starts_with("sideslip"),
        "{reason}"
    );
    assert!(r.summary.sim_time_s < 100.0);
}

fn lane_change_at(speed_kmh: f64) -> RunResult {
    let mut s = scene("double_lane_change");
    let ManeuverKind::DoubleLaneChange(k) = &mut s.maneuver.kind else {
        panic!("not a lane change");
    };
    k.entry_speed_kmh = speed_kmh;
    run(&s)
}

#[test]
fn the_lane_change_is_clean_at_50_kmh_and_knocks_cones_at_120() {
    let slow = lane_change_at(50.0);
    let m = slow.summary.maneuver.as_ref().unwrap();
    let entry = m.entry_speed_kmh.unwrap();
    assert!((entry - 50.0).abs() < 1.0, "entry speed {entry}");
    assert_eq!(slow.summary.cones_down, Some(0), "{:?}", m.cones_down);
    assert!(
        m.end_reason
            .as_deref()
            .unwrap()
            .starts_with("passed the course")
    );

    let fast = lane_change_at(120.0);
    let down = fast.summary.cones_down.unwrap();
    assert!(down > 0, "no cone down at 120 km/h");
    assert_eq!(down, fast.summary.maneuver.unwrap().cones_down.len());
}

#[test]
fn the_sine_with_dwell_steer_has_the_period_dwell_and_amplitude() {
    let s = scene("sine_with_dwell");
    let ManeuverKind::SineWithDwell(k) = s.maneuver.kind.clone() else {
        panic!("not a sine with dwell");
    };
    let r = run(&s);
    let ratio = s.vehicle.steering_ratio;
    // The steering-wheel angle the car was commanded, from the telemetry's road-wheel angle.
    let sw: Vec<(f64, f64)> = r
        .history
        .iter()
        .filter(|x| x.t_s >= 0.0)
        .map(|x| (x.t_s, x.command.steer_deg * ratio))
        .collect();
    let peak_left = sw.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let peak_right = sw.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    assert!(
        (peak_left - k.amplitude_deg).abs() < 0.01 * k.amplitude_deg,
        "{peak_left}"
    );
    assert!((peak_right + k.amplitude_deg).abs() < 1e-9, "{peak_right}");
    // First half-wave to the left: positive a quarter period after the beginning of steer.
    let at = |t: f64| {
        sw.iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .unwrap()
            .1
    };
    assert!(at(k.start_s + 0.25 / 0.7) > 0.99 * k.amplitude_deg);
    // The zero crossing between the half-waves at half a period (0.714 s after BOS).
    let crossing = sw
        .windows(2)
        .find(|w| w[0].0 > k.start_s + 0.1 && w[0].1 > 0.0 && w[1].1 <= 0.0)
        .map(|w| w[1].0)
        .unwrap();
    let half_period = crossing - k.start_s;
    assert!(
        (half_period - 0.5 / 0.7).abs() < 0.011,
        "half period {half_period}"
    );
    // The dwell: the time spent at the negative peak.
    let dwell = sw.iter().filter(|p| p.1 <= -k.amplitude_deg + 1e-9).count() as f64
        * s.output.sample_every_s;
    assert!((dwell - 0.5).abs() < 0.021, "dwell {dwell}");
    // Completion of steer: 1/f + dwell after BOS; straight after it.
    let m = r.summary.maneuver.unwrap();
    let cos = m.completion_of_steer_s.unwrap();
    assert!((cos - (k.start_s + 1.0 / 0.7 + 0.5)).abs() < 1e-12);
    assert_eq!(m.beginning_of_steer_s, Some(k.start_s));
    assert!(sw.iter().filter(|p| p.0 > cos + 0.005).all(|p| p.1 == 0.0));
    // The run lasts 1.75 s past COS.
    assert!(r.summary.sim_time_s >= cos + 1.75 - 1e-9);
    // Coasting from the beginning of steer: no drive torque.
    assert!(
        r.history
            .iter()
            .filter(|x| x.t_s > k.start_s + 0.01)
            .all(|x| x.drive_torque_nm == 0.0)
    );
}

#[test]
fn a_path_following_and_a_held_throttle_run_re_simulate_bit_for_bit() {
    // The lane change (pure pursuit from the last sample, throttle released at the gate, cones)
    // and the step steer (throttle latched at the step): their replays feed the recorded commands
    // back and must give the same samples, and the same cones down.
    for name in ["double_lane_change", "step_steer"] {
        let (result, replay) = record_scene(&scene(name)).unwrap();
        let back = Replay::from_bytes(&replay.to_bytes(), Path::new("mem")).unwrap();
        let mut runs = resimulate(&back).unwrap();
        let (again, samples) = runs.remove(0);
        assert_eq!(first_divergence(&back, &[samples]), None, "{name}");
        assert!(again.history == result.history, "{name}: history differs");
        assert_eq!(
            again.summary.cones_down, result.summary.cones_down,
            "{name}"
        );
        assert_eq!(again.summary.maneuver, result.summary.maneuver, "{name}");
    }
}
