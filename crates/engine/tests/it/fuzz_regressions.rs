//! What the fuzz harnesses (`tests/fuzz.rs`) found, each kept as a test named after it, and the
//! limits for values that read but are absurd.

use crate::common::repo;
use std::path::Path;

use tvdsim_engine::replay::Replay;
use tvdsim_engine::scene::{Scene, parse_scene, validate_scene};
use tvdsim_engine::sweep::parse_plan;
use tvdsim_engine::tire::{MfCoefficients, TirError};

fn shipped_replay() -> Replay {
    Replay::read(&repo("tests/replays/rav_step_steer.tvdr")).unwrap()
}

/// Found by `fuzz_replay_reader_structure_aware`: a header with `step_s: 1e32` and a valid
/// checksum was read, and would have run a scene no scene file could hold. Crafted here through
/// the replay writer's own API.
#[test]
fn a_replay_with_a_valid_checksum_and_a_hostile_scene_is_refused_like_the_scene_file() {
    let mut replay = shipped_replay();
    replay.segments[0].header.scene.step_s = 1e32;
    let bytes = replay.to_bytes();
    let e = Replay::from_bytes(&bytes, Path::new("crafted.tvdr")).unwrap_err();
    // The same words as the scene file's own error.
    let scene_error = validate_scene(&replay.segments[0].header.scene).unwrap_err();
    assert!(e.to_string().starts_with("crafted.tvdr: byte 16: "), "{e}");
    assert!(e.what.contains("segment 0"), "{e}");
    assert!(e.what.contains(&scene_error.to_string()), "{e}");
    assert!(e.what.contains("field step_s"), "{e}");

    // Every hostile scene a scene file refuses, the replay refuses too: a few kinds.
    type Edit = (&'static str, fn(&mut Scene));
    let edits: [Edit; 4] = [
        ("vehicle.mass_kg", |s| s.vehicle.mass_kg = -1.0),
        ("maneuver.launch_s", |s| s.maneuver.launch_s = 3.0e7),
        ("maneuver.steer_deg.points", |s| {
            s.maneuver.steer_deg.points = vec![(2.0, 1.0), (1.0, 1.0)]
        }),
        ("vehicle.cg_to_front_axle_m", |s| {
            s.vehicle.cg_to_front_axle_m = s.vehicle.wheelbase_m + 0.1
        }),
    ];
    for (field, edit) in edits {
        let mut r = shipped_replay();
        edit(&mut r.segments[0].header.scene);
        let e = Replay::from_bytes(&r.to_bytes(), Path::new("crafted.tvdr")).unwrap_err();
        assert!(e.what.contains(&format!("field {field}")), "{field}: {e}");
    }
}

/// A crafted header with a sample interval of 0 ticks (re-simulation samples every
/// `sample_every_ticks` ticks: 0 is no interval at all).
#[test]
fn a_replay_whose_sample_interval_is_zero_ticks_is_refused() {
    let mut replay = shipped_replay();
    replay.sample_every_ticks = 0;
    let e = Replay::from_bytes(&replay.to_bytes(), Path::new("zero.tvdr")).unwrap_err();
    assert!(e.what.contains("sample_every_ticks is 0"), "{e}");
}

/// Every count in a replay is checked against the bytes left before anything is allocated: a
/// sample count of 2^40 with a valid checksum is refused naming its byte, and holds no memory.
#[test]
fn a_replay_whose_sample_count_exceeds_the_file_is_refused_before_allocating() {
    let replay = shipped_replay();
    let mut bytes = replay.to_bytes();
    let header_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let commands_at = 16 + header_len;
    let n_commands = replay.segments[0].commands.len();
    let samples_at = commands_at + 8 + n_commands * (8 + 4 * 8 + 1 + 8);
    bytes[samples_at..samples_at + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    let body_end = bytes.len() - 12;
    let crc = crc32fast::hash(&bytes[..body_end]);
    bytes[body_end..body_end + 4].copy_from_slice(&crc.to_le_bytes());
    let e = Replay::from_bytes(&bytes, Path::new("big.tvdr")).unwrap_err();
    assert_eq!(e.offset, samples_at, "{e}");
    assert!(
        e.what
            .contains("sample count 1099511627776 is larger than the file can hold"),
        "{e}"
    );
}

const PLAN_HEAD: &str = "Sweep(base: \"../../scenes/paper/rav_b1_no_steer.ron\", parameters: [";

/// Found by `fuzz_sweep_plan_reader_structure_aware`: a Grid parameter's count of 10^19 made
/// the reader ask for 10^19 values at once (a `capacity overflow` panic) before the plan's size
/// was checked.
#[test]
fn a_plan_count_of_ten_to_the_nineteen_is_refused_before_its_values_are_made() {
    for combine in ["Grid", "Zip", "OneAtATime"] {
        let text = format!(
            "{PLAN_HEAD}(path: \"driveline.i_sl\", linear: (1.2, 1.8, 10000000000000000000)), \
             (path: \"driveline.i_ss\", linear: (1.6, 2.4, 3))], combine: {combine})"
        );
        let e = parse_plan(&text, &repo("examples/sweeps/huge.sweep.ron")).unwrap_err();
        assert_eq!(e.field, "driveline.i_sl", "{combine}: {e}");
        assert!(e.allowed.contains("at most 1000000"), "{combine}: {e}");
    }
}

/// Found by `fuzz_sweep_plan_reader_structure_aware`: `path: ""` gave an error whose field was
/// the empty string.
#[test]
fn a_plan_parameter_with_an_empty_path_names_the_plans_own_field() {
    let text = format!("{PLAN_HEAD}(path: \"\", values: [1.0])])");
    let e = parse_plan(&text, &repo("examples/sweeps/empty.sweep.ron")).unwrap_err();
    assert_eq!(e.field, "parameters.path", "{e}");
    assert!(e.message.contains("the path is empty"), "{e}");
}

/// Found by `fuzz_sweep_plan_reader_structure_aware`: a plan of a few MB (a long path duplicated)
/// made the lexer hold 190 MB (about 40 bytes per character). Text inputs are capped at 1 MiB.
#[test]
fn a_scene_or_plan_text_over_a_mebibyte_is_refused_before_it_is_lexed() {
    let long = format!("({})", " ".repeat(tvdsim_engine::files::MAX_TEXT_BYTES));
    let e = parse_scene(&long, Path::new("long.ron")).unwrap_err();
    assert_eq!(e.field, "<file>", "{e}");
    assert!(e.allowed.contains("at most 1048576 bytes"), "{e}");
    let e = parse_plan(&long, Path::new("long.sweep.ron")).unwrap_err();
    assert!(e.allowed.contains("at most 1048576 bytes"), "{e}");
    let e = MfCoefficients::from_tir_str(&long, "long.tir").unwrap_err();
    assert!(e.to_string().contains("at most 1048576 bytes"), "{e}");
}

/// Found by `fuzz_tir_reader_structure_aware`: `PKX3 = 4294967296` read, each value finite, but
/// `exp(PKX3 dfz)` overflows and the longitudinal force is NaN at a locked wheel: the car would
/// have gone NaN at the first braking tick.
#[test]
fn a_tir_whose_pkx3_overflows_the_magic_formula_is_refused_naming_the_key() {
    let path = repo("tests/fixtures/tir/Sedan_Pac02Tire.tir");
    let text = std::fs::read_to_string(&path).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("PKX3"))
        .expect("the fixture has PKX3")
        + 1;
    let hostile: String = text
        .lines()
        .map(|l| {
            if l.starts_with("PKX3") {
                "PKX3 = 4294967296".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let e = MfCoefficients::from_tir_str(&hostile, "hostile.tir").unwrap_err();
    match &e {
        TirError::NonFiniteModel {
            key,
            line: at,
            at: where_,
            ..
        } => {
            assert_eq!(key, "PKX3", "{e}");
            assert_eq!(*at, line, "{e}");
            assert!(where_.contains("Fz = "), "{e}");
        }
        other => panic!("expected NonFiniteModel, got {other}"),
    }
    assert!(
        e.to_string()
            .starts_with(&format!("hostile.tir:{line}: key PKX3: ")),
        "{e}"
    );
    // The shipped files stay readable.
    for f in [
        "Sedan_Pac02Tire.tir",
        "HMMWV_Pac02Tire.tir",
        "mf_185_80R14.tir",
    ] {
        let p = repo("tests/fixtures/tir").join(f);
        let r = MfCoefficients::from_tir_file(&p);
        assert!(
            !matches!(r, Err(TirError::NonFiniteModel { .. })),
            "{f}: {:?}",
            r.err()
        );
    }
}

fn scene_with(edit: &str) -> Result<Scene, tvdsim_engine::scene::SceneError> {
    parse_scene(&format!("({edit})"), Path::new("absurd.ron"))
}

/// A launch of a year was accepted (only `launch_s >= 0` was checked): 6 billion ticks.
#[test]
fn a_scene_whose_launch_takes_a_year_is_refused_with_the_allowed_range() {
    let e = scene_with("maneuver: (launch_s: 31557600.0)").unwrap_err();
    assert_eq!(e.field, "maneuver.launch_s", "{e}");
    assert!(e.allowed.contains("launch_s <= 600 s"), "{e}");
    assert!(scene_with("maneuver: (launch_s: 600.0)").is_ok());
}

/// Each limit on a value that reads but is absurd, at and just past its edge, with the allowed
/// range in the message.
#[test]
fn absurd_scene_values_are_refused_naming_the_field_and_the_allowed_range() {
    let cases: &[(&str, &str, &str)] = &[
        ("duration_s: 31557600.0", "duration_s", "3600 s"),
        ("duration_s: 0.0", "duration_s", "0 < duration_s"),
        ("step_s: 0.00001", "step_s", "0.0001 <= step_s"),
        ("step_s: 1.0", "step_s", "step_s <= 0.01"),
        ("vehicle: (mass_kg: 0.0)", "vehicle.mass_kg", "> 0"),
        ("vehicle: (mass_kg: 1e9)", "vehicle.mass_kg", "kg"),
        ("vehicle: (wheelbase_m: -2.6)", "vehicle.wheelbase_m", "> 0"),
        ("vehicle: (wheelbase_m: 1000.0)", "vehicle.wheelbase_m", "m"),
        ("vehicle: (track_m: 0.0)", "vehicle.track_m", "> 0"),
        ("vehicle: (track_m: 50.0)", "vehicle.track_m", "m"),
        (
            "vehicle: (wheel_radius_m: 0.0)",
            "vehicle.wheel_radius_m",
            "> 0",
        ),
        (
            "vehicle: (wheel_radius_m: 30.0)",
            "vehicle.wheel_radius_m",
            "m",
        ),
        (
            "vehicle: (yaw_inertia_kgm2: 0.0)",
            "vehicle.yaw_inertia_kgm2",
            "> 0",
        ),
        (
            "vehicle: (yaw_inertia_kgm2: 1e12)",
            "vehicle.yaw_inertia_kgm2",
            "gyration",
        ),
        (
            "vehicle: (wheel_inertia_kgm2: 1e6)",
            "vehicle.wheel_inertia_kgm2",
            "kg m^2",
        ),
        (
            "vehicle: (cg_to_front_axle_m: 3.0)",
            "vehicle.cg_to_front_axle_m",
            "wheelbase_m",
        ),
        (
            "maneuver: (steer_deg: (points: [(2.0, 1.0), (1.0, 1.0)]))",
            "maneuver.steer_deg.points",
            "non-decreasing times",
        ),
        (
            "maneuver: (actuator1_n: (points: [(1.0, 100.0), (0.5, 100.0)]))",
            "maneuver.actuator1_n.points",
            "non-decreasing times",
        ),
        (
            "maneuver: (steer_deg: (points: [(NaN, 1.0)]))",
            "maneuver.steer_deg.points",
            "finite",
        ),
    ];
    for (edit, field, allowed) in cases {
        let e = scene_with(edit).unwrap_err();
        assert_eq!(e.field, *field, "{edit}: {e}");
        assert!(
            e.to_string().contains(allowed),
            "{edit}: {e} should say {allowed}"
        );
        assert!(e.to_string().starts_with("absurd.ron:1:"), "{edit}: {e}");
    }
}
