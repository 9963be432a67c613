//! Replays: recording, bit-for-bit re-simulation, the reference replays, and bad files.

use std::path::Path;
use std::process::Command;

use proptest::prelude::*;
use tvdsim::replay::Replay;
use tvdsim::replay::{first_divergence, record_scene, resimulate};
use tvdsim::scene::{Scene, Schedule};

fn small_scene() -> Scene {
    let mut s = Scene {
        name: "tiny".into(),
        duration_s: 0.6,
        ..Scene::default()
    };
    s.maneuver.launch_s = 0.2;
    s.maneuver.steer_deg = Schedule {
        initial: 0.0,
        points: vec![(0.1, 2.0)],
        ..Schedule::default()
    };
    s.maneuver.actuator1_n = Schedule {
        initial: 0.0,
        points: vec![(0.3, 7200.0)],
        ..Schedule::default()
    };
    s
}

fn small_replay_bytes() -> Vec<u8> {
    record_scene(&small_scene()).unwrap().1.to_bytes()
}

#[test]
fn a_recorded_run_re_simulates_bit_for_bit_and_round_trips_through_bytes() {
    let (result, replay) = record_scene(&small_scene()).unwrap();
    assert_eq!(replay.segments.len(), 1);
    let seg = &replay.segments[0];
    assert!(seg.commands.len() >= 3, "{:?}", seg.commands);
    assert!(!seg.samples.is_empty());
    let back = Replay::from_bytes(&replay.to_bytes(), Path::new("mem")).unwrap();
    assert!(
        back == replay,
        "the replay must survive its own bytes exactly"
    );
    let mut runs = resimulate(&back).unwrap();
    let (again, samples) = runs.remove(0);
    assert_eq!(first_divergence(&back, &[samples]), None);
    assert!(
        again.history == result.history,
        "re-simulated history differs"
    );
}

#[test]
fn a_changed_physics_is_caught_with_time_quantity_and_size() {
    let (_, mut replay) = record_scene(&small_scene()).unwrap();
    let samples: Vec<_> = resimulate(&replay)
        .unwrap()
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    // as if the recording had been made by a model whose fifth sample differed slightly in y
    replay.segments[0].samples[4].values[1] += 1e-9;
    let d = first_divergence(&replay, &samples).expect("a divergence");
    assert!(d.contains("y_m") && d.contains("t = "), "{d}");
}

#[test]
fn every_truncation_of_a_small_file_is_refused_and_never_read_as_whole() {
    let bytes = small_replay_bytes();
    for len in 0..bytes.len() {
        let e = Replay::from_bytes(&bytes[..len], Path::new("x.tvdr")).expect_err("truncated");
        assert!(e.to_string().starts_with("x.tvdr: byte "), "{e}");
    }
}

#[test]
fn every_single_byte_change_is_detected() {
    let bytes = small_replay_bytes();
    let mut rng = 0x2545_f491_4f6c_dd1d_u64;
    for i in 0..bytes.len() {
        // xorshift for a reproducible non-zero change at every position
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let mut b = bytes.clone();
        b[i] ^= (rng % 255 + 1) as u8;
        assert!(
            Replay::from_bytes(&b, Path::new("x.tvdr")).is_err(),
            "change at byte {i} not detected"
        );
    }
}

#[test]
fn foreign_and_newer_files_are_named_as_such() {
    let e = Replay::from_bytes(
        b"\x89PNG\r\n\x1a\n0000000000000000000000",
        Path::new("a.png"),
    )
    .unwrap_err();
    assert!(e.what.contains("not a tvdsim replay"), "{e}");
    let mut b = small_replay_bytes();
    b[8..12].copy_from_slice(&7u32.to_le_bytes());
    let e = Replay::from_bytes(&b, Path::new("n.tvdr")).unwrap_err();
    assert!(
        e.what.contains("version 7") && e.what.contains("newer"),
        "{e}"
    );
}

proptest! {
    #[test]
    fn the_reader_never_panics_on_arbitrary_bytes(data in proptest::collection::vec(any::<u8>(), 0..4096)) {
        let _ = Replay::from_bytes(&data, Path::new("fuzz"));
    }

    #[test]
    fn the_reader_never_panics_on_a_mangled_header(len in 0u32..u32::MAX, at in 12usize..40) {
        let mut b = small_replay_bytes();
        let at = at.min(b.len() - 4);
        b[at..at + 4].copy_from_slice(&len.to_le_bytes());
        prop_assert!(Replay::from_bytes(&b, Path::new("fuzz")).is_err());
    }
}

