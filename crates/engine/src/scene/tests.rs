//! The scene reader's tests: loading, positions of every kind of error, the allowed values, and
//! fuzzing that nothing panics (the driveline's own tests: `driveline_tests.rs`).

use std::path::Path;

use super::hints::outcomes;
use super::load::{FILE_FIELD, SceneError, load_scene, parse_scene, ron_options};
use super::positions::Lexed;
use super::schema::Scene;
use super::validate::FieldError;
use crate::driveline::{DrivelineKind, DrivelineSpec};
use crate::scene::schema::{Interpolation, Outcome};
use proptest::prelude::*;

const FULL: &str = r#"// A full scene: every section written out.
Scene(
name: "full",
description: "every field",
vehicle: (
    mass_kg: 1250.0,
    wheelbase_m: 2.6,
    track_m: 1.8,
    wheel_radius_m: 0.31,
    wheel_inertia_kgm2: 0.3381,
    powertrain_inertia_kgm2: 1.0,
    final_drive_ratio: 3.9,
    rolling_resistance: 0.01,
    drag_coefficient: 0.3,
    air_density_kgpm3: 1.204,
    frontal_area_m2: 1.5,
    cg_to_front_axle_m: 1.2,
    cg_height_m: 0.55,
    roll_inertia_kgm2: 450.0,
    pitch_inertia_kgm2: 1700.0,
    yaw_inertia_kgm2: 1900.0,
    suspension: (
        spring_npm: 30000.0,
        damper_nspm: 3000.0,
        free_length_m: 0.45,
        travel_m: 0.25,
    ),
    speed_gain_nm_per_mps: 300.0,
    max_drive_torque_nm: 350.0,
),
driveline: (
    kind: SPC-TVD,
    input_inertia_kgm2: 0.18,
    ratio_fast: 1.15,
    actuator: (mu_kinetic: 0.1, mu_static: 0.12, effective_radius_m: 0.08, friction_faces: 4),
),
tire: (file: "tires/car.tir"),
maneuver: (
    launch_s: 6.0,
    target_speed_kmh: (initial: 60.0),
    steer_deg: (initial: 0.0, points: [(1.0, 5.0), (3.0, 5.0)], interpolation: Linear),
    actuator1_n: (initial: 0.0, points: [(1.0, 7200.0), (2.0, 0.0)]),
    actuator2_n: (initial: 0.0),
),
duration_s: 10.0,
step_s: 0.001,
stop_after_turn_deg: 360.0,
output: (y_at_s: [5.0, 10.0], sample_every_s: 0.01, steady_from_s: 5.0),
expect: (
    y_at: [(5.0, 1.9, 2.1)],
    radius_m: (30.0, 40.0),
    outcome: circle,
    max_lateral_accel_mps2: 9.0,
    final_speed_kmh: (58.0, 62.0),
),
)
"#;

pub(super) fn parse(text: &str) -> Result<Scene, SceneError> {
    parse_scene(text, Path::new("scenes/x.ron"))
}

pub(super) fn err(text: &str) -> SceneError {
    match parse(text) {
        Ok(s) => panic!("expected an error, got {s:?}"),
        Err(e) => e,
    }
}

#[track_caller]
pub(super) fn assert_at(e: &SceneError, line: usize, column: usize, field: &str) {
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (line, column, field),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with(&format!("scenes/x.ron:{line}:{column}: field {field}: "))
    );
}

