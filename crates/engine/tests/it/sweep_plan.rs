//! The example sweep plans shipped in examples/sweeps load and expand to the points their
//! comments promise; plan files on disk resolve their base scenes and report unreadable files.

use crate::common::repo;
use std::path::Path;

use tvdsim_engine::driveline::DrivelineSpec;
use tvdsim_engine::sweep::{ParameterValue, load_plan};

fn example(name: &str) -> std::path::PathBuf {
    repo("examples/sweeps").join(name)
}

fn ratios(s: &tvdsim_engine::scene::Scene) -> (f64, f64) {
    match &s.driveline {
        DrivelineSpec::RavTvd(r) => (r.ratios.i_sl, r.ratios.i_ss),
        other => panic!("not a Rav-TVD: {other:?}"),
    }
}

#[test]
fn the_table3_plan_is_each_parameter_from_minus_to_plus_20_percent_with_each_brake() {
    let plan = load_plan(&example("table3.sweep.ron")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        plan.parameter_paths(),
        [
            "driveline.i_sl",
            "driveline.i_ss",
            "maneuver.actuator1_n.points.0.1",
            "maneuver.actuator2_n.points.0.1"
        ]
    );
    let points = plan.points().unwrap();
    // Two brakes x (i_sl, i_ss, the brake's own force) x 9 steps of 5 %.
    assert_eq!(points.len(), 2 * 3 * 9);
    let steps: Vec<f64> = (0..9).map(|k| 0.8 + 0.05 * f64::from(k)).collect();
    for (block, brake) in [(0, 1), (1, 2)] {
        let pts = &points[27 * block..27 * (block + 1)];
        for (k, f) in steps.iter().enumerate() {
            let (i_sl, _) = ratios(&pts[k].scene);
            let (_, i_ss) = ratios(&pts[9 + k].scene);
            assert!((i_sl - 1.5 * f).abs() < 1e-12, "i_sl {i_sl} at {f}");
            assert!((i_ss - 2.0 * f).abs() < 1e-12, "i_ss {i_ss} at {f}");
            let m = &pts[18 + k].scene.maneuver;
            let (on, off) = if brake == 1 {
                (&m.actuator1_n, &m.actuator2_n)
            } else {
                (&m.actuator2_n, &m.actuator1_n)
            };
            assert!((on.value_at(1.0) - 7200.0 * f).abs() < 1e-9, "force at {f}");
            assert_eq!(off.value_at(1.0), 0.0);
        }
        // The 0 % steps are the calibration scene itself: the same hash thrice.
        assert_eq!(pts[4].hash, pts[13].hash);
        assert_eq!(pts[4].hash, pts[22].hash);
    }
    // A B1 point shows B1's force and leaves the other brake's column empty.
    assert_eq!(points[0].values[2].1, ParameterValue::Number(7200.0));
    assert_eq!(points[0].values[3].1, ParameterValue::Text(String::new()));
}

#[test]
fn the_design_map_plan_keeps_only_the_valid_ravigneaux_pairs() {
    let plan = load_plan(&example("design_map.sweep.ron")).unwrap_or_else(|e| panic!("{e}"));
    let points = plan.points().unwrap();
    let i_sl: Vec<f64> = (0..10).map(|k| 1.1 + 0.2 * f64::from(k)).collect();
    let i_ss: Vec<f64> = (0..10).map(|k| 1.2 + 0.2 * f64::from(k)).collect();
    let valid = i_sl
        .iter()
        .flat_map(|a| i_ss.iter().filter(move |b| *b > a))
        .count();
    assert_eq!(valid, 55);
    assert_eq!(points.len(), 2 * valid);
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p.index, k);
        let (a, b) = ratios(&p.scene);
        assert!(b > a && a > 1.0, "point {k}: {a}, {b}");
    }
    // The second block runs the 5 degree turn with B2.
    assert_eq!(points[0].scene.maneuver.steer_deg.value_at(1.0), 0.0);
    assert_eq!(points[valid].scene.maneuver.steer_deg.value_at(1.0), 5.0);
    // Without skip_invalid the first invalid pair is refused, naming it.
    let text = std::fs::read_to_string(example("design_map.sweep.ron")).unwrap();
    let strict = tvdsim_engine::sweep::parse_plan(
        &text.replace("skip_invalid: true", "skip_invalid: false"),
        &example("design_map.sweep.ron"),
    )
    .unwrap();
    let e = strict.points().unwrap_err().to_string();
    assert!(
        e.contains("point 10 (driveline.i_sl = 1.3, driveline.i_ss = 1.2) is not a valid scene"),
        "{e}"
    );
}

#[test]
fn an_unreadable_plan_names_its_file() {
    let e = load_plan(Path::new("no/such/plan.sweep.ron")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("no/such/plan.sweep.ron:0:0: field <file>: cannot read the plan file: "),
        "{e}"
    );
}

#[test]
fn set_parameters_makes_the_scene_of_the_plan_point_with_those_values() {
    use tvdsim_engine::sweep::{parse_plan, set_parameters};
    let base = repo("scenes/paper/rav_b1_no_steer.ron");
    let text = format!(
        r#"Sweep(base: "{}", parameters: [(path: "driveline.kind", values: ["SPC-TVD"]), (path: "vehicle.cg_to_front_axle_m", values: [1.2]), (path: "maneuver.actuator1_n.points.0.1", values: [6000])])"#,
        base.display()
    );
    let plan = parse_plan(&text, &repo("it.sweep.ron")).unwrap_or_else(|e| panic!("{e}"));
    let points = plan.points().unwrap();
    assert_eq!(points.len(), 1);
    // The values in another order: the kind still goes first.
    let mut values = points[0].values.clone();
    values.reverse();
    let scene = set_parameters(plan.base(), &values).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene, points[0].scene);
    assert_eq!(
        values[0],
        (
            "maneuver.actuator1_n.points.0.1".to_string(),
            ParameterValue::Number(6000.0)
        )
    );
}
