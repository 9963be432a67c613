//! The command line, run as a user would: the real binary, its output and exit codes.

use crate::common::{bin, tvdsim};

fn stdout_json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON value")
}

/// `tvdsim paper --study NAME --json --out DIR`, parsed.
fn paper_study_json(study: &str, out_dir: &std::path::Path) -> serde_json::Value {
    stdout_json(&tvdsim(&[
        "paper",
        "--study",
        study,
        "--json",
        "--out",
        out_dir.to_str().unwrap(),
    ]))
}

#[test]
fn configs_json_has_twelve_rows_with_exactly_the_documented_keys() {
    let v = stdout_json(&tvdsim(&["configs", "--json"]));
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 12);
    let members = ["r", "c", "sl", "ss"];
    for (k, row) in rows.iter().enumerate() {
        let obj = row.as_object().unwrap();
        let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "b1",
                "b1_effect",
                "b2",
                "b2_effect",
                "feasible",
                "in",
                "no",
                "w1"
            ]
        );
        assert_eq!(obj["no"], k + 1);
        let used: Vec<&str> = ["in", "w1", "b1", "b2"]
            .iter()
            .map(|f| obj[*f].as_str().unwrap())
            .collect();
        for m in members {
            assert_eq!(
                used.iter().filter(|u| **u == m).count(),
                1,
                "row {}: {used:?}",
                k + 1
            );
        }
        for e in ["b1_effect", "b2_effect"] {
            assert!(["faster", "slower"].contains(&obj[e].as_str().unwrap()));
        }
        // feasible is exactly "the two brakes have opposite effects"
        assert_eq!(
            obj["feasible"].as_bool().unwrap(),
            obj["b1_effect"] != obj["b2_effect"]
        );
    }
    assert_eq!(rows[1]["in"], "r");
    assert_eq!(rows[1]["w1"], "sl");
    assert_eq!(rows[1]["b1_effect"], "faster");
    assert_eq!(rows[1]["b2_effect"], "slower");
    assert_eq!(rows[1]["feasible"], true);
}

