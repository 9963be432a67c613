//! One exit code for bad input, 2, wherever it comes from: every command that reads a file, run
//! as a user would (the real binary) on a missing, folder, empty, binary, wrong-format and
//! oversized file, and on a scene whose tire file is missing, a folder or not a .tir. Each must
//! exit 2, name the file it could not use and say each cause once.

use std::path::{Path, PathBuf};

use crate::common::bin;

fn tvdsim(args: &[&str], dir: &Path) -> std::process::Output {
    bin()
        .args(args)
        .current_dir(dir)
        // No window may open: the window commands must refuse bad input before they need one.
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run tvdsim")
}

/// The bad files, by name, in a fresh folder.
fn bad_files() -> (tempfile::TempDir, Vec<&'static str>) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("folder")).unwrap();
    std::fs::write(d.join("empty"), b"").unwrap();
    std::fs::write(
        d.join("binary"),
        (0..=255u8).cycle().take(4096).collect::<Vec<_>>(),
    )
    .unwrap();
    std::fs::write(
        d.join("wrong_format.txt"),
        "name = \"not ron\"\n[section]\n",
    )
    .unwrap();
    std::fs::write(d.join("oversized"), vec![b' '; (1 << 20) + 1]).unwrap();
    // Scenes whose tire file cannot be used.
    std::fs::write(d.join("tire_missing.ron"), "(tire: (file: \"nope.tir\"))").unwrap();
    std::fs::write(d.join("tire_folder.ron"), "(tire: (file: \"folder\"))").unwrap();
    std::fs::write(d.join("tire_not_tir.ron"), "(tire: (file: \"binary\"))").unwrap();
    std::fs::write(d.join("tire_empty.ron"), "(tire: (file: \"empty\"))").unwrap();
    let names = vec![
        "missing",
        "folder",
        "empty",
        "binary",
        "wrong_format.txt",
        "oversized",
    ];
    (dir, names)
}

fn assert_bad_input(args: &[&str], dir: &Path, name: &str) {
    let out = tvdsim(args, dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "tvdsim {}: expected exit 2, stderr: {stderr}",
        args.join(" ")
    );
    assert!(
        stderr.contains(name),
        "tvdsim {}: the message does not name {name}: {stderr}",
        args.join(" ")
    );
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert_says_each_cause_once(&stderr);
}

/// No part of the message between `": "`s comes twice: an error that shows its cause and also
/// returns it as its source once printed `t.tir: cannot read the file: No such file or directory
/// (os error 2): No such file or directory (os error 2)`.
fn assert_says_each_cause_once(message: &str) {
    let segments: Vec<&str> = message.trim_end().split(": ").collect();
    for (i, s) in segments.iter().enumerate() {
        assert!(
            !segments[i + 1..].contains(s),
            "the message says {s:?} twice: {message}"
        );
    }
}

#[test]
fn every_scene_reading_command_exits_2_on_a_bad_scene_file_naming_it() {
    let (dir, names) = bad_files();
    let d = dir.path();
    let tire_scenes = [
        "tire_missing.ron",
        "tire_folder.ron",
        "tire_not_tir.ron",
        "tire_empty.ron",
    ];
    for name in names.iter().chain(&tire_scenes) {
        for cmd in [
            &["run", "--out", "out", name][..],
            &["check", name],
            &["drive", name],
        ] {
            assert_bad_input(cmd, d, name);
        }
    }
    // And the tire file's own name for the tire scenes.
    for (scene, tire) in [
        ("tire_missing.ron", "nope.tir"),
        ("tire_folder.ron", "folder"),
        ("tire_not_tir.ron", "binary"),
    ] {
        let out = tvdsim(&["run", "--out", "out", scene], d);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("field tire.file") && stderr.contains(tire),
            "{stderr}"
        );
    }
    assert!(!d.join("out").exists(), "nothing ran, nothing was written");
}

