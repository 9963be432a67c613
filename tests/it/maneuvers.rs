//! `tvdsim maneuvers`, run as a user would: the JSON shape on a small subset, the CSV columns the
//! issue lists in every `csv` path, and bad names refused with exit code 2.

use crate::common::tvdsim;

/// The keys every row has (the issue's list), and those a sine-with-dwell row adds.
const KEYS: [&str; 7] = [
    "maneuver",
    "driveline",
    "control",
    "surface",
    "pass",
    "metrics",
    "csv",
];
const CSV_COLUMNS: [&str; 7] = [
    "t_s",
    "yaw_rate_degps",
    "steer_deg",
    "lateral_accel_mps2",
    "x_m",
    "y_m",
    "yaw_rate_ref_degps",
];

fn rows(args: &[&str], out: &std::path::Path) -> Vec<serde_json::Value> {
    let mut a = vec!["maneuvers", "--json", "--out", out.to_str().unwrap()];
    a.extend_from_slice(args);
    let o = tvdsim(&a);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is one JSON value");
    v.as_array().expect("a JSON array").clone()
}

fn check_csv(path: &str) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for c in CSV_COLUMNS {
        assert!(header.contains(&c), "{path} lacks column {c}: {header:?}");
    }
    assert!(text.lines().count() > 100, "{path} has too few rows");
}

#[test]
fn step_steer_of_one_tvd_gives_the_issues_json_and_csvs() {
    let dir = tempfile::tempdir().unwrap();
    let rows = rows(
        &["--maneuver", "step_steer", "--driveline", "Rav-TVD"],
        dir.path(),
    );
    // passive and yaw_rate, on dry, wet and split-mu.
    assert_eq!(rows.len(), 6, "{rows:#?}");
    for r in &rows {
        let o = r.as_object().unwrap();
        for k in KEYS {
            assert!(o.contains_key(k), "row lacks {k}: {r}");
        }
        assert_eq!(o["maneuver"], "step_steer");
        assert_eq!(o["driveline"], "Rav-TVD");
        assert!(o["pass"].is_null(), "ISO 7401 has no pass mark: {r}");
        let m = o["metrics"].as_object().unwrap();
        for k in [
            "yaw_rate_response_time_s",
            "yaw_rate_overshoot_pct",
            "actuator_energy_j",
        ] {
            assert!(m.contains_key(k), "metrics lack {k}: {r}");
        }
        check_csv(o["csv"].as_str().unwrap());
    }
    let dry = |control: &str| {
        rows.iter()
            .find(|r| r["control"] == control && r["surface"] == "dry")
            .unwrap()
    };
    // ISO 7401's 4 m/s^2 reached by the amplitude search, on the passive car.
    let ay = dry("passive")["metrics"]["steady_lateral_accel_mps2"]
        .as_f64()
        .unwrap();
    assert!((ay - 4.0).abs() < 0.2, "steady a_y {ay}");
    // The controlled car has a reference to be judged against, and spends actuator energy.
    let c = &dry("yaw_rate")["metrics"];
    let controlled_rms = c["yaw_rate_rms_error_degps"].as_f64().unwrap();
    assert!(c["actuator_energy_j"].as_f64().unwrap() > 0.0, "{c}");
    // The passive car is judged against the reference the controller follows (rebuilt from its
    // history), so the two errors compare: the controller tracks it better.
    let passive_rms = dry("passive")["metrics"]["yaw_rate_rms_error_degps"]
        .as_f64()
        .unwrap();
    eprintln!("RMS yaw-rate error: passive {passive_rms:.3}, controlled {controlled_rms:.3} deg/s");
    assert!(
        controlled_rms < passive_rms,
        "{passive_rms} vs {controlled_rms}"
    );
}

#[test]
fn an_sa_has_no_actuator_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let rows = rows(
        &[
            "--maneuver",
            "step_steer",
            "--driveline",
            "SA",
            "--surface",
            "dry",
        ],
        dir.path(),
    );
    assert_eq!(rows.len(), 2, "{rows:#?}");
    let c = rows.iter().find(|r| r["control"] == "yaw_rate").unwrap();
    assert!(c["csv"].is_null() && c["pass"].is_null(), "{c}");
    assert_eq!(c["note"], "no actuator");
}