#[test]
fn configs_table_prints_every_arrangement() {
    let out = tvdsim(&["configs", "--i-sl", "1.4", "--i-ss", "2.5"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("i_sl = 1.4, i_ss = 2.5"));
    assert_eq!(
        text.lines()
            .filter(|l| l.ends_with(" yes") || l.ends_with(" no"))
            .count(),
        12
    );
}

#[test]
fn impossible_ratios_are_refused_with_exit_code_2_and_the_value_named() {
    for (args, needle) in [
        (
            vec!["configs", "--i-sl", "2.0", "--i-ss", "1.5"],
            "--i-ss 1.5",
        ),
        (vec!["configs", "--i-sl", "0.8"], "--i-sl 0.8"),
        (vec!["configs", "--i-sl", "-3"], "--i-sl -3"),
        (vec!["configs", "--i-ss", "NaN"], "--i-ss NaN"),
    ] {
        let out = tvdsim(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle) && err.contains("allowed"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn paper_json_with_one_study_holds_only_that_key() {
    let dir = tempfile::tempdir().unwrap();
    let v = paper_study_json("fig5", dir.path());
    let obj = v.as_object().unwrap();
    assert_eq!(obj.keys().collect::<Vec<_>>(), ["fig5"]);
    let b1 = &obj["fig5"]["B1"];
    let b2 = &obj["fig5"]["B2"];
    for k in ["in", "w1", "w2", "b1", "b2"] {
        assert!(b1[k].as_f64().unwrap().is_finite());
    }
    // mirror image: B1 speeds W1 up relative to W2, B2 the other way round
    let d1 = b1["w1"].as_f64().unwrap() - b1["w2"].as_f64().unwrap();
    let d2 = b2["w1"].as_f64().unwrap() - b2["w2"].as_f64().unwrap();
    assert!(d1 > 0.1 && d2 < -0.1 && (d1 + d2).abs() < 1e-9, "{d1} {d2}");
    for f in ["fig5.csv", "fig5.png"] {
        let meta = std::fs::metadata(dir.path().join(f)).unwrap();
        assert!(meta.len() > 1000, "{f} is {} bytes", meta.len());
    }
    let csv = std::fs::read_to_string(dir.path().join("fig5.csv")).unwrap();
    assert!(csv.starts_with("brake,time_s,w_in_radps,w_w1_radps,w_w2_radps,w_b1_radps,w_b2_radps"));
}

#[test]
fn paper_table1_json_equals_configs_json() {
    let dir = tempfile::tempdir().unwrap();
    let v = paper_study_json("table1", dir.path());
    assert_eq!(v["table1"], stdout_json(&tvdsim(&["configs", "--json"])));
}

#[test]
fn paper_list_names_the_studies_and_an_unknown_one_is_refused() {
    let out = tvdsim(&["paper", "--list"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.lines().any(|l| l.starts_with("table1")));
    assert!(text.lines().any(|l| l.starts_with("fig5")));
    let out = tvdsim(&["paper", "--study", "fig99"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("fig99") && err.contains("table1"), "{err}");
}

#[test]
fn check_runs_every_shipped_scene_writes_junit_and_passes() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("report.xml");
    let mut args = vec!["check", "--quiet", "--junit", junit.to_str().unwrap()];
    let scenes: Vec<String> = ["scenes/everyday", "scenes/paper", "scenes/surfaces"]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap())
        .map(|e| e.unwrap().path().display().to_string())
        .collect();
    assert!(scenes.len() >= 20, "{scenes:?}");
    args.extend(scenes.iter().map(String::as_str));
    let out = tvdsim(&args);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.lines().all(|l| l.starts_with("PASS")), "{text}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(
        xml.contains("failures=\"0\"") && xml.contains("<testcase"),
        "{xml}"
    );
}

#[test]
fn run_json_prints_one_summary_per_scene_with_the_documented_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = tvdsim(&[
        "run",
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
        "scenes/paper/rav_b2_no_steer.ron",
    ]);
    assert!(out.status.success());
    // the time series has the documented columns, one row per 10 ms sample
    let csv = std::fs::read_to_string(dir.path().join("paper-rav-b2-no-steer.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "t_s",
        "x_m",
        "y_m",
        "heading_deg",
        "yaw_rate_degps",
        "lateral_accel_mps2",
        "rl_kappa",
        "rr_fz_n",
        "fr_camber_deg",
        "rr_loaded_radius_m",
        "fl_mu_scale",
        "B2_torque_nm",
        "B2_state",
        "shaft_b2_radps",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "missing {col}: {header}"
        );
    }
    assert!(csv.lines().count() > 1000);
    assert!(dir.path().join("paper-rav-b2-no-steer.json").exists());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "outcome",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "radius_m",
        "radius_yaw_m",
        "final_position_m",
    ] {
        assert!(v.get(k).is_some(), "missing {k}: {v}");
    }
    assert_eq!(v["outcome"], "circle");
    assert!(v["final_position_m"][1].as_f64().unwrap() > 1.0);
}

#[test]
fn a_bad_scene_file_names_file_line_column_and_field_and_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(&path, "Scene(\n    driveline: (kind: XYZ),\n)\n").unwrap();
    let out = tvdsim(&["run", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.ron:2:") && err.contains("driveline.kind"),
        "{err}"
    );
    assert!(
        err.contains("Rav-TVD") && !err.contains("panicked"),
        "{err}"
    );
    std::fs::write(&path, "Scene(\n    duration_s: inf,\n)\n").unwrap();
    let out = tvdsim(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("duration_s"));
}

#[test]
fn paper_cornering_json_lists_four_drivelines_and_rav_turns_tighter_than_od_and_sa() {
    let dir = tempfile::tempdir().unwrap();
    let v = paper_study_json("cornering", dir.path());
    let rows = v["cornering"].as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["driveline"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["SA", "OD", "SPC-TVD", "Rav-TVD"]);
    let radius = |k: usize| rows[k]["radius_m"].as_f64().unwrap();
    assert!(radius(3) < radius(1) && radius(1) < radius(0), "{rows:?}");
    assert_eq!(rows[3]["actuation"], "B2");
    assert!(
        std::fs::metadata(dir.path().join("cornering.png"))
            .unwrap()
            .len()
            > 10_000
    );
}

#[test]
fn paper_table3_has_the_documented_rows_and_each_brake_turns_its_own_way() {
    let dir = tempfile::tempdir().unwrap();
    let v = paper_study_json("table3", dir.path());
    let rows = v["table3"].as_array().unwrap();
    // i_sl and i_ss with both brakes, each force with its own brake, three variations each
    assert_eq!(rows.len(), 18);
    for r in rows {
        let mut keys: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["brake", "parameter", "variation_pct", "y_at_5s_m"]);
        let y = r["y_at_5s_m"].as_f64().unwrap();
        match r["brake"].as_str().unwrap() {
            "B1" => assert!(y < -0.5, "{r}"),
            _ => assert!(y > 0.5, "{r}"),
        }
    }
    let csv = std::fs::read_to_string(dir.path().join("table3.csv")).unwrap();
    assert_eq!(csv.lines().count(), 19);
}

