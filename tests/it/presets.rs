//! `tvdsim maneuvers --vehicle` and scenes that name a preset, run as a user would: the table is
//! the named car's (its own understeer gradient, measured), and an unknown preset or a bad
//! vehicle file exits 2 naming what is allowed or where the file is wrong.

use crate::common::tvdsim;

fn circle_rows(vehicle: Option<&str>, out: &std::path::Path) -> Vec<serde_json::Value> {
    let mut a = vec![
        "maneuvers",
        "--json",
        "--maneuver",
        "steady_circle",
        "--driveline",
        "OD",
        "--surface",
        "dry",
        "--out",
        out.to_str().unwrap(),
    ];
    if let Some(v) = vehicle {
        a.extend(["--vehicle", v]);
    }
    let o = tvdsim(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v.as_array().unwrap().clone()
}

fn gradient(rows: &[serde_json::Value]) -> f64 {
    let r = rows
        .iter()
        .find(|r| r["control"] == "passive")
        .expect("a passive row");
    r["metrics"]["understeer_gradient_deg_per_g"]
        .as_f64()
        .unwrap()
}

/// The table of a preset is that car's: the Ford Escort (62 % on its front axle) understeers more
/// than the paper's car, and the same run from a vehicle file's path gives the same numbers.
#[test]
fn the_maneuver_table_of_a_preset_is_that_cars() {
    let dir = tempfile::tempdir().unwrap();
    let paper = gradient(&circle_rows(None, dir.path()));
    let escort_rows = circle_rows(Some("ford_escort"), dir.path());
    let escort = gradient(&escort_rows);
    eprintln!("understeer gradient: paper car {paper:.3}, Ford Escort {escort:.3} deg/g");
    assert!(escort > paper + 0.1, "escort {escort} vs paper {paper}");
    let by_path = gradient(&circle_rows(Some("vehicles/ford_escort.ron"), dir.path()));
    assert_eq!(by_path, escort);
}

#[test]
fn an_unknown_preset_exits_2_listing_the_presets() {
    let o = tvdsim(&[
        "maneuvers",
        "--vehicle",
        "bmw_330i",
        "--out",
        "/nonexistent/never",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    for want in [
        "--vehicle bmw_330i",
        "bmw_320i",
        "chrono_sedan",
        "vw_vanagon",
    ] {
        assert!(err.contains(want), "{err}");
    }
}

#[test]
fn a_bad_vehicle_file_exits_2_at_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let car = dir.path().join("car.ron");
    std::fs::write(&car, "(\n  vehicle: (\n    cg_height_m: -1.0,\n  ),\n)").unwrap();
    let o = tvdsim(&[
        "maneuvers",
        "--vehicle",
        car.to_str().unwrap(),
        "--out",
        "/nonexistent/never",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("car.ron:3:5: field vehicle.cg_height_m: -1 is out of range"),
        "{err}"
    );
    // the same file named by a scene
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, "(vehicle: (file: \"car.ron\"))").unwrap();
    let o = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("car.ron:3:5: field vehicle.cg_height_m"),
        "{err}"
    );
    // and an unknown preset in a scene, at the scene's line and column
    std::fs::write(&scene, "(\n vehicle: (preset: \"nope\"),\n)").unwrap();
    let o = tvdsim(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("s.ron:2:12: field vehicle.preset: unknown preset `nope`"),
        "{err}"
    );
}