#[test]
fn every_replay_reading_command_exits_2_on_a_bad_replay_file_naming_it() {
    let (dir, names) = bad_files();
    let d = dir.path();
    for name in &names {
        for cmd in [
            &["replay", "verify", name][..],
            &["replay", "export", "--csv", "out/x.csv", name],
            &["replay", name],
        ] {
            assert_bad_input(cmd, d, name);
        }
    }
    assert!(!d.join("out").exists());
}

#[test]
fn the_tire_sweep_merge_and_plot_commands_exit_2_on_bad_input_naming_it() {
    let (dir, names) = bad_files();
    let d = dir.path();
    for name in &names {
        assert_bad_input(&["tire", "--out", "out", name], d, name);
        assert_bad_input(&["sweep", "--out", "out", name], d, name);
        assert_bad_input(&["sweep", "--list", name], d, name);
        assert_bad_input(&["sweep", "merge", "--out", "out/m", name], d, name);
        assert_bad_input(
            &["sweep", "plot", "--x", "a", "--value", "b", name],
            d,
            name,
        );
    }
    // A sweep folder whose files are garbage.
    let sweep = d.join("sweep_dir");
    std::fs::create_dir(&sweep).unwrap();
    std::fs::write(sweep.join("plan.json"), b"\xff\xfe garbage").unwrap();
    std::fs::write(sweep.join("results.csv"), b"\xff\xfe garbage").unwrap();
    assert_bad_input(
        &["sweep", "merge", "--out", "out/m", "sweep_dir"],
        d,
        "sweep_dir",
    );
    assert_bad_input(
        &["sweep", "plot", "--x", "a", "--value", "b", "sweep_dir"],
        d,
        "sweep_dir",
    );
}

/// A plan whose base scene cannot be used is bad input of the plan, naming the scene file.
#[test]
fn a_sweep_plan_whose_base_scene_is_bad_exits_2_naming_the_scene() {
    let (dir, _) = bad_files();
    let d = dir.path();
    for base in ["missing.ron", "binary", "tire_missing.ron", "folder"] {
        let plan =
            format!("Sweep(base: \"{base}\", parameters: [(path: \"duration_s\", values: [1.0])])");
        std::fs::write(d.join("p.sweep.ron"), plan).unwrap();
        assert_bad_input(&["sweep", "--list", "p.sweep.ron"], d, base);
    }
}

/// A crafted replay (valid checksum) whose scene is hostile exits 2 like the scene file would.
#[test]
fn a_crafted_replay_with_a_hostile_scene_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let shipped: PathBuf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/replays/rav_step_steer.tvdr");
    let mut replay = tvdsim::replay::Replay::read(&shipped).unwrap();
    replay.segments[0].header.scene.duration_s = 1e12;
    replay.write_new(&dir.path().join("crafted.tvdr")).unwrap();
    let out = tvdsim(&["replay", "verify", "crafted.tvdr"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("crafted.tvdr") && stderr.contains("field duration_s"),
        "{stderr}"
    );
}

/// A recording whose tire file has moved away since: the replay carries the file's bytes, so
/// every replay command that re-simulates still works (`replay_files.rs` has the replays from
/// before, which name the file and why, once); the scene itself is bad input now.
#[test]
fn a_replay_whose_tire_file_moved_still_re_simulates_and_the_scene_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/tires/pac2002_205_60R15.tir");
    std::fs::copy(&tir, d.join("moved.tir")).unwrap();
    std::fs::write(
        d.join("s.ron"),
        "(duration_s: 0.2, tire: (file: \"moved.tir\"))",
    )
    .unwrap();
    let out = tvdsim(
        &[
            "run", "--quiet", "--out", "o", "--record", "r.tvdr", "s.ron",
        ],
        d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::rename(d.join("moved.tir"), d.join("elsewhere.tir")).unwrap();
    for cmd in [
        &["replay", "verify", "r.tvdr"][..],
        &["replay", "export", "--csv", "x.csv", "r.tvdr"],
    ] {
        let out = tvdsim(cmd, d);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "tvdsim {}: {stderr}", cmd.join(" "));
    }
    // The scene itself refuses, with exit 2, naming the file and the cause once.
    assert_bad_input(&["check", "s.ron"], d, "moved.tir");
}
