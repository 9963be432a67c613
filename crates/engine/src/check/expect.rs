//! Checking a run's summary against the scene's expectations (`tvdsim check`).

use crate::analysis::RunSummary;
use crate::scene::Expectations;

/// The result of one expectation.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// Short and unique within a scene: `y(5.0 s)`, `radius`, `outcome`,
    /// `max lateral acceleration`, `final speed`.
    pub name: String,
    /// Whether the run met it.
    pub passed: bool,
    /// What was measured against what was expected, e.g. `y(5.0 s) = 2.013 m, expected [1.9, 2.1]`.
    pub detail: String,
}

/// Two requested times are the same when they differ by less than this (s).
const TIME_TOLERANCE_S: f64 = 1e-6;

/// One result per expectation, in this order: each `y_at`, radius, outcome, maximum lateral
/// acceleration, final speed, each maneuver metric (absent expectations give no result). A value the run did not produce
/// (y at a time it did not reach or was not asked to record, no radius for a straight path) fails.
/// Non-finite measured values fail.
pub fn check(expect: &Expectations, summary: &RunSummary) -> Vec<CheckResult> {
    let mut out = Vec::new();

    for &(t, lo, hi) in &expect.y_at {
        let name = format!("y({} s)", num(t));
        let recorded = summary
            .y_at
            .iter()
            .find(|(ts, _)| (ts - t).abs() <= TIME_TOLERANCE_S);
        let (passed, detail) = match recorded {
            Some(&(_, Some(y))) => (
                within(y, lo, hi),
                format!("{name} = {y:.3} m, expected [{}, {}]", num(lo), num(hi)),
            ),
            Some(&(_, None)) => (
                false,
                format!(
                    "{name}: no value, the run ended at t = {:.3} s before reaching {} s \
                     (outcome {}), expected [{}, {}]",
                    summary.sim_time_s,
                    num(t),
                    summary.outcome.label(),
                    num(lo),
                    num(hi)
                ),
            ),
            None => (
                false,
                format!(
                    "{name}: not recorded (add {} to output.y_at_s), expected [{}, {}]",
                    num(t),
                    num(lo),
                    num(hi)
                ),
            ),
        };
        out.push(CheckResult {
            name,
            passed,
            detail,
        });
    }

    if let Some((lo, hi)) = expect.radius_m {
        let (passed, detail) = match summary.radius_m {
            Some(r) => (
                within(r, lo, hi),
                format!("radius = {r:.3} m, expected [{}, {}]", num(lo), num(hi)),
            ),
            None => (
                false,
                format!(
                    "radius: none (no circle fitted: the path is straight or too short; outcome {}), \
                     expected [{}, {}]",
                    summary.outcome.label(),
                    num(lo),
                    num(hi)
                ),
            ),
        };
        out.push(CheckResult {
            name: "radius".into(),
            passed,
            detail,
        });
    }

    if let Some(want) = expect.outcome {
        let got = summary.outcome;
        let passed = got == want;
        let mut detail = format!("outcome = {}, expected {}", got.label(), want.label());
        if !passed && !summary.outcome_reason.is_empty() {
            detail.push_str(&format!(" ({})", summary.outcome_reason));
        }
        out.push(CheckResult {
            name: "outcome".into(),
            passed,
            detail,
        });
    }

    if let Some(limit) = expect.max_lateral_accel_mps2 {
        let a = summary.peak_lateral_accel_mps2;
        out.push(CheckResult {
            name: "max lateral acceleration".into(),
            passed: a.is_finite() && a.abs() <= limit,
            detail: format!(
                "peak |lateral acceleration| = {:.3} m/s^2, expected <= {}",
                a.abs(),
                num(limit)
            ),
        });
    }

    if let Some((lo, hi)) = expect.final_speed_kmh {
        let v = summary.final_speed_kmh;
        out.push(CheckResult {
            name: "final speed".into(),
            passed: within(v, lo, hi),
            detail: format!(
                "final speed = {v:.3} km/h, expected [{}, {}]",
                num(lo),
                num(hi)
            ),
        });
    }

    for (metric, lo, hi) in &expect.metrics {
        let name = format!("metric {metric}");
        let measured = summary.metrics.as_ref().map(|m| m.get(metric));
        let (passed, detail) = match measured {
            Some(Some(Some(v))) => (
                within(*v, *lo, *hi),
                format!("{metric} = {v:.4}, expected [{}, {}]", num(*lo), num(*hi)),
            ),
            Some(Some(None)) => (
                false,
                format!(
                    "{metric}: no value (the run did not produce it; outcome {}), expected [{}, {}]",
                    summary.outcome.label(),
                    num(*lo),
                    num(*hi)
                ),
            ),
            Some(None) => (
                false,
                format!(
                    "{metric}: not a metric of this maneuver (it has: {}), expected [{}, {}]",
                    summary
                        .metrics
                        .iter()
                        .flat_map(|m| m.keys().map(String::as_str))
                        .collect::<Vec<_>>()
                        .join(", "),
                    num(*lo),
                    num(*hi)
                ),
            ),
            None => (
                false,
                format!(
                    "{metric}: the scene is not a maneuver (maneuver.kind is Schedules), so its \
                     run has no metrics, expected [{}, {}]",
                    num(*lo),
                    num(*hi)
                ),
            ),
        };
        out.push(CheckResult {
            name,
            passed,
            detail,
        });
    }

    out
}