#[test]
fn the_reference_replays_re_simulate_bit_for_bit() {
    // A physics change that alters results fails here and must be re-recorded on purpose:
    // `tvdsim run SCENE --record tests/replays/NAME.tvdr` (after deleting the old file).
    let mut files: Vec<_> = std::fs::read_dir("tests/replays")
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 2);
    for f in files {
        let out = bin().args(["replay", "verify"]).arg(&f).output().unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            f.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_corrupted_file_gives_exit_code_2_and_says_where() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.tvdr");
    let mut b = std::fs::read("tests/replays/rav_step_steer.tvdr").unwrap();
    let mid = b.len() / 2;
    b[mid] ^= 0x40;
    std::fs::write(&path, &b).unwrap();
    let out = bin()
        .args(["replay", "verify"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.tvdr: byte") && err.contains("corrupted"),
        "{err}"
    );
}

/// A drive like the window's: keyboard commands, a reset, then another driveline from the control
/// panel, all logged by one recorder in one app.
fn drive_with_a_reset_and_a_driveline_change() -> Replay {
    use tvdsim::driveline::DrivelineKind;
    use tvdsim::replay::{Recording, ReplayPlugin};
    use tvdsim::sim::{CommandSource, Restart, RunCause, SimClock, build_car, headless_app};
    use tvdsim::vehicle::DriveCommand;

    let mut first = small_scene();
    first.duration_s = 60.0;
    let mut app = headless_app(&first, build_car(&first).unwrap(), |app| {
        app.add_plugins(ReplayPlugin)
            .insert_resource(Recording::new(20));
    });
    let drive = |app: &mut App, speed: f64, steer: f64, a1: f64, updates: usize| {
        app.insert_resource(CommandSource::Driver);
        app.insert_resource(DriveCommand {
            target_speed_kmh: speed,
            steer_deg: steer,
            actuator_n: [a1, 0.0],
            throttle: None,
            yaw_control: false,
            ..DriveCommand::default()
        });
        for _ in 0..updates {
            app.update();
        }
    };
    drive(&mut app, 40.0, 0.0, 0.0, 12);
    drive(&mut app, 40.0, 3.0, 7200.0, 7);
    app.world_mut().write_message(Restart::new(
        first.clone(),
        build_car(&first).unwrap(),
        RunCause::Reset,
    ));
    app.update();
    drive(&mut app, 30.0, -2.0, 0.0, 9);
    let mut second = first.clone();
    second.driveline = tvdsim::driveline::DrivelineSpec::default_for(DrivelineKind::SpcTvd);
    app.world_mut().write_message(Restart::new(
        second.clone(),
        build_car(&second).unwrap(),
        RunCause::Settings,
    ));
    app.update();
    drive(&mut app, 50.0, 4.0, 7200.0, 8);
    let tick = app.world().resource::<SimClock>().tick;
    app.world().resource::<Recording>().to_replay(tick)
}

use bevy::prelude::App;

use crate::common::bin;

#[test]
fn a_drive_with_resets_and_settings_changes_re_simulates_segment_by_segment() {
    use tvdsim::sim::RunCause;
    let replay = drive_with_a_reset_and_a_driveline_change();
    let causes: Vec<_> = replay.segments.iter().map(|s| s.header.cause).collect();
    assert_eq!(
        causes,
        [RunCause::Start, RunCause::Reset, RunCause::Settings]
    );
    for seg in &replay.segments {
        assert!(seg.samples.len() >= 5, "{} samples", seg.samples.len());
        assert_eq!(seg.header.end_tick, seg.samples.last().map(|s| s.tick));
    }
    let back = Replay::from_bytes(&replay.to_bytes(), Path::new("mem")).unwrap();
    assert!(back == replay);
    let samples: Vec<_> = resimulate(&back)
        .unwrap()
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    assert_eq!(first_divergence(&back, &samples), None);
    // and a change in the last segment is reported there
    let mut changed = back.clone();
    changed.segments[2].samples[3].values[0] += 1e-6;
    let d = first_divergence(&changed, &samples).expect("a divergence");
    assert!(d.starts_with("segment 3 (new parameters): t = "), "{d}");
}

/// Playback in the window re-simulates a drive in one app, segment after segment through restarts
/// (not a fresh app per segment as `resimulate` does): each restart must hand the command to the
/// replay from the new run's first tick, or a tick of the scene's timeline slips in.
#[test]
fn a_drive_re_simulates_in_one_app_through_restarts_fed_by_the_replay() {
    use tvdsim::replay::{Recording, ReplayFeed, ReplayPlugin};
    use tvdsim::sim::{
        CommandSource, Restart, RunGeneration, SimStatus, StopAtTick, build_car, headless_app,
    };

    let replay = drive_with_a_reset_and_a_driveline_change();
    let feed = |k: usize| {
        let seg = &replay.segments[k];
        (
            ReplayFeed {
                commands: seg.commands.clone(),
            },
            StopAtTick(seg.header.end_tick),
        )
    };
    let first = &replay.segments[0].header.scene;
    let (feed0, stop0) = feed(0);
    let mut app = headless_app(first, build_car(first).unwrap(), |app| {
        app.add_plugins(ReplayPlugin)
            .insert_resource(Recording::new(replay.sample_every_ticks))
            .insert_resource(CommandSource::Replay)
            .insert_resource(feed0)
            .insert_resource(stop0);
    });
    let run_out = |app: &mut App| {
        for _ in 0..10_000 {
            app.update();
            let w = app.world();
            if w.resource::<SimStatus>().finished && w.resource::<RunGeneration>().0 > 0 {
                return;
            }
        }
        panic!("the segment never ended");
    };
    run_out(&mut app);
    for k in 1..replay.segments.len() {
        let seg = &replay.segments[k];
        let generation = app.world().resource::<RunGeneration>().0;
        let (f, stop) = feed(k);
        app.insert_resource(f).insert_resource(stop);
        app.world_mut().write_message(
            Restart::new(
                seg.header.scene.clone(),
                build_car(&seg.header.scene).unwrap(),
                seg.header.cause,
            )
            .with_source(CommandSource::Replay),
        );
        while app.world().resource::<RunGeneration>().0 == generation {
            app.update();
        }
        run_out(&mut app);
    }
    let recorded = app.world().resource::<Recording>();
    let samples: Vec<_> = recorded
        .segments
        .iter()
        .map(|s| s.samples.clone())
        .collect();
    assert_eq!(samples.len(), replay.segments.len());
    assert_eq!(first_divergence(&replay, &samples), None);
}

#[test]
fn a_version_1_file_still_reads_as_one_segment() {
    let replay = Replay::read(Path::new("tests/fixtures/v1_rav_step_steer.tvdr")).unwrap();
    assert_eq!(replay.segments.len(), 1);
    let seg = &replay.segments[0];
    assert_eq!(seg.header.end_tick, None);
    assert_eq!(seg.header.play_from_tick, 0);
    assert!(seg.samples.len() > 100 && seg.commands.len() > 2);
}

#[test]
fn a_ten_minute_drive_is_a_few_megabytes() {
    use tvdsim::replay::{Recording, ReplayPlugin};
    use tvdsim::sim::{CommandSource, SimClock, build_car, headless_app};
    use tvdsim::vehicle::DriveCommand;

    let mut s = small_scene();
    s.duration_s = 900.0;
    let mut app = headless_app(&s, build_car(&s).unwrap(), |app| {
        app.add_plugins(ReplayPlugin)
            .insert_resource(Recording::new(20))
            .insert_resource(CommandSource::Driver);
    });
    // a new command every 100 ms update: steering weaving, an actuator switching every 5 s
    for k in 0..6000 {
        let t = k as f64 * 0.1;
        app.insert_resource(DriveCommand {
            target_speed_kmh: 50.0,
            steer_deg: 3.0 * (0.5 * t).sin(),
            actuator_n: [if (k / 50) % 2 == 0 { 0.0 } else { 7200.0 }, 0.0],
            throttle: None,
            yaw_control: false,
            ..DriveCommand::default()
        });
        app.update();
    }
    let tick = app.world().resource::<SimClock>().tick;
    let replay = app.world().resource::<Recording>().to_replay(tick);
    let simulated_s = tick as f64 * 0.005;
    let bytes = replay.to_bytes().len();
    eprintln!(
        "{simulated_s:.0} s simulated: {} commands, {} samples, {:.2} MB",
        replay.segments[0].commands.len(),
        replay.segments[0].samples.len(),
        bytes as f64 / 1e6
    );
    assert!(simulated_s > 595.0, "{simulated_s}");
    assert!(bytes < 3_000_000, "{bytes} bytes for ten minutes");
}

#[test]
fn a_scene_with_its_own_tire_file_replays_from_any_working_directory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        "assets/tires/pac2002_205_60R15.tir",
        dir.path().join("my.tir"),
    )
    .unwrap();
    let scene = dir.path().join("s.ron");
    std::fs::write(
        &scene,
        r#"(name: "own-tire", duration_s: 0.5, maneuver: (launch_s: 0.3), tire: (file: "my.tir"))"#,
    )
    .unwrap();
    let replay = dir.path().join("s.tvdr");
    let bin = env!("CARGO_BIN_EXE_tvdsim");
    succeeds(
        Command::new(bin)
            .args(["run", "--quiet", "--out"])
            .arg(dir.path().join("out"))
            .arg(&scene)
            .arg("--record")
            .arg(&replay),
    );
    // verified from the repository root, not the scene's folder
    succeeds(Command::new(bin).args(["replay", "verify"]).arg(&replay));
}