#[test]
fn full_scene_loads_and_round_trips() {
    let s = parse(FULL).unwrap();
    assert_eq!(s.name, "full");
    assert_eq!(s.vehicle.mass_kg, 1250.0);
    assert_eq!(s.driveline.kind(), DrivelineKind::SpcTvd);
    let DrivelineSpec::SpcTvd(spc) = &s.driveline else {
        panic!("{:?}", s.driveline)
    };
    assert_eq!(spc.actuator.friction_faces, 4);
    assert_eq!(s.tire.file.as_deref(), Some("tires/car.tir"));
    assert_eq!(s.maneuver.steer_deg.points, vec![(1.0, 5.0), (3.0, 5.0)]);
    assert_eq!(s.maneuver.steer_deg.interpolation, Interpolation::Linear);
    assert_eq!(s.stop_after_turn_deg, Some(360.0));
    assert_eq!(s.output.steady_from_s, Some(5.0));
    assert_eq!(s.expect.radius_m, Some((30.0, 40.0)));
    assert_eq!(s.expect.outcome, Some(Outcome::Circle));
    assert_eq!(s.expect.final_speed_kmh, Some((58.0, 62.0)));

    // Written back by RON (with and without the implicit-Some extension) and read again.
    let pretty = ron::ser::PrettyConfig::default();
    let text = ron_options().to_string_pretty(&s, pretty.clone()).unwrap();
    assert_eq!(parse(&text).unwrap(), s, "{text}");
    let text = ron::ser::to_string_pretty(&s, pretty).unwrap();
    assert!(text.contains("r#SPC-TVD"), "{text}");
    assert!(text.contains("Some("), "{text}");
    assert_eq!(parse(&text).unwrap(), s, "{text}");
}

#[test]
fn minimal_scenes_load_with_defaults() {
    for text in ["()", "Scene()", "  Scene ( )  \n", "// nothing\n()\n"] {
        let s = parse(text).unwrap();
        assert_eq!(
            s,
            Scene {
                name: "x".into(),
                ..Scene::default()
            },
            "{text}"
        );
    }
    let s = parse_scene("(name: \"given\")", Path::new("a/b.ron")).unwrap();
    assert_eq!(s.name, "given");
    let s = parse_scene("(\u{feff})", Path::new("a/b.ron"));
    assert!(s.is_err());
    let s = parse_scene("\u{feff}()", Path::new("a/b.ron")).unwrap();
    assert_eq!(s.name, "b");
}

#[test]
fn option_fields_take_bare_values_some_and_none() {
    let a = parse("(stop_after_turn_deg: 90, expect: (radius_m: (30.0, 40.0), outcome: spin))")
        .unwrap();
    let b = parse(
        "(stop_after_turn_deg: Some(90.0), expect: (radius_m: Some((30.0, 40.0)), outcome: Some(spin)))",
    )
    .unwrap();
    assert_eq!(a, b);
    assert_eq!(a.expect.outcome, Some(Outcome::Spin));
    let c = parse("(stop_after_turn_deg: None, expect: (radius_m: None))").unwrap();
    assert_eq!(c.stop_after_turn_deg, None);
    assert_eq!(c.expect.radius_m, None);
}

#[test]
fn unreadable_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("missing.ron");
    let e = load_scene(&path).unwrap_err();
    assert_eq!((e.line, e.column, e.field.as_str()), (0, 0, FILE_FIELD));
    assert!(e.message.starts_with("cannot read the scene file: "), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("{}:0:0: field <file>: ", path.display()))
    );
    assert!(!e.to_string().contains("allowed"), "{e}");

    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, b"(name: \"\xff\")").unwrap();
    let e = load_scene(&bad).unwrap_err();
    assert_eq!((e.line, e.column), (0, 0));

    let good = dir.path().join("circle_60.ron");
    std::fs::write(&good, "(duration_s: 8.0)").unwrap();
    let s = load_scene(&good).unwrap();
    assert_eq!((s.name.as_str(), s.duration_s), ("circle_60", 8.0));
}

