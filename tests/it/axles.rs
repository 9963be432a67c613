//! Per-axle vehicle data at the command line (issue 26): `tvdsim tire --scene` shows the tire a
//! scene puts on an axle, with the scene's scaling applied and named; a scene with an axle value
//! out of range is bad input, exit 2 at its line and column.

use std::path::Path;

use crate::common::tvdsim;

/// `tvdsim tire ARGS... --json --out DIR`, parsed; it must succeed.
fn tire_json(extra: &[&str], out_dir: &Path) -> serde_json::Value {
    let mut args = vec!["tire", "--json", "--out", out_dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = tvdsim(&args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON value")
}

/// The peak |Fy| of each load's pure lateral curve, by load.
fn peak_fy(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let peak = c["fy_pure"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p[1].as_f64().unwrap().abs())
                .fold(0.0, f64::max);
            (c["fz_n"].as_f64().unwrap(), peak)
        })
        .collect()
}

/// Regression: `tvdsim tire` showed a tire without the scene's `tire.scaling`, so the curves
/// were not the ones the run used. A scene with LMUY 0.8 (on its rear axle only, the front
/// shared) gives the rear's peak Fy at 0.8 times the unscaled tire's, the front's unchanged, and
/// the output names the factors.
#[test]
fn tire_with_a_scene_applies_its_axles_scaling_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, "(tire: (rear: (scaling: (lmuy: 0.8))))").unwrap();
    let scene_arg = scene.to_str().unwrap();
    let plain = tire_json(&[], &dir.path().join("plain"));
    let rear = tire_json(
        &["--scene", scene_arg, "--axle", "rear"],
        &dir.path().join("rear"),
    );
    let front = tire_json(&["--scene", scene_arg], &dir.path().join("front"));
    assert_eq!(
        (rear["axle"].as_str(), front["axle"].as_str()),
        (Some("rear"), Some("front"))
    );
    assert_eq!(rear["scene_scaling"], serde_json::json!({"LMUY": 0.8}));
    assert_eq!(front["scene_scaling"], serde_json::json!({}));
    assert_eq!(front["curves"], plain["curves"]);
    let (p, r) = (peak_fy(&plain), peak_fy(&rear));
    assert_eq!(p.len(), 4);
    for ((fz, unscaled), (fz_r, scaled)) in p.iter().zip(&r) {
        assert_eq!(fz, fz_r);
        // MF 5.2's peak D and shift SVy both carry LMUY; the 0.25 deg grid samples the peak
        // (whose slip angle moves with B = K / (C D)) to within 0.5 %.
        let ratio = scaled / unscaled;
        assert!(
            (ratio - 0.8).abs() < 5e-3 * 0.8,
            "Fz {fz}: {scaled} / {unscaled} = {ratio}"
        );
    }
    // the table says which scaling it drew
    let out = tvdsim(&[
        "tire",
        "--scene",
        scene_arg,
        "--axle",
        "rear",
        "--out",
        dir.path().join("t").to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("s.ron (rear axle): LMUY x 0.8"), "{text}");
}

/// `--axle` needs `--scene`; a .tir file and `--scene` together are refused; a bad scene is
/// bad input. All exit 2.
#[test]
fn tire_refuses_an_axle_without_a_scene_and_a_bad_scene() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "(vehicle: (rear: (toe_deg: 5.0)))").unwrap();
    for args in [
        vec!["tire", "--axle", "rear"],
        vec!["tire", "x.tir", "--scene", bad.to_str().unwrap()],
        vec!["tire", "--scene", bad.to_str().unwrap(), "--axle", "middle"],
        vec!["tire", "--scene", bad.to_str().unwrap()],
    ] {
        let out = tvdsim(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    }
    let out = tvdsim(&["tire", "--scene", bad.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("bad.ron:1:") && stderr.contains("vehicle.rear.toe_deg"),
        "{stderr}"
    );
}

/// A run of a scene whose axle value is out of range, or whose rear tire file is missing, exits
/// 2 naming the file, line, column and the axle's field.
#[test]
fn a_scene_with_a_bad_axle_value_exits_2_at_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.ron");
    for (text, field) in [
        (
            "(\n  vehicle: (\n    front: (track_m: 4.0),\n  ),\n)",
            "vehicle.front.track_m",
        ),
        ("(tire: (rear: (file: \"nope.tir\")))", "tire.rear.file"),
    ] {
        std::fs::write(&scene, text).unwrap();
        let out = tvdsim(&[
            "run",
            "--quiet",
            scene.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        // the line and column of the field's name in the text
        let key = field.rsplit('.').next().unwrap();
        let at = text.find(&format!("{key}:")).unwrap();
        let line = text[..at].matches('\n').count() + 1;
        let column = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
        assert!(
            stderr.contains(&format!("s.ron:{line}:{column}: field {field}")),
            "{stderr}"
        );
    }
}