#[test]
fn paper_table4_covers_every_speed_and_steer_case() {
    let dir = tempfile::tempdir().unwrap();
    let v = paper_study_json("table4", dir.path());
    let rows = v["table4"].as_array().unwrap();
    assert_eq!(rows.len(), 24);
    for r in rows {
        let outcome = r["outcome"].as_str().unwrap();
        assert!(["straight", "circle", "spin", "rollover", "diverged"].contains(&outcome));
        // a radius only for a steady circle
        assert_eq!(r["radius_m"].is_number(), outcome == "circle", "{r}");
        if r["steer_deg"] == 0.0 && r["actuation"] == "none" {
            assert_eq!(outcome, "straight", "{r}");
        }
    }
    assert!(dir.path().join("table4.png").exists() && dir.path().join("table4.csv").exists());
}

#[test]
fn without_a_display_the_window_commands_say_so_in_one_line() {
    for args in [
        vec![],
        vec!["drive", "scenes/everyday/straight_launch.ron"],
        vec!["replay", "tests/replays/rav_step_steer.tvdr"],
    ] {
        let out = bin()
            .args(&args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            err.contains("no display") && err.contains("tvdsim run"),
            "{err}"
        );
    }
}

#[test]
fn replay_usage_errors_and_an_existing_record_file_exit_2_and_keep_the_file() {
    let out = tvdsim(&["replay"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("give a FILE to play"));
    let out = tvdsim(&["replay", "tests/replays/rav_step_steer.tvdr", "--at", "-1"]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    // a broken replay is refused before any window opens
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.tvdr");
    std::fs::write(&bad, b"TVDSIMRP").unwrap();
    let out = bin()
        .arg("replay")
        .arg(&bad)
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.tvdr: byte"));
    // a recording never goes over an existing file
    let keep = dir.path().join("keep.tvdr");
    std::fs::write(&keep, b"mine").unwrap();
    let out = bin()
        .args(["drive", "--record"])
        .arg(&keep)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("never overwritten"));
    assert_eq!(std::fs::read(&keep).unwrap(), b"mine");
}

/// Regression: a relative tire file was resolved against the scene's folder twice (once by
/// `Scene::with_files_from`, again by `build_car`), so a scene given by a relative path that names a
/// relative .tir looked for `dir/dir/x.tir`. Recording re-simulates through the same path.
#[test]
fn a_relative_tire_file_is_found_next_to_a_scene_given_by_a_relative_path() {
    let work = tempfile::tempdir().unwrap();
    let scenes = work.path().join("my_scenes");
    std::fs::create_dir(&scenes).unwrap();
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/assets/tires/pac2002_205_60R15.tir"
        ),
        scenes.join("car.tir"),
    )
    .unwrap();
    std::fs::write(
        scenes.join("short.ron"),
        "(duration_s: 0.2, maneuver: (launch_s: 0.1), tire: (file: \"car.tir\"))",
    )
    .unwrap();
    for extra in [&[][..], &["--record", "short.tvdr"][..]] {
        let out = bin()
            .current_dir(work.path())
            .args([
                "run",
                "my_scenes/short.ron",
                "--quiet",
                "--json",
                "--out",
                "out",
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{extra:?}: stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(work.path().join("short.tvdr").exists());
}

/// Issue 13's line, for the tire: a scene whose tire file is missing, a folder or not a .tir at
/// all is bad input (exit code 2, naming the scene's field and the tire file), as is an MF 6.1
/// file; it used to exit 1 from the run.
#[test]
fn a_scene_whose_tire_file_cannot_be_used_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("folder.tir")).unwrap();
    std::fs::write(dir.path().join("notes.tir"), "just some notes\n").unwrap();
    let sedan = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/tir/Sedan_Pac02Tire.tir"
    );
    let mf61 = std::fs::read_to_string(sedan)
        .unwrap()
        .replace("[MODEL]", "[MODEL]\nFITTYP = 61");
    std::fs::write(dir.path().join("mf61.tir"), mf61).unwrap();
    for (tire, says) in [
        ("missing.tir", "cannot read the file"),
        ("folder.tir", "cannot read the file"),
        ("notes.tir", "not an MF-Tyre property file"),
        ("mf61.tir", "key FITTYP: MF-Tyre 6.1 is not implemented"),
    ] {
        let scene = dir.path().join("s.ron");
        std::fs::write(&scene, format!("(duration_s: 0.1, tire: (file: {tire:?}))")).unwrap();
        for command in ["run", "check"] {
            let out = bin()
                .current_dir(dir.path())
                .args([command, "s.ron", "--quiet"])
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{command} {tire}: {stderr}");
            assert!(stderr.contains("s.ron:1:26: field tire.file: "), "{stderr}");
            assert!(stderr.contains(tire) && stderr.contains(says), "{stderr}");
        }
    }
}

