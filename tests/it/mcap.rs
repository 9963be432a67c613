//! `--mcap`, read back by an independent reader: the MCAP project's Python library and protobuf
//! decoder (`tests/mcap_read.py`, run with the interpreter in `TVDSIM_PYTHON`, a virtual
//! environment `.ci/run` makes). Checked against the run's own CSV: the channel list, the message
//! count, the time range, the decoded world -> chassis poses, and every CSV column as a field of
//! a plot topic. Without the reader these tests say they skipped, unless
//! `TVDSIM_REQUIRE_MCAP_READER=1` (set by `.ci/run`), where a missing reader is a failure.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

use crate::common::{python_that_imports, tvdsim};

/// A short run that uses every part of the file: a launch before t = 0, a steer step, and the
/// brake B1 on from 0.3 s (the actuator slips, so its state and slip power change).
const SCENE: &str = r#"Scene(
    name: "mcap-test",
    driveline: (kind: Rav-TVD),
    duration_s: 1.0,
    maneuver: (
        launch_s: 0.5,
        steer_deg: (initial: 0.0, points: [(0.1, 2.0)]),
        actuator1_n: (initial: 0.0, points: [(0.3, 7200.0)]),
    ),
)"#;

/// The CSV's columns are printed with 6 decimals (`export::csv`), so a value read back from the
/// MCAP file (full f64) differs from its CSV text by at most half the last digit, 5e-7.
const CSV_ROUNDING: f64 = 5e-7;
/// `t_s` is printed with 4 decimals: 5e-5 s, i.e. 50 000 ns.
const CSV_TIME_ROUNDING_NS: f64 = 5e4;

/// The interpreter with `mcap` and `mcap_protobuf`, or `None` when there is none.
fn reader_python() -> Option<PathBuf> {
    python_that_imports(
        "mcap.reader, mcap_protobuf.decoder",
        "TVDSIM_REQUIRE_MCAP_READER",
        "MCAP reader",
    )
}

/// The run's CSV as column name -> values (the `*_state` columns kept as text).
struct Csv {
    header: Vec<String>,
    columns: BTreeMap<String, Vec<String>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        let mut columns: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for row in r.records() {
            for (h, v) in header.iter().zip(row.unwrap().iter()) {
                columns.entry(h.clone()).or_default().push(v.to_string());
            }
        }
        Csv { header, columns }
    }

    fn num(&self, col: &str) -> Vec<f64> {
        self.columns[col]
            .iter()
            .map(|v| v.parse().unwrap())
            .collect()
    }

    fn rows(&self) -> usize {
        self.columns["t_s"].len()
    }

    /// Actuator names: the columns `<name>_force_n`.
    fn actuators(&self) -> Vec<String> {
        self.header
            .iter()
            .filter_map(|h| h.strip_suffix("_force_n").map(String::from))
            .collect()
    }

    /// Shaft names: the columns `shaft_<name>_radps`.
    fn shafts(&self) -> Vec<String> {
        self.header
            .iter()
            .filter_map(|h| h.strip_prefix("shaft_")?.strip_suffix("_radps"))
            .map(String::from)
            .collect()
    }
}

/// One run with `--mcap`, read back once for all the tests: (the CSV, the reader's JSON, the
/// MCAP bytes, the scene file's folder).
struct Export {
    csv: Csv,
    read: Value,
    bytes: Vec<u8>,
    _dir: tempfile::TempDir,
}

fn export() -> Option<&'static Export> {
    static EXPORT: OnceLock<Option<Export>> = OnceLock::new();
    EXPORT
        .get_or_init(|| {
            let python = reader_python()?;
            let dir = tempfile::tempdir().unwrap();
            let scene = dir.path().join("mcap-test.ron");
            std::fs::write(&scene, SCENE).unwrap();
            let mcap = dir.path().join("run.mcap");
            let out = tvdsim(&[
                "run",
                scene.to_str().unwrap(),
                "--quiet",
                "--out",
                dir.path().to_str().unwrap(),
                "--mcap",
                mcap.to_str().unwrap(),
            ]);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let read = read_back(&python, &mcap);
            Some(Export {
                csv: Csv::read(&dir.path().join("mcap-test.csv")),
                read: serde_json::from_slice(&read.stdout).unwrap(),
                bytes: std::fs::read(&mcap).unwrap(),
                _dir: dir,
            })
        })
        .as_ref()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The independent reader's output on `mcap`: `tests/mcap_read.py` run by `python`, which must