#[test]
fn bad_names_exit_2_naming_the_flag_and_the_allowed_values() {
    for (flag, bad, allowed) in [
        ("--maneuver", "slalom", "steady_circle"),
        ("--driveline", "LSD", "Rav-TVD"),
        ("--surface", "gravel", "split_mu"),
    ] {
        let o = tvdsim(&["maneuvers", flag, bad, "--out", "/nonexistent/never"]);
        assert_eq!(o.status.code(), Some(2), "{flag} {bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(flag) && err.contains(bad) && err.contains(allowed),
            "{err}"
        );
    }
}

#[test]
fn sine_with_dwell_rows_carry_amplitude_and_direction_and_a_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let rows = rows(
        &[
            "--maneuver",
            "sine_with_dwell",
            "--driveline",
            "OD",
            "--surface",
            "dry",
        ],
        dir.path(),
    );
    let runs: Vec<&serde_json::Value> = rows.iter().filter(|r| r["control"] == "passive").collect();
    // 1.5 A .. the last amplitude in 0.5 A steps, both directions: an even count >= 2.
    assert!(runs.len() >= 2 && runs.len().is_multiple_of(2), "{rows:#?}");
    let amps: Vec<f64> = runs
        .iter()
        .map(|r| r["amplitude_deg"].as_f64().unwrap())
        .collect();
    let a = amps.iter().copied().fold(f64::INFINITY, f64::min) / 1.5;
    let top = amps.iter().copied().fold(0.0, f64::max);
    // FMVSS 126 S7.9.4: the final run is at the greater of 6.5 A and 270 degrees (6.5 A <= 300).
    assert!(6.5 * a <= 300.0, "{amps:?}");
    assert!((top - (6.5 * a).max(270.0)).abs() < 1e-6, "{amps:?}");
    for r in runs {
        assert!(
            ["left", "right"].contains(&r["direction"].as_str().unwrap()),
            "{r}"
        );
        assert!(r["pass"].is_boolean(), "{r}");
        for k in [
            "yaw_ratio_1_00s",
            "yaw_ratio_1_75s",
            "lateral_displacement_m",
        ] {
            assert!(r["metrics"][k].is_number(), "{k}: {r}");
        }
        check_csv(r["csv"].as_str().unwrap());
    }
}

#[test]
fn resolve_control_fills_in_the_passive_cars_own_gradient() {
    use tvdsim::analysis::{passive_circle_scene, resolve_control, run_scene};
    use tvdsim::driveline::{DrivelineKind, DrivelineSpec};
    use tvdsim::scene::{ControlMode, Scene};
    let mut s = Scene {
        name: "resolve".into(),
        driveline: DrivelineSpec::default_for(DrivelineKind::RavTvd),
        ..Scene::default()
    };
    // Passive, or controlled with a value: unchanged.
    assert_eq!(resolve_control(&s).unwrap(), s);
    s.control.mode = ControlMode::YawRate;
    s.control.understeer_gradient_deg_per_g = Some(2.0);
    assert_eq!(resolve_control(&s).unwrap(), s);
    // None: the passive dry circle's gradient, the same number its own run reports.
    s.control.understeer_gradient_deg_per_g = None;
    let resolved = resolve_control(&s).unwrap();
    let k = resolved.control.understeer_gradient_deg_per_g.unwrap();
    let circle = passive_circle_scene(&s);
    let run = run_scene(&circle, |_| {}).unwrap();
    let measured = run.summary.metrics.unwrap()["understeer_gradient_deg_per_g"].unwrap();
    assert_eq!(k, measured);
    assert!((0.0..=10.0).contains(&k), "{k}");
}

#[test]
fn the_sine_series_ends_where_fmvss_126_s7_9_4_puts_the_final_run() {
    use tvdsim::maneuvers::sine_amplitudes_deg;
    let last = |a: f64| *sine_amplitudes_deg(a).last().unwrap();
    // A small A: 6.5 A = 121.6 degrees, below 270, so the series goes on to 270.
    let small = sine_amplitudes_deg(18.7);
    assert_eq!(small[0], 1.5 * 18.7);
    assert!((small[1] - small[0] - 0.5 * 18.7).abs() < 1e-9);
    assert_eq!(last(18.7), 270.0);
    // 6.5 A = 292.5 degrees: above 270 and at most 300, so 6.5 A is the last.
    assert!((last(45.0) - 292.5).abs() < 1e-9);
    // 6.5 A = 325 degrees: past 300, so the final run is at 300.
    assert_eq!(last(50.0), 300.0);
    assert!(sine_amplitudes_deg(50.0).iter().all(|&x| x <= 300.0));
}