/// Runs a command that must succeed; its stderr is the failure message otherwise.
fn succeeds(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn a_replay_with_a_reset_exports_one_csv_per_segment() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("drive.csv");
    succeeds(
        bin()
            .args([
                "replay",
                "export",
                "tests/replays/window_drive_with_reset.tvdr",
                "--csv",
            ])
            .arg(&csv),
    );
    let first = std::fs::read_to_string(&csv).unwrap();
    let second = std::fs::read_to_string(dir.path().join("drive-seg2.csv")).unwrap();
    let header = |s: &str| s.lines().next().unwrap().to_string();
    assert_eq!(
        header(&first),
        header(&second),
        "same driveline, same columns"
    );
    assert!(header(&first).starts_with("t_s,"), "{}", header(&first));
    // the reset segment starts again at the launch, the first one ran on past it
    let time_of = |line: Option<&str>| -> f64 {
        line.and_then(|l| l.split(',').next())
            .and_then(|t| t.parse().ok())
            .expect("a time")
    };
    let t0 = |s: &str| time_of(s.lines().nth(1));
    let t_end = |s: &str| time_of(s.lines().last());
    assert!(
        t0(&second) < -5.0 && t_end(&first) > t_end(&second),
        "{} {}",
        t0(&second),
        t_end(&first)
    );
}