/// succeed.
fn read_back(python: &Path, mcap: &Path) -> std::process::Output {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap_read.py");
    let read = Command::new(python).arg(script).arg(mcap).output().unwrap();
    assert!(
        read.status.success(),
        "the reader failed: {}",
        String::from_utf8_lossy(&read.stderr)
    );
    read
}

#[test]
fn the_channels_and_message_count_are_what_the_csv_columns_call_for() {
    let Some(e) = export() else { return };
    let topics: Vec<&str> = e.read["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["topic"].as_str().unwrap())
        .collect();
    let mut expected: Vec<String> = ["/tf", "/scene", "/body", "/command"]
        .map(String::from)
        .to_vec();
    expected.extend(["fl", "fr", "rl", "rr"].map(|c| format!("/wheel/{c}")));
    expected.extend(e.csv.actuators().iter().map(|a| format!("/actuator/{a}")));
    expected.extend(e.csv.shafts().iter().map(|s| format!("/shaft/{s}")));
    expected.push("/yaw_control".into());
    let mut sorted_topics = topics.clone();
    sorted_topics.sort_unstable();
    let mut sorted_expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    sorted_expected.sort_unstable();
    assert_eq!(sorted_topics, sorted_expected);
    for c in e.read["channels"].as_array().unwrap() {
        assert_eq!(c["message_encoding"], "protobuf", "{c}");
        assert_eq!(c["schema_encoding"], "protobuf", "{c}");
    }
    let schema_of = |topic: &str| {
        e.read["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["topic"] == topic)
            .unwrap()["schema"]
            .clone()
    };
    assert_eq!(schema_of("/tf"), "foxglove.FrameTransforms");
    assert_eq!(schema_of("/scene"), "foxglove.SceneUpdate");

    // One message per sample on every topic, and the scene's static entities once more.
    let rows = e.csv.rows() as u64;
    let per_sample = expected.len() as u64;
    let count = e.read["statistics"]["message_count"].as_u64().unwrap();
    assert_eq!(count, rows * per_sample + 1, "{rows} samples");
    assert_eq!(e.read["counted"].as_u64().unwrap(), count);
    let per_channel = e.read["statistics"]["channel_message_counts"]
        .as_object()
        .unwrap();
    for t in &expected {
        let want = rows + u64::from(t == "/scene");
        assert_eq!(per_channel[t].as_u64(), Some(want), "{t}");
    }
}

#[test]
fn the_time_range_is_the_runs_in_simulation_time_since_its_start() {
    let Some(e) = export() else { return };
    // Log time 0 is the run's start, the car at rest at scene time -launch_s (0.5 s here).
    let meta = &e.read["metadata"]["tvdsim"];
    let t0: f64 = meta["scene_time_at_log_time_zero_s"]
        .as_str()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(t0, -0.5);
    let t = e.csv.num("t_s");
    let s = &e.read["statistics"];
    let start = s["start_ns"].as_f64().unwrap();
    let end = s["end_ns"].as_f64().unwrap();
    let first = (t[0] - t0) * 1e9;
    let last = (t[t.len() - 1] - t0) * 1e9;
    assert!(close(start, first, CSV_TIME_ROUNDING_NS), "{start} {first}");
    assert!(close(end, last, CSV_TIME_ROUNDING_NS), "{end} {last}");
    // The run is 1.5 s long (0.5 s launch, 1 s measured), sampled from its first tick.
    assert!(close(end, 1.5e9, CSV_TIME_ROUNDING_NS), "{end}");
    let poses = e.read["poses"].as_array().unwrap();
    for (k, p) in poses.iter().enumerate() {
        let ns = p[0].as_f64().unwrap();
        assert!(close(ns, (t[k] - t0) * 1e9, CSV_TIME_ROUNDING_NS), "{k}");
    }
}

#[test]
fn the_decoded_chassis_poses_equal_the_csvs_position_heading_and_roll() {
    let Some(e) = export() else { return };
    let poses = e.read["poses"].as_array().unwrap();
    assert_eq!(poses.len(), e.csv.rows());
    let (x, y) = (e.csv.num("x_m"), e.csv.num("y_m"));
    let (heading, roll) = (e.csv.num("heading_deg"), e.csv.num("roll_deg"));
    let mut turned = 0.0f64;
    for (k, p) in poses.iter().enumerate() {
        let v: Vec<f64> = p.as_array().unwrap()[1..]
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let &[tx, ty, _tz, qx, qy, qz, qw] = v.as_slice() else {
            panic!("{p}")
        };
        assert!(close(tx, x[k], CSV_ROUNDING), "x at {k}: {tx} {}", x[k]);
        assert!(close(ty, y[k], CSV_ROUNDING), "y at {k}: {ty} {}", y[k]);
        assert!(close(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-12));
        // Z-Y-X Euler angles of the quaternion (pitch is not sampled, so it is 0).
        let yaw = (2.0 * (qw * qz + qx * qy))
            .atan2(1.0 - 2.0 * (qy * qy + qz * qz))
            .to_degrees();
        let rl = (2.0 * (qw * qx + qy * qz))
            .atan2(1.0 - 2.0 * (qx * qx + qy * qy))
            .to_degrees();
        let pitch = (2.0 * (qw * qy - qz * qx)).asin();
        // The CSV's heading is unwrapped; the quaternion's yaw lies in (-180, 180].
        let d = (yaw - heading[k] + 180.0).rem_euclid(360.0) - 180.0;
        assert!(
            d.abs() <= CSV_ROUNDING + 1e-9,
            "heading at {k}: {yaw} {}",
            heading[k]
        );
        assert!(close(rl, roll[k], CSV_ROUNDING + 1e-9), "roll at {k}");
        assert!(pitch.abs() < 1e-12);
        turned = turned.max(heading[k].abs());
    }
    // The steer step turned the car, so the headings compared above are not all zero.
    assert!(turned > 1.0, "{turned}");
    // Every wheel hangs from the chassis by its hub (steer), and spins in its wheel frame.
    let frames = e.read["wheel_frames"].as_array().unwrap();
    for c in ["fl", "fr", "rl", "rr"] {
        let hub = format!("{c}_hub");
        let wheel = format!("{c}_wheel");
        assert!(
            frames
                .iter()
                .any(|f| f[0] == "chassis" && f[1] == hub.as_str())
        );
        assert!(
            frames
                .iter()
                .any(|f| f[0] == hub.as_str() && f[1] == wheel.as_str())
        );
    }
}

/// The topic and field a CSV column is found at.
fn topic_field(csv: &Csv, col: &str) -> (String, String) {
    const BODY: [&str; 10] = [
        "t_s",
        "x_m",
        "y_m",
        "heading_deg",
        "speed_kmh",
        "yaw_rate_degps",
        "lateral_accel_mps2",
        "sideslip_deg",
        "roll_deg",
        "drive_torque_nm",
    ];
    if BODY.contains(&col) {
        return ("/body".into(), col.into());
    }
    if col == "target_speed_kmh" || col == "steer_deg" {
        return ("/command".into(), col.into());
    }
    if col == "yaw_rate_ref_degps" || col == "yaw_moment_demand_nm" {
        return ("/yaw_control".into(), col.into());
    }
    if let Some(s) = col
        .strip_prefix("shaft_")
        .and_then(|c| c.strip_suffix("_radps"))
    {
        return (format!("/shaft/{s}"), "speed_radps".into());
    }
    for c in ["fl", "fr", "rl", "rr"] {
        if let Some(q) = col.strip_prefix(&format!("{c}_")) {
            return (format!("/wheel/{c}"), q.into());
        }
    }
    for a in csv.actuators() {
        if let Some(q) = col.strip_prefix(&format!("{a}_")) {
            return (format!("/actuator/{a}"), q.into());
        }
    }
    panic!("no topic for the CSV column {col}")
}

#[test]
fn every_csv_column_is_a_plot_field_with_the_same_values() {
    let Some(e) = export() else { return };
    let plots = e.read["plots"].as_object().unwrap();
    // The CSV's state labels, as the protobuf enum's value names.
    let state_name = |label: &str| match label {
        "open" => "Open",
        "slip+" => "SlipForward",
        "stuck" => "Stuck",
        "slip-" => "SlipBackward",
        other => panic!("state {other}"),
    };
    let mut states_seen = std::collections::BTreeSet::new();
    for col in &e.csv.header {
        let (topic, field) = topic_field(&e.csv, col);
        let msgs = plots[&topic].as_array().unwrap();
        assert_eq!(msgs.len(), e.csv.rows(), "{topic}");
        for (k, text) in e.csv.columns[col].iter().enumerate() {
            let got = &msgs[k][&field];
            if col.ends_with("_state") {
                assert_eq!(got.as_str(), Some(state_name(text)), "{col} at {k}");
                states_seen.insert(text.clone());
            } else {
                let want: f64 = text.parse().unwrap();
                let got = got.as_f64().unwrap_or_else(|| panic!("{topic}.{field}"));
                // t_s has 4 decimals in the CSV, the rest 6.
                let tol = if col == "t_s" { 5e-5 } else { CSV_ROUNDING };
                assert!(close(got, want, tol), "{col} at {k}: {got} vs {want}");
            }
        }
    }
    // B1 went on during the run: its state changed, so the enum was really compared.
    assert!(states_seen.len() >= 2, "{states_seen:?}");
}

#[test]
fn the_scene_has_the_pad_body_wheels_trajectory_and_force_arrows_and_the_metadata_the_scene() {
    let Some(e) = export() else { return };
    let first = e.read["scene_first_update"].as_object().unwrap();
    assert_eq!(first["pad"]["frame"], "world");
    assert_eq!(first["pad"]["cubes"], 1);
    assert_eq!(first["body"]["frame"], "chassis");
    for c in ["fl", "fr", "rl", "rr"] {
        let w = &first[&format!("wheel/{c}")];
        assert_eq!(w["frame"], format!("{c}_wheel").as_str());
        assert_eq!(w["cylinders"], 1);
    }
    let ids: Vec<&str> = e.read["scene_entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for c in ["fl", "fr", "rl", "rr"] {
        assert!(ids.contains(&format!("force/{c}").as_str()), "{ids:?}");
    }
    // 151 samples in pieces of 64: three pieces of the trajectory line.
    let pieces = ids.iter().filter(|i| i.starts_with("trajectory/")).count();
    assert_eq!(pieces, e.csv.rows().div_ceil(64), "{ids:?}");
    let scene = &e.read["metadata"]["scene"];
    assert_eq!(scene["name"], "mcap-test");
    let ron = scene["ron"].as_str().unwrap();
    assert!(
        ron.contains("launch_s: 0.5") && ron.contains("7200.0"),
        "{ron}"
    );
    let summary: Value =
        serde_json::from_str(e.read["metadata"]["summary"]["json"].as_str().unwrap()).unwrap();
    assert_eq!(summary["scene"], "mcap-test");
}

#[test]
fn replay_export_writes_the_same_frames_and_plots_as_the_recorded_run() {
    let Some(e) = export() else { return };
    let python = reader_python().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mcap-test.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let tvdr = dir.path().join("run.tvdr");
    let out = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.path().to_str().unwrap(),
        "--record",
        tvdr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mcap = dir.path().join("replayed.mcap");
    let out = tvdsim(&[
        "replay",
        "export",
        tvdr.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let replayed: Value = serde_json::from_slice(&read_back(&python, &mcap).stdout).unwrap();
    // Re-simulation is bit for bit, so the frames, plots and counts are the run's exactly.
    for key in ["channels", "statistics", "poses", "plots", "scene_entities"] {
        assert!(replayed[key] == e.read[key], "{key} differs");
    }
    // The summary record leaves out the machine's fields, so the whole file is the run's.
    assert!(std::fs::read(&mcap).unwrap() == e.bytes, "the files differ");
}

#[test]
fn an_existing_mcap_file_is_refused_before_the_run_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mcap-test.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let mcap = dir.path().join("mine.mcap");
    std::fs::write(&mcap, b"mine").unwrap();
    let out_dir = dir.path().join("out");
    let out = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(mcap.to_str().unwrap()) && err.contains("never overwritten"),
        "{err}"
    );
    assert_eq!(std::fs::read(&mcap).unwrap(), b"mine");
    assert!(!out_dir.exists(), "nothing ran");
}

#[test]
fn an_mcap_path_that_cannot_be_a_file_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mcap-test.ron");
    std::fs::write(&scene, SCENE).unwrap();
    // A path below a regular file: no folder can be made there.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"x").unwrap();
    let bad = blocker.join("run.mcap");
    let out = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.path().join("out").to_str().unwrap(),
        "--mcap",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(bad.to_str().unwrap()), "{err}");
    // A folder is an existing path: refused like a file, named.
    let folder = dir.path().join("folder.mcap");
    std::fs::create_dir(&folder).unwrap();
    let out = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.path().join("out").to_str().unwrap(),
        "--mcap",
        folder.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(folder.to_str().unwrap()) && err.contains("is a folder"),
        "{err}"
    );
}

#[test]
fn mcap_with_two_scenes_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mcap-test.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let mcap = dir.path().join("two.mcap");
    let s = scene.to_str().unwrap();
    let out = tvdsim(&["run", s, s, "--mcap", mcap.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("exactly one scene"), "{err}");
    assert!(!mcap.exists());
}