#[test]
fn syntax_errors() {
    let e = err("(\n  duration_s: 5.0\n  step_s: 0.01,\n)");
    assert_at(&e, 3, 3, "duration_s");
    assert_eq!(e.message, "Expected comma");
    assert!(e.allowed.contains("`,`"), "{e}");

    let e = err("(\n  vehicle: (mass_kg: 1200.0,\n");
    assert_at(&e, 2, 29, "vehicle");
    assert_eq!(e.message, "Unexpected end of RON");
    assert!(e.allowed.contains("missing `)`"), "{e}");

    // A broken field name after a comma is not blamed on the field before it.
    let e = err("(\n  vehicle: (\n    mass_kg: 1.0,\n    \"x\": 2.0,\n  ),\n)");
    assert_at(&e, 4, 5, "vehicle");
    assert_eq!(e.message, "Expected identifier");

    let e = err("");
    assert_at(&e, 1, 1, FILE_FIELD);
    assert!(e.allowed.contains("Scene("), "{e}");

    let e = err("(duration_s: 1.0) junk");
    assert_at(&e, 1, 19, FILE_FIELD);
    assert_eq!(e.message, "Non-whitespace trailing characters");

    let e = err("(\n  maneuver: (\n    steer_deg: (points: [(1.0 2.0)]),\n  ),\n)");
    assert_at(&e, 3, 31, "maneuver.steer_deg.points");
}

#[test]
fn unknown_field_lists_the_allowed_ones() {
    let e = err("(\n  vehicle: (\n    mass_kg: 1200.0,\n    masss: 3,\n  ),\n)");
    assert_at(&e, 4, 5, "vehicle.masss");
    assert_eq!(e.message, "unknown field `masss`");
    assert!(
        e.allowed.starts_with("mass_kg, wheelbase_m, track_m"),
        "{e}"
    );
    assert!(e.allowed.contains("suspension"), "{e}");
    assert!(
        e.to_string()
            .ends_with("max_drive_torque_nm, steering_ratio)"),
        "{e}"
    );

    let e = err("(\n  duration: 5.0,\n)");
    assert_at(&e, 2, 3, "duration");
    assert!(e.allowed.contains("duration_s"), "{e}");

    let e = err("(maneuver: (steer_deg: (points: [], interp: Linear)))");
    assert_at(&e, 1, 37, "maneuver.steer_deg.interp");
    assert_eq!(e.allowed, "initial, points, interpolation");
}

#[test]
fn wrong_types() {
    let e = err("(\n  duration_s: \"abc\",\n)");
    assert_at(&e, 2, 15, "duration_s");
    assert_eq!(e.message, "Expected float");
    assert_eq!(e.allowed, "a number, e.g. 5.0");

    let e = err("(\n  expect: (\n    y_at: [(5.0, 2.0)],\n  ),\n)");
    assert_at(&e, 3, 21, "expect.y_at");
    assert!(e.message.contains("a tuple of size 3"), "{e}");
    assert!(e.allowed.contains("(t_s, min_m, max_m)"), "{e}");

    let e = err("(expect: (radius_m: 35.0))");
    assert_at(&e, 1, 21, "expect.radius_m");
    assert!(e.allowed.contains("(min, max)"), "{e}");

    let e = err("(vehicle: 5)");
    assert_at(&e, 1, 11, "vehicle");

    let e = err("(maneuver: (steer_deg: 5.0))");
    assert_at(&e, 1, 24, "maneuver.steer_deg");
    assert!(e.allowed.starts_with("a schedule"), "{e}");

    let e = err("(driveline: (config: 300))");
    assert_at(&e, 1, 22, "driveline.config");
    assert!(e.allowed.contains("1..=12"), "{e}");

    let e = err("Scenario(name: \"a\")");
    assert_at(&e, 1, 1, FILE_FIELD);
    assert_eq!(e.allowed, "Scene( ... ) or just ( ... )");
    let e = err("(vehicle: Vehicle(mass_kg: 1.0))");
    assert_at(&e, 1, 11, "vehicle");
    assert!(e.allowed.starts_with("VehicleParams("), "{e}");

    let e = err("(name: 5)");
    assert_at(&e, 1, 8, "name");
    assert_eq!(e.allowed, "a string in double quotes");

    // A ratio left out takes the paper's value, and the pair is still validated together.
    let s = parse("(driveline: (ratios: (i_sl: 1.8)))").unwrap();
    let DrivelineSpec::RavTvd(rav) = &s.driveline else {
        panic!("{:?}", s.driveline)
    };
    assert_eq!(rav.ratios.i_ss, 2.0);
    let e = err("(driveline: (ratios: (i_sl: 2.5)))");
    assert_eq!(e.field, "driveline.ratios.i_ss");

    let e = err("(duration_s: 1.0,\n  duration_s: 2.0)");
    assert_at(&e, 2, 3, "duration_s");
    assert!(e.message.contains("twice"), "{e}");
}