#[test]
fn a_recording_from_before_a_physics_change_upgrades_to_a_new_file_that_verifies() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_tvdsim");
    // The window drive with a reset, as if an older build had recorded it: the same scenes and
    // commands, samples whose y and yaw rate differ in the last digits.
    let mut old = Replay::read(Path::new("tests/replays/window_drive_with_reset.tvdr")).unwrap();
    old.tool_version = "0.0.1".into();
    let last = old.segments.len() - 1;
    old.segments[last].samples[3].values[1] += 2.5e-9;
    old.segments[0].samples[5].values[2] -= 1e-12;
    let old_path = dir.path().join("old.tvdr");
    old.write_new(&old_path).unwrap();
    let old_bytes = std::fs::read(&old_path).unwrap();
    let verify = |p: &Path| {
        Command::new(bin)
            .args(["replay", "verify"])
            .arg(p)
            .output()
            .unwrap()
    };
    assert_eq!(verify(&old_path).status.code(), Some(1), "stale samples");

    let new_path = dir.path().join("new.tvdr");
    let out = succeeds(
        Command::new(bin)
            .args(["replay", "upgrade"])
            .arg(&old_path)
            .arg("--out")
            .arg(&new_path),
    );
    let report = String::from_utf8_lossy(&out.stdout);
    let y_line = report
        .lines()
        .find(|l| l.trim_start().starts_with("y_m "))
        .unwrap_or_else(|| panic!("no y_m change in:\n{report}"));
    let y_change: f64 = y_line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!((y_change - 2.5e-9).abs() < 1e-12, "{y_line}");
    assert!(report.contains("recorded by tvdsim 0.0.1"), "{report}");

    // the new file verifies, keeps every scene and command, and the old one is untouched
    assert!(verify(&new_path).status.success());
    let new = Replay::read(&new_path).unwrap();
    assert_eq!(new.segments.len(), old.segments.len());
    for (a, b) in old.segments.iter().zip(&new.segments) {
        assert!(a.header == b.header && a.commands == b.commands);
        assert_eq!(a.samples.len(), b.samples.len());
    }
    assert_eq!(new.tool_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(std::fs::read(&old_path).unwrap(), old_bytes);

    // an existing --out is refused and left as it was
    let again = Command::new(bin)
        .args(["replay", "upgrade"])
        .arg(&old_path)
        .arg("--out")
        .arg(&new_path)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("never overwritten"));
    assert_eq!(Replay::read(&new_path).unwrap(), new);
}