/// Chrono's HMMWV tire (R0 0.47 m, FNOMIN 35 kN) on the default car (0.31 m, 2.6 and 3.3 kN
/// per wheel): the run goes ahead, with warnings on stderr naming both numbers.
#[test]
fn a_tire_that_does_not_fit_the_car_is_warned_about_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let hmmwv = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/tir/HMMWV_Pac02Tire.tir"
    );
    std::fs::write(
        dir.path().join("s.ron"),
        format!("(duration_s: 0.1, maneuver: (launch_s: 0.1), tire: (file: {hmmwv:?}))"),
    )
    .unwrap();
    let out = bin()
        .current_dir(dir.path())
        .args(["run", "s.ron", "--quiet", "--out", "out"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("warning: s.ron: tire "))
        .collect();
    assert_eq!(warnings.len(), 3, "{stderr}");
    assert!(warnings[0].contains("UNLOADED_RADIUS 0.4699 m") && warnings[0].contains("0.31 m"));
    // The default car's static wheel loads, as the vehicle model places them.
    let corners = tvdsim::vehicle::corners(&tvdsim::vehicle::VehicleParams::default());
    let (front, rear) = (corners[0].static_load_n, corners[2].static_load_n);
    assert!(
        warnings[1].contains(&format!("{front:.0} N (fl/fr)")) && warnings[1].contains("20332 N"),
        "{}",
        warnings[1]
    );
    assert!(
        warnings[2].contains(&format!("{rear:.0} N (rl/rr)")),
        "{}",
        warnings[2]
    );
    // The built-in tire fits the default car: no warning.
    std::fs::write(
        dir.path().join("s.ron"),
        "(duration_s: 0.1, maneuver: (launch_s: 0.1))",
    )
    .unwrap();
    let out = bin()
        .current_dir(dir.path())
        .args(["run", "s.ron", "--quiet", "--out", "out"])
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}