#[test]
fn unknown_outcome() {
    let e = err("(\n  expect: (\n    outcome: square,\n  ),\n)");
    assert_at(&e, 3, 14, "expect.outcome");
    assert_eq!(e.message, "unknown outcome `square`");
    assert_eq!(e.allowed, outcomes());
    let e = err("(expect: (outcome: Some(Circle)))");
    assert_at(&e, 1, 25, "expect.outcome");
    assert_eq!(e.allowed, outcomes());
}

#[test]
fn non_finite_numbers_are_rejected() {
    let e = err("(\n  vehicle: (\n    mass_kg: inf,\n  ),\n)");
    assert_at(&e, 3, 5, "vehicle.mass_kg");
    assert_eq!(e.message, "inf is not a finite number");
    assert_eq!(e.allowed, "a finite number");

    let e = err("(\n  duration_s: NaN,\n)");
    assert_at(&e, 2, 3, "duration_s");
    assert!(e.message.contains("NaN"), "{e}");

    let e = err("(\n  maneuver: (\n    steer_deg: (points: [(1.0, 2.0), (-inf, 1.0)]),\n  ),\n)");
    assert_at(&e, 3, 17, "maneuver.steer_deg.points");
    assert_eq!(e.message, "element [1].0 = -inf is not a finite number");

    let e = err("(expect: (radius_m: (1.0, inf)))");
    assert_at(&e, 1, 11, "expect.radius_m");
    let e = err("(driveline: (actuator: (mu_static: NaN)))");
    assert_at(&e, 1, 25, "driveline.actuator.mu_static");
    let e = err("(stop_after_turn_deg: inf)");
    assert_at(&e, 1, 2, "stop_after_turn_deg");
    let e = err("(output: (y_at_s: [1.0, NaN]))");
    assert_at(&e, 1, 11, "output.y_at_s");
    assert!(e.message.starts_with("element [1] = NaN"), "{e}");
}