fn within(v: f64, lo: f64, hi: f64) -> bool {
    v.is_finite() && v >= lo && v <= hi
}

/// A bound or time as written: `5.0`, `1.9`, `0.25`.
fn num(v: f64) -> String {
    format!("{v:?}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Outcome;

    fn summary() -> RunSummary {
        RunSummary {
            scene: "circle".into(),
            driveline: "Rav-TVD".into(),
            outcome: Outcome::Circle,
            outcome_reason: "steady turn".into(),
            sim_time_s: 10.0,
            launch_s: 6.0,
            wall_time_s: 1.0,
            real_time_factor: 16.0,
            final_position_m: [10.0, 20.0],
            final_heading_deg: 180.0,
            final_speed_kmh: 59.8,
            y_at: vec![(5.0, Some(2.013)), (20.0, None)],
            radius_m: Some(37.8),
            radius_yaw_m: Some(37.5),
            steady_arc_deg: 180.0,
            peak_lateral_accel_mps2: -7.1,
            diverged_at_s: None,
            driveline_solver: Default::default(),
            driveline_energy: Default::default(),
            metrics: None,
            cones_down: None,
            maneuver: None,
        }
    }

    fn all() -> Expectations {
        Expectations {
            y_at: vec![(5.0, 1.9, 2.1)],
            radius_m: Some((30.0, 40.0)),
            outcome: Some(Outcome::Circle),
            max_lateral_accel_mps2: Some(8.0),
            final_speed_kmh: Some((58.0, 62.0)),
            metrics: vec![],
        }
    }

    #[test]
    fn all_pass() {
        let r = check(&all(), &summary());
        let names: Vec<&str> = r.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "y(5.0 s)",
                "radius",
                "outcome",
                "max lateral acceleration",
                "final speed"
            ]
        );
        assert!(r.iter().all(|c| c.passed), "{r:?}");
        assert_eq!(r[0].detail, "y(5.0 s) = 2.013 m, expected [1.9, 2.1]");
        assert_eq!(r[1].detail, "radius = 37.800 m, expected [30.0, 40.0]");
        assert_eq!(r[2].detail, "outcome = circle, expected circle");
        assert_eq!(
            r[3].detail,
            "peak |lateral acceleration| = 7.100 m/s^2, expected <= 8.0"
        );
        assert_eq!(
            r[4].detail,
            "final speed = 59.800 km/h, expected [58.0, 62.0]"
        );
    }

    #[test]
    fn no_expectations_no_results() {
        assert!(check(&Expectations::default(), &summary()).is_empty());
    }

    #[test]
    fn out_of_range_values_fail() {
        let mut s = summary();
        s.y_at = vec![(5.0, Some(2.2))];
        s.radius_m = Some(41.0);
        s.outcome = Outcome::Spin;
        s.outcome_reason = "yaw rate beyond 2 rad/s at t = 3.2 s".into();
        s.peak_lateral_accel_mps2 = 8.5;
        s.final_speed_kmh = 57.9;
        let r = check(&all(), &s);
        assert!(r.iter().all(|c| !c.passed), "{r:?}");
        assert_eq!(r[0].detail, "y(5.0 s) = 2.200 m, expected [1.9, 2.1]");
        assert_eq!(
            r[2].detail,
            "outcome = spin, expected circle (yaw rate beyond 2 rad/s at t = 3.2 s)"
        );
    }

    #[test]
    fn bounds_are_inclusive() {
        let mut s = summary();
        s.y_at = vec![(5.0, Some(2.1))];
        s.radius_m = Some(30.0);
        s.peak_lateral_accel_mps2 = 8.0;
        s.final_speed_kmh = 62.0;
        assert!(check(&all(), &s).iter().all(|c| c.passed));
    }

    #[test]
    fn missing_values_fail_clearly() {
        let mut s = summary();
        s.sim_time_s = 3.25;
        s.outcome = Outcome::Rollover;
        s.y_at = vec![(5.0, None)];
        s.radius_m = None;
        let e = Expectations {
            y_at: vec![(5.0, 1.9, 2.1), (7.5, 0.0, 1.0)],
            radius_m: Some((30.0, 40.0)),
            ..Expectations::default()
        };
        let r = check(&e, &s);
        assert_eq!(r.len(), 3);
        assert!(r.iter().all(|c| !c.passed));
        assert!(
            r[0].detail.contains("ended at t = 3.250 s"),
            "{}",
            r[0].detail
        );
        assert!(r[0].detail.contains("rollover"), "{}", r[0].detail);
        assert_eq!(r[1].name, "y(7.5 s)");
        assert!(r[1].detail.contains("not recorded"), "{}", r[1].detail);
        assert!(r[1].detail.contains("output.y_at_s"), "{}", r[1].detail);
        assert!(r[2].detail.starts_with("radius: none"), "{}", r[2].detail);
    }

    #[test]
    fn non_finite_measurements_fail() {
        let mut s = summary();
        s.y_at = vec![(5.0, Some(f64::NAN))];
        s.radius_m = Some(f64::INFINITY);
        s.peak_lateral_accel_mps2 = f64::NAN;
        s.final_speed_kmh = f64::NAN;
        let e = Expectations {
            outcome: None,
            radius_m: Some((0.0, f64::INFINITY)),
            ..all()
        };
        let r = check(&e, &s);
        assert_eq!(r.len(), 4);
        assert!(r.iter().all(|c| !c.passed), "{r:?}");
    }

    #[test]
    fn maneuver_metrics_are_checked_by_name() {
        let mut s = summary();
        let e = Expectations {
            metrics: vec![
                ("yaw_ratio_1_00s".into(), 0.0, 0.35),
                ("yaw_ratio_1_75s".into(), 0.0, 0.20),
                ("lateral_displacement_m".into(), 1.83, f64::INFINITY),
                ("cones_down".into(), 0.0, 0.0),
            ],
            ..Expectations::default()
        };
        let r = check(&e, &s);
        assert_eq!(r.len(), 4);
        assert!(r.iter().all(|c| !c.passed));
        assert!(r[0].detail.contains("not a maneuver"), "{}", r[0].detail);
        s.metrics = Some(
            [
                ("yaw_ratio_1_00s", Some(0.21)),
                ("yaw_ratio_1_75s", Some(0.25)),
                ("lateral_displacement_m", None),
            ]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        );
        let r = check(&e, &s);
        assert_eq!(
            r.iter().map(|c| c.passed).collect::<Vec<_>>(),
            [true, false, false, false]
        );
        assert_eq!(r[0].name, "metric yaw_ratio_1_00s");
        assert_eq!(
            r[0].detail,
            "yaw_ratio_1_00s = 0.2100, expected [0.0, 0.35]"
        );
        assert!(r[2].detail.contains("no value"), "{}", r[2].detail);
        assert!(
            r[3].detail
                .contains("it has: lateral_displacement_m, yaw_ratio_1_00s"),
            "{}",
            r[3].detail
        );
    }

    #[test]
    fn times_match_within_tolerance() {
        let mut s = summary();
        s.y_at = vec![(0.1 + 0.2, Some(1.0))];
        let e = Expectations {
            y_at: vec![(0.3, 0.5, 1.5)],
            ..Expectations::default()
        };
        let r = check(&e, &s);
        assert!(r[0].passed, "{r:?}");
        assert_eq!(r[0].name, "y(0.3 s)");
    }
}