/// `tvdsim tire ARGS... --json --out DIR`, parsed.
fn tire_json(extra: &[&str], out_dir: &std::path::Path) -> serde_json::Value {
    let mut args = vec!["tire", "--json", "--out", out_dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    stdout_json(&tvdsim(&args))
}

fn pairs(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

#[test]
fn tire_json_cornering_stiffness_rises_with_load_then_saturates() {
    let dir = tempfile::tempdir().unwrap();
    let loads = [
        "1000", "2000", "3000", "4000", "6000", "8000", "10000", "12000",
    ];
    let extra: Vec<&str> = loads.iter().flat_map(|l| ["--load", *l]).collect();
    let v = tire_json(&extra, dir.path());
    let obj = v.as_object().unwrap();
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["cornering_stiffness_n_per_rad", "curves", "scaling", "tire"]
    );
    let c = pairs(&v["cornering_stiffness_n_per_rad"]);
    let fz: Vec<f64> = c.iter().map(|p| p.0).collect();
    assert_eq!(fz, [1e3, 2e3, 3e3, 4e3, 6e3, 8e3, 10e3, 12e3]);
    // Rising at light loads, ever less per newton, a maximum between 8 and 10 kN (MF 5.2:
    // sin(2 atan(Fz / (PKY2 Fz0))) peaks at PKY2 Fz0 = 8.5 kN) and falling beyond.
    let per_n: Vec<f64> = c
        .windows(2)
        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        .collect();
    assert!(per_n[..5].iter().all(|s| *s > 0.0), "{c:?}");
    assert!(
        per_n.windows(2).all(|w| w[1] < w[0]),
        "not saturating: {per_n:?}"
    );
    assert!(per_n[6] < 0.0, "{c:?}");
    // Per unit load the built-in tire as a scene uses it: 20.7 per radian at 4 kN, which is the
    // book set's 11.5 times the scene's LKY.
    let scaling = &v["scaling"];
    let lky = scaling["LKY"].as_f64().unwrap();
    let book = -tvdsim::tire::combined_forces(
        &tvdsim::tire::MfCoefficients::default(),
        4000.0,
        0.0,
        0.0,
        0.0,
    )
    .ky_n_per_rad;
    assert!(
        (c[3].1 - lky * book).abs() < 1e-6 * c[3].1,
        "{} vs {lky} * {book}",
        c[3].1
    );
    assert_eq!(scaling["LMUY"], 1.0);
}

#[test]
fn tire_json_peaks_are_the_friction_coefficients_of_the_file() {
    // Fy and Fx peaks over the curves, per unit load, against mu = PD1 + PD2 dfz of the file
    // (the lateral curve is shifted up and down by SVy, so the mean of both peaks is mu_y).
    let dir = tempfile::tempdir().unwrap();
    let v = tire_json(&[], dir.path());
    assert_eq!(v["tire"], "pac2002_205_60R15");
    let c = tvdsim::tire::MfCoefficients::default();
    let curves = v["curves"].as_array().unwrap();
    let loads: Vec<f64> = curves.iter().map(|x| x["fz_n"].as_f64().unwrap()).collect();
    assert_eq!(loads, [2000.0, 4000.0, 6000.0, 8000.0]);
    for curve in curves {
        let fz = curve["fz_n"].as_f64().unwrap();
        let dfz = (fz - c.fnomin_n) / c.fnomin_n;
        let fy = pairs(&curve["fy_pure"]);
        let fx = pairs(&curve["fx_pure"]);
        assert_eq!((fy.len(), fy[0].0, fy[fy.len() - 1].0), (121, -15.0, 15.0));
        assert_eq!((fx.len(), fx[0].0, fx[fx.len() - 1].0), (201, -1.0, 1.0));
        let max = |p: &[(f64, f64)]| p.iter().map(|q| q.1).fold(f64::MIN, f64::max);
        let min = |p: &[(f64, f64)]| p.iter().map(|q| q.1).fold(f64::MAX, f64::min);
        let mu_y = 0.5 * (max(&fy) - min(&fy)) / fz;
        let mu_x = max(&fx) / fz;
        let expected_y = (c.pdy1 + c.pdy2 * dfz).abs();
        let expected_x = c.pdx1 + c.pdx2 * dfz;
        // The 0.25 deg / 0.01 grids sample the peaks to within 0.5 %.
        assert!(
            (mu_y - expected_y).abs() < 5e-3 * expected_y,
            "Fz {fz}: mu_y {mu_y}"
        );
        assert!(
            (mu_x - expected_x).abs() < 5e-3 * expected_x,
            "Fz {fz}: mu_x {mu_x}"
        );
        // ISO signs: a positive slip angle pushes right, a driving slip forward.
        assert!(fy[100].1 < 0.0 && fx[150].1 > 0.0);
    }
}

#[test]
fn tire_of_a_file_uses_its_own_scaling_and_writes_curves_that_are_not_silently_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/tires/pac2002_205_60R15.tir"
    );
    let out = tvdsim(&["tire", file, "--out", dir.path().to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    for f in [
        "fy_pure.csv",
        "fx_pure.csv",
        "friction_ellipse.csv",
        "cornering_stiffness.csv",
        "curves.png",
    ] {
        let path = dir.path().join(f);
        assert!(path.is_file(), "{f} missing");
        assert!(
            stderr.contains(&format!("wrote {}", path.display())),
            "{stderr}"
        );
    }
    let png = std::fs::read(dir.path().join("curves.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let header = std::fs::read_to_string(dir.path().join("fy_pure.csv")).unwrap();
    assert!(
        header.starts_with("alpha_deg,fy_at_2000_n,fy_at_4000_n,"),
        "{header}"
    );
    // The same file through --json: LKY is the file's (1), so the cornering stiffness is the
    // book set's, and a second run names the files it replaces.
    let again = tvdsim(&[
        "tire",
        file,
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let v = stdout_json(&again);
    assert_eq!(v["tire"], "pac2002_205_60R15");
    assert_eq!(v["scaling"]["LKY"], 1.0);
    let c = pairs(&v["cornering_stiffness_n_per_rad"]);
    assert!((c[1].1 - 46_009.1).abs() < 0.1, "{c:?}");
    assert!(String::from_utf8_lossy(&again.stderr).contains("replaced "));
}

#[test]
fn tire_bad_input_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.tir");
    let out = tvdsim(&["tire", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("nope.tir") && err.contains("cannot read"),
        "{err}"
    );
    for bad in ["-5", "0", "nan", "1e9"] {
        let out = tvdsim(&["tire", "--load", bad, "--out", dir.path().to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "--load {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--load") && err.contains("> 0"),
            "{bad}: {err}"
        );
    }
    let out = tvdsim(&["tire", "--load", "heavy"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--load"));
    // Nothing was written for the refused loads.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