#[test]
fn semantic_ranges() {
    let cases: &[(&str, usize, usize, &str)] = &[
        ("(step_s: 0.05)", 1, 2, "step_s"),
        ("(step_s: 0.00001)", 1, 2, "step_s"),
        ("(duration_s: 0)", 1, 2, "duration_s"),
        ("(duration_s: 3601)", 1, 2, "duration_s"),
        ("(vehicle: (mass_kg: 0))", 1, 12, "vehicle.mass_kg"),
        (
            "(vehicle: (drag_coefficient: -0.1))",
            1,
            12,
            "vehicle.drag_coefficient",
        ),
        (
            "(vehicle: (suspension: (travel_m: -1)))",
            1,
            25,
            "vehicle.suspension.travel_m",
        ),
        (
            "(vehicle: (suspension: (travel_m: 0.6)))",
            1,
            25,
            "vehicle.suspension.travel_m",
        ),
        (
            "(vehicle: (front: (roll_camber: 3)))",
            1,
            20,
            "vehicle.front.roll_camber",
        ),
        (
            "(vehicle: (rear: (anti_roll_bar_npm: -1)))",
            1,
            19,
            "vehicle.rear.anti_roll_bar_npm",
        ),
        (
            "(vehicle: (rear: (roll_centre_height_m: 0.9)))",
            1,
            19,
            "vehicle.rear.roll_centre_height_m",
        ),
        (
            "(vehicle: (front: (unsprung_mass_kg: 200)))",
            1,
            20,
            "vehicle.front.unsprung_mass_kg",
        ),
        (
            "(vehicle: (cg_to_front_axle_m: 2.6))",
            1,
            12,
            "vehicle.cg_to_front_axle_m",
        ),
        ("(maneuver: (launch_s: -1))", 1, 13, "maneuver.launch_s"),
        (
            "(maneuver: (target_speed_kmh: (initial: 251)))",
            1,
            32,
            "maneuver.target_speed_kmh.initial",
        ),
        (
            "(maneuver: (steer_deg: (points: [(1, 46)])))",
            1,
            25,
            "maneuver.steer_deg.points",
        ),
        (
            "(maneuver: (steer_deg: (points: [(2, 1), (1, 1)])))",
            1,
            25,
            "maneuver.steer_deg.points",
        ),
        (
            "(maneuver: (actuator2_n: (points: [(2, 50001)])))",
            1,
            27,
            "maneuver.actuator2_n.points",
        ),
        (
            "(maneuver: (actuator1_n: (initial: -1)))",
            1,
            27,
            "maneuver.actuator1_n.initial",
        ),
        (
            "(output: (sample_every_s: 0.0005))",
            1,
            11,
            "output.sample_every_s",
        ),
        ("(output: (y_at_s: [-1]))", 1, 11, "output.y_at_s"),
        ("(stop_after_turn_deg: 0)", 1, 2, "stop_after_turn_deg"),
        ("(expect: (y_at: [(5, 2.1, 1.9)]))", 1, 11, "expect.y_at"),
        ("(expect: (radius_m: (40, 30)))", 1, 11, "expect.radius_m"),
        (
            "(expect: (final_speed_kmh: (62, 58)))",
            1,
            11,
            "expect.final_speed_kmh",
        ),
        (
            "(expect: (metrics: [(\"yaw_ratio_1_00s\", 0.35, 0)]))",
            1,
            11,
            "expect.metrics",
        ),
        (
            "(expect: (metrics: [(\"\", 0, 1)]))",
            1,
            11,
            "expect.metrics",
        ),
        (
            "(driveline: (kind: SPC-TVD, ratio_fast: 0.9))",
            1,
            29,
            "driveline.ratio_fast",
        ),
    ];
    for &(text, line, col, field) in cases {
        let e = err(text);
        assert_at(&e, line, col, field);
        assert!(!e.allowed.is_empty(), "{e}");
        assert!(!e.message.contains("(default)"), "{e}");
    }
    // The same name in another block is not taken for the offending field.
    let e = err("(maneuver: (target_speed_kmh: (initial: 5), steer_deg: (initial: 50)))");
    assert_at(&e, 1, 57, "maneuver.steer_deg.initial");
    assert!(e.allowed.contains("[-45, 45]"), "{e}");
}

#[test]
fn defaults_that_break_a_range_point_at_the_parent() {
    // cg_to_front_axle_m keeps its default 1.2 m, beyond the shortened wheelbase.
    let e = err("(\n  vehicle: (\n    wheelbase_m: 1.0,\n  ),\n)");
    assert_at(&e, 2, 3, "vehicle.cg_to_front_axle_m");
    assert!(e.message.ends_with("(default)"), "{e}");
    assert!(e.allowed.contains("wheelbase_m = 1"), "{e}");
    // mu_static keeps its default 0.11, below the raised mu_kinetic: points at `actuator`.
    let e = err("(driveline: (\n  actuator: (mu_kinetic: 0.2),\n))");
    assert_at(&e, 2, 3, "driveline.actuator.mu_static");
    assert!(e.message.ends_with("(default)"), "{e}");
    assert!(e.allowed.contains("mu_kinetic"), "{e}");
    // No written ancestor at all: 1:1.
    let lexed = Lexed::new("Scene(\n  name: \"a\",\n)");
    let e = lexed.field_error(
        FieldError::new("output.sample_every_s", "0.001 is out of range", "x"),
        Path::new("scenes/x.ron"),
    );
    assert_at(&e, 1, 1, "output.sample_every_s");
    assert_eq!(e.message, "0.001 is out of range (default)");
}

#[test]
fn display_format() {
    let e = SceneError {
        path: "scenes/x.ron".into(),
        line: 12,
        column: 5,
        field: "maneuver.steer_deg.points".into(),
        message: "bad".into(),
        allowed: "good".into(),
    };
    assert_eq!(
        e.to_string(),
        "scenes/x.ron:12:5: field maneuver.steer_deg.points: bad (allowed: good)"
    );
    let e = SceneError {
        allowed: String::new(),
        ..e
    };
    assert_eq!(
        e.to_string(),
        "scenes/x.ron:12:5: field maneuver.steer_deg.points: bad"
    );
}

#[test]
fn lexer_handles_strings_comments_and_raw_strings() {
    let text = "(\n  /* a /* nested */ comment with kind: x */ name: r#\"a \"(quoted\" ]\"#,\n  description: \"esc \\\" ( [\", // x: (\n  duration_s: 0,\n)";
    let e = err(text);
    assert_at(&e, 4, 3, "duration_s");
}

fn mutate(base: &str, ops: &[(usize, u8, bool)]) -> String {
    let mut bytes = base.as_bytes().to_vec();
    for &(at, b, insert) in ops {
        if bytes.is_empty() {
            break;
        }
        let at = at % bytes.len();
        if insert {
            bytes.insert(at, b);
        } else {
            bytes.remove(at);
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse(&text);
    }

    #[test]
    fn ron_like_text_never_panics(text in "[()\\[\\]{}:,\"'#/*r a-z_0-9.\\-\\n]{0,120}") {
        let _ = parse(&text);
    }

    #[test]
    fn mutated_scene_never_panics(
        ops in proptest::collection::vec((0usize..4000, proptest::sample::select(
            b"()[]{}:,\"'#/*r \n-0.9eSPC-TVDinfNaN".to_vec()), any::<bool>()), 1..12)
    ) {
        let text = mutate(FULL, &ops);
        match parse(&text) {
            Ok(_) => {}
            Err(e) => {
                prop_assert!(!e.field.is_empty());
                prop_assert!(e.line >= 1);
                prop_assert!(e.column >= 1);
            }
        }
    }
}

/// A Chrono fixture file by absolute path (the scene reader resolves only relative ones).
fn fixture(name: &str) -> String {
    format!(
        "{}/../../tests/fixtures/tir/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn tire_scaling_factors_multiply_the_sets_own_values() {
    use crate::tire::MfCoefficients;
    let file = fixture("Sedan_Pac02Tire.tir");
    let own = MfCoefficients::from_tir_file(&file).unwrap();
    // No factor: the file as it is (its LFZO 0.81 included).
    let plain = parse(&format!("(tire: (file: {file:?}))")).unwrap();
    assert_eq!(plain.tire.coefficients().unwrap(), own);
    let s = parse(&format!(
        "(tire: (file: {file:?}, scaling: (lky: 1.2, lmuy: 0.9, lfzo: 2.0, lvyka: 0.0)))"
    ))
    .unwrap();
    let c = s.tire.coefficients().unwrap();
    assert_eq!(c.lky, own.lky * 1.2);
    assert_eq!(c.lmuy, own.lmuy * 0.9);
    assert_eq!(c.lfzo, 0.81 * 2.0);
    assert_eq!(c.lvyka, 0.0);
    let untouched = MfCoefficients {
        lky: own.lky,
        lmuy: own.lmuy,
        lfzo: own.lfzo,
        lvyka: own.lvyka,
        ..c.clone()
    };
    assert_eq!(untouched, own);
    // The built-in set keeps its own LKY and the factor multiplies it.
    let builtin = parse("()").unwrap().tire.coefficients().unwrap();
    assert_eq!(builtin, super::builtin_tire());
    assert_eq!(builtin.lky, super::BUILTIN_LKY);
    let c = parse("(tire: (scaling: (lky: 0.5)))")
        .unwrap()
        .tire
        .coefficients();
    assert_eq!(c.unwrap().lky, super::BUILTIN_LKY * 0.5);
    // Every factor the coefficient set holds is a scene field, by its .tir key.
    let mut fields: Vec<String> = super::TireScaling::default()
        .entries()
        .iter()
        .map(|(field, key, _, _)| {
            assert_eq!(field.to_ascii_uppercase(), *key);
            key.to_string()
        })
        .collect();
    let json = serde_json::to_value(MfCoefficients::default()).unwrap();
    fields.sort();
    let in_set: Vec<String> = json
        .as_object()
        .unwrap()
        .keys()
        .filter(|k| k.starts_with('l') && !k.contains('_'))
        .map(|k| k.to_ascii_uppercase())
        .collect();
    assert_eq!(fields, in_set);
}

/// Old scenes and replays hold `cornering_stiffness_scale`: it multiplies the file's LKY, or the
/// table's for the built-in tire, exactly as before.
#[test]
fn the_old_cornering_stiffness_scale_keeps_its_meaning() {
    use crate::tire::MfCoefficients;
    // The old default, 1.8, was the old built-in calibration: LKY 1.8 on the table, not on
    // today's built-in set.
    let old = parse("(tire: (file: None, cornering_stiffness_scale: 1.8))").unwrap();
    assert_eq!(
        old.tire.coefficients().unwrap(),
        MfCoefficients {
            lky: 1.8,
            ..MfCoefficients::default()
        }
    );
    let c = parse("(tire: (cornering_stiffness_scale: 2.5))").unwrap();
    assert_eq!(c.tire.coefficients().unwrap().lky, 2.5);
    let file = fixture("mf_185_80R14.tir");
    let own = MfCoefficients::from_tir_file(&file).unwrap();
    let c = parse(&format!(
        "(tire: (file: {file:?}, cornering_stiffness_scale: 1.8, scaling: (lky: 0.5)))"
    ))
    .unwrap();
    assert_eq!(c.tire.coefficients().unwrap().lky, own.lky * 1.8 * 0.5);
    // It is written back only when it is there.
    let text = ron_options().to_string(&parse("()").unwrap().tire).unwrap();
    assert!(!text.contains("cornering_stiffness_scale"), "{text}");
    let text = ron_options().to_string(&old.tire).unwrap();
    assert!(text.contains("cornering_stiffness_scale:1.8"), "{text}");
}

#[test]
fn tire_scaling_factors_are_validated_by_name() {
    let e = err("(\n  tire: (scaling: (lky: 0.0)),\n)");
    assert_at(&e, 2, 20, "tire.scaling.lky");
    assert_eq!(e.message, "0 is out of range");
    assert!(
        e.allowed
            .starts_with("a factor > 0 multiplying the tire's own LKY"),
        "{e}"
    );
    let e = err("(tire: (scaling: (lhy: -1.0)))");
    assert_at(&e, 1, 19, "tire.scaling.lhy");
    assert!(e.allowed.contains(">= 0"), "{e}");
    let e = err("(tire: (scaling: (lmux: NaN)))");
    assert_at(&e, 1, 19, "tire.scaling.lmux");
    assert!(e.message.contains("not a finite number"), "{e}");
    let e = err("(tire: (cornering_stiffness_scale: -1.0))");
    assert_at(&e, 1, 9, "tire.cornering_stiffness_scale");
    // A misspelt factor lists the allowed ones.
    let e = err("(tire: (scaling: (lkyy: 1.0)))");
    assert_at(&e, 1, 19, "tire.scaling.lkyy");
    assert!(
        e.allowed.contains("lky") && e.allowed.contains("lvyka"),
        "{e}"
    );
    // 0 is allowed where it switches a term off.
    assert!(parse("(tire: (scaling: (lhy: 0.0, lvyka: 0.0)))").is_ok());
}

#[test]
fn a_tire_file_that_cannot_be_used_is_an_error_at_tire_file() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.ron");
    let cases = [
        ("missing.tir", "cannot read the file"),
        (".", "cannot read the file"),
        ("s.ron", "not an MF-Tyre property file"),
    ];
    for (tire, says) in cases {
        std::fs::write(&scene, format!("(\n  tire: (file: {tire:?}),\n)")).unwrap();
        let e = load_scene(&scene).unwrap_err();
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (2, 10, "tire.file"),
            "{e}"
        );
        assert!(e.message.contains(says), "{tire}: {e}");
        assert!(e.message.contains(tire.trim_start_matches('.')), "{e}");
    }
    let mf61 = std::fs::read_to_string(fixture("Sedan_Pac02Tire.tir"))
        .unwrap()
        .replace("[MODEL]", "[MODEL]\nFITTYP = 61");
    std::fs::write(dir.path().join("mf61.tir"), mf61).unwrap();
    std::fs::write(&scene, "(tire: (file: \"mf61.tir\"))").unwrap();
    let e = load_scene(&scene).unwrap_err();
    assert!(
        e.message.contains("mf61.tir:12: key FITTYP: MF-Tyre 6.1"),
        "{e}"
    );
    std::fs::copy(fixture("Sedan_Pac02Tire.tir"), dir.path().join("ok.tir")).unwrap();
    std::fs::write(&scene, "(tire: (file: \"ok.tir\"))").unwrap();
    assert!(load_scene(&scene).is_ok());
}

#[test]
fn a_tire_that_does_not_fit_the_car_is_warned_about_with_both_numbers() {
    use super::{TireFitWarning, builtin_tire, tire_fit_warnings};
    use crate::tire::MfCoefficients;
    use crate::vehicle::{VehicleParams, corners};
    let car = VehicleParams::default();
    let loads: Vec<f64> = corners(&car).iter().map(|c| c.static_load_n).collect();
    assert!(tire_fit_warnings(&builtin_tire(), &car).is_empty());

    let hmmwv = MfCoefficients::from_tir_file(fixture("HMMWV_Pac02Tire.tir")).unwrap();
    let w = tire_fit_warnings(&hmmwv, &car);
    assert_eq!(
        w[0],
        TireFitWarning::Radius {
            tire_m: 0.4699,
            car_m: 0.31
        }
    );
    let text = w[0].to_string();
    assert!(
        text.contains("0.4699 m") && text.contains("0.31 m"),
        "{text}"
    );
    // FZMIN 1750 N lies below this car's loads, but the nominal load FNOMIN * LFZO (35 kN *
    // 0.58) is 6 to 9 times them.
    assert_eq!(w.len(), 3, "{w:?}");
    let nominal_n = 35000.0 * hmmwv.lfzo;
    for (k, corner) in [(1, "fl/fr"), (2, "rl/rr")] {
        let load = loads[if k == 1 { 0 } else { 2 }];
        assert_eq!(
            w[k],
            TireFitWarning::FarFromNominalLoad {
                corners: corner.into(),
                load_n: load,
                nominal_n,
            }
        );
        let text = w[k].to_string();
        assert!(text.contains(&format!("{load:.0} N ({corner})")), "{text}");
        assert!(
            text.contains(&format!("FNOMIN*LFZO {nominal_n:.0} N")),
            "{text}"
        );
    }

    let sedan = MfCoefficients::from_tir_file(fixture("Sedan_Pac02Tire.tir")).unwrap();
    let w = tire_fit_warnings(&sedan, &car);
    assert_eq!(
        w,
        vec![TireFitWarning::Radius {
            tire_m: 0.344,
            car_m: 0.31
        }]
    );
    // The same tire on a car of its own radius and five times the mass: the front loads pass
    // FZMAX.
    let heavy = VehicleParams {
        mass_kg: 6000.0,
        wheel_radius_m: 0.344,
        ..car.clone()
    };
    let front = corners(&heavy)[0].static_load_n;
    let w = tire_fit_warnings(&sedan, &heavy);
    assert!(
        w.contains(&TireFitWarning::OutsideForceRange {
            corners: "fl/fr".into(),
            load_n: front,
            fzmin_n: Some(225.0),
            fzmax_n: Some(10125.0)
        }),
        "{w:?}"
    );
    let text = w[0].to_string();
    assert!(
        text.contains(&format!("{front:.0} N")) && text.contains("FZMAX 10125 N"),
        "{text}"
    );
}
