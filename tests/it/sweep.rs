//! `tvdsim sweep` as users run it: real processes, real files, real shards.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::bin;

/// A small grid: 4 steer angles x 3 CG positions = 12 points, each a 30 s run (long enough that
/// a sweep can be killed part way).
const PLAN: &str = r#"Sweep(
    base: "base.ron",
    parameters: [
        (path: "maneuver.steer_deg.initial", values: [0.5, 1.0, 1.5, 2.0]),
        (path: "vehicle.cg_to_front_axle_m", values: [1.14, 1.2, 1.25]),
    ],
)
"#;

const BASE: &str = "(name: \"sweep-base\", duration_s: 30.0, maneuver: (launch_s: 1.0))";

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.ron"), BASE).unwrap();
    std::fs::write(dir.path().join("grid.sweep.ron"), PLAN).unwrap();
    dir
}

fn tvdsim(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = bin();
    c.current_dir(dir).args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "JOB_COMPLETION_INDEX",
    ] {
        if !env.iter().any(|(n, _)| *n == k) {
            c.env_remove(k);
        }
    }
    c.output().unwrap()
}

fn ok(out: &Output) -> &Output {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn results(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("results.csv")).unwrap()
}

#[test]
fn the_plan_lists_its_points_and_the_unsharded_sweep_writes_one_row_each() {
    let dir = setup();
    let out = ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--list"],
        &[],
    ))
    .stdout
    .clone();
    let lines: Vec<String> = String::from_utf8(out)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(lines.len(), 12, "{lines:?}");
    assert!(lines[0].starts_with("0 "), "{}", lines[0]);
    assert!(
        lines[1].contains("maneuver.steer_deg.initial=0.5"),
        "{}",
        lines[1]
    );
    assert!(
        lines[1].contains("vehicle.cg_to_front_axle_m=1.2"),
        "{}",
        lines[1]
    );
    let out = ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--out", "all", "--json"],
        &[],
    ))
    .stdout
    .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["ran"], 12);
    assert!(
        v["real_time_factor_per_core"].as_f64().unwrap() > 1.0,
        "{v}"
    );
    let csv = results(&dir.path().join("all"));
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    for col in [
        "index",
        "hash",
        "maneuver.steer_deg.initial",
        "vehicle.cg_to_front_axle_m",
        "radius_m",
        "sim_time_s",
        "launch_s",
        "outcome",
    ] {
        assert!(header.contains(&col), "{col} missing: {header:?}");
    }
    assert!(!header.contains(&"wall_time_s"));
    assert_eq!(rows.count(), 12);
    // more steer, smaller circle: the physics reached the table
    let r = |i: usize| -> f64 {
        let line = csv.lines().nth(i + 1).unwrap();
        let k = header.iter().position(|c| *c == "radius_m").unwrap();
        line.split(',').nth(k).unwrap().parse().unwrap()
    };
    assert!(r(0) > r(3) && r(3) > r(6) && r(6) > r(9), "{csv}");
}

/// Three processes as a Slurm array that starts at 1, into one shared folder and into a folder
/// each; merged, either way, the table equals the unsharded sweep's byte for byte.
#[test]
fn three_slurm_shards_merged_equal_the_unsharded_sweep_byte_for_byte() {
    let dir = setup();
    ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--out", "all"],
        &[],
    ));
    let want = results(&dir.path().join("all"));
    let shards: Vec<std::process::Child> = (1..=3)
        .map(|id| {
            let id = id.to_string();
            bin()
                .current_dir(dir.path())
                .args(["sweep", "grid.sweep.ron", "--out", "shared", "--json"])
                .env("SLURM_ARRAY_TASK_ID", &id)
                .env("SLURM_ARRAY_TASK_COUNT", "3")
                .env("SLURM_ARRAY_TASK_MIN", "1")
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for s in shards {
        ok(&s.wait_with_output().unwrap());
    }
    assert!(!dir.path().join("shared/results.csv").exists());
    ok(&tvdsim(dir.path(), &["sweep", "merge", "shared"], &[]));
    assert_eq!(results(&dir.path().join("shared")), want);
    // a folder per shard, merged into a fourth
    for k in 0..3 {
        let shard = format!("{k}/3");
        let out = format!("part{k}");
        ok(&tvdsim(
            dir.path(),
            &["sweep", "grid.sweep.ron", "--shard", &shard, "--out", &out],
            &[],
        ));
    }
    ok(&tvdsim(
        dir.path(),
        &[
            "sweep", "merge", "part0", "part1", "part2", "--out", "merged",
        ],
        &[],
    ));
    assert_eq!(results(&dir.path().join("merged")), want);
}

/// A sweep killed by SIGKILL part way keeps its finished chunks; run again it refuses to mix
/// without --resume, and with --resume runs only the rest and ends with the same table.
#[test]
fn a_sweep_killed_part_way_and_resumed_ends_with_the_same_results() {
    let dir = setup();
    ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--out", "all"],
        &[],
    ));
    let want = results(&dir.path().join("all"));
    let mut child = bin()
        .current_dir(dir.path())
        .args(["sweep", "grid.sweep.ron", "--out", "killed"])
        .env("RAYON_NUM_THREADS", "1")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let parts = dir.path().join("killed/parts/shard-0-of-1");
    let start = std::time::Instant::now();
    // A finished chunk is a .jsonl file (a chunk being written is a temporary file beside it).
    let finished = |dir: &Path| {
        std::fs::read_dir(dir).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "jsonl"))
            })
            .count()
        })
    };
    while finished(&parts) == 0 {
        assert!(start.elapsed().as_secs() < 60, "no part written");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    let killed_dir = dir.path().join("killed");
    assert!(!status.success());
    assert!(
        !killed_dir.join("results.csv").exists(),
        "finished before the kill"
    );
    let again = tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--out", "killed"],
        &[],
    );
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));
    let out = ok(&tvdsim(
        dir.path(),
        &[
            "sweep",
            "grid.sweep.ron",
            "--out",
            "killed",
            "--resume",
            "--json",
        ],
        &[],
    ))
    .stdout
    .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert!(v["resumed"].as_u64().unwrap() >= 1, "{v}");
    assert_eq!(
        v["ran"].as_u64().unwrap() + v["resumed"].as_u64().unwrap(),
        12
    );
    assert_eq!(results(&killed_dir), want);
}

#[test]
fn merge_refuses_a_missing_and_a_doubled_point_and_names_them() {
    let dir = setup();
    for k in [0, 2] {
        let shard = format!("{k}/3");
        ok(&tvdsim(
            dir.path(),
            &["sweep", "grid.sweep.ron", "--shard", &shard, "--out", "s"],
            &[],
        ));
    }
    let out = tvdsim(dir.path(), &["sweep", "merge", "s"], &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    // shard 1 of 3 holds points 1, 4, 7, 10
    assert!(err.contains("missing: points 1, 4, 7, 10"), "{err}");
    // shard 1 done, and shard 0's part copied in again: points there twice
    ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--shard", "1/3", "--out", "s"],
        &[],
    ));
    let shard0 = dir.path().join("s/parts/shard-0-of-3");
    let part: PathBuf = std::fs::read_dir(&shard0)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let copy = dir.path().join("s/parts/copied");
    std::fs::create_dir_all(&copy).unwrap();
    std::fs::copy(&part, copy.join("chunk-000000.jsonl")).unwrap();
    let out = tvdsim(dir.path(), &["sweep", "merge", "s"], &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("there twice: points 0"), "{err}");
    assert!(!dir.path().join("s/results.csv").exists());
}

#[test]
fn a_bad_plan_exits_2_with_its_line_and_column_and_runs_nothing() {
    let dir = setup();
    std::fs::write(
        dir.path().join("bad.sweep.ron"),
        "Sweep(\n    base: \"base.ron\",\n    parameters: [(path: \"vehicle.mas_kg\", values: [1.0])],\n)\n",
    )
    .unwrap();
    let out = tvdsim(dir.path(), &["sweep", "bad.sweep.ron", "--out", "bad"], &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.sweep.ron:3:"), "{err}");
    assert!(
        err.contains("vehicle.mas_kg") && err.contains("mass_kg"),
        "{err}"
    );
    assert!(!dir.path().join("bad").exists());
}

#[test]
fn plot_draws_a_heatmap_of_a_results_column_over_two_parameters() {
    let dir = setup();
    ok(&tvdsim(
        dir.path(),
        &["sweep", "grid.sweep.ron", "--out", "all"],
        &[],
    ));
    ok(&tvdsim(
        dir.path(),
        &[
            "sweep",
            "plot",
            "all",
            "--x",
            "maneuver.steer_deg.initial",
            "--y",
            "vehicle.cg_to_front_axle_m",
            "--value",
            "radius_m",
            "--out",
            "map.png",
        ],
        &[],
    ));
    assert!(std::fs::metadata(dir.path().join("map.png")).unwrap().len() > 10_000);
    let bad = tvdsim(
        dir.path(),
        &[
            "sweep",
            "plot",
            "all",
            "--x",
            "vehicle.mass_kg",
            "--value",
            "radius_m",
        ],
        &[],
    );
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a swept parameter"));
}

/// A plan over a maneuver scene puts the maneuver's metrics in the table, one column each, equal
/// to what `tvdsim run --json` reports for the same point's scene.
#[test]
fn a_maneuver_sweep_has_the_maneuver_metrics_as_columns() {
    let dir = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/maneuvers/step_steer.ron");
    let plan = format!(
        "Sweep(base: {:?}, parameters: [(path: \"vehicle.steering_ratio\", values: [14.0, 18.0])])",
        base.to_str().unwrap()
    );
    std::fs::write(dir.path().join("m.sweep.ron"), plan).unwrap();
    ok(&tvdsim(
        dir.path(),
        &["sweep", "m.sweep.ron", "--out", "m"],
        &[],
    ));
    let csv = results(&dir.path().join("m"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let cell = |row: usize, col: &str| -> f64 {
        let k = header
            .iter()
            .position(|c| *c == col)
            .unwrap_or_else(|| panic!("{col} missing: {header:?}"));
        csv.lines()
            .nth(row + 1)
            .unwrap()
            .split(',')
            .nth(k)
            .unwrap()
            .parse()
            .unwrap()
    };
    for col in [
        "metrics.steady_lateral_accel_mps2",
        "metrics.steady_yaw_gain_degps_per_deg",
        "metrics.yaw_rate_response_time_s",
        "metrics.yaw_rate_overshoot_pct",
    ] {
        assert!(
            cell(0, col).is_finite() && cell(1, col).is_finite(),
            "{col}: {csv}"
        );
    }
    // The same steering-wheel step through a quicker rack turns the road wheels further.
    assert!(
        cell(0, "metrics.steady_lateral_accel_mps2") > cell(1, "metrics.steady_lateral_accel_mps2"),
        "{csv}"
    );
    // The second point's scene run on its own reports the same metrics.
    let scene = std::fs::read_to_string(&base).unwrap().replacen(
        "Scene(",
        "Scene(\n    vehicle: (steering_ratio: 18.0),",
        1,
    );
    std::fs::write(dir.path().join("point1.ron"), scene).unwrap();
    let out = ok(&tvdsim(dir.path(), &["run", "point1.ron", "--json"], &[]))
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    for name in ["steady_lateral_accel_mps2", "yaw_rate_response_time_s"] {
        assert_eq!(
            v["metrics"][name].as_f64().unwrap(),
            cell(1, &format!("metrics.{name}")),
            "{name}"
        );
    }
}

/// A plan of two blocks over the same values puts two rows on every plotted point: the plot is
/// refused, naming the results file, the cell, the column that tells the rows apart and `--only`
/// with its values; with `--only` it draws.
#[test]
fn plot_refuses_two_blocks_on_one_cell_and_draws_with_only() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["block-a", "block-b"] {
        std::fs::write(
            dir.path().join(format!("{name}.ron")),
            format!("(name: {name:?}, duration_s: 2.0, maneuver: (launch_s: 0.5))"),
        )
        .unwrap();
    }
    let block = |base: &str| {
        format!(
            "(base: {base:?}, combine: Grid, parameters: [\
             (path: \"maneuver.steer_deg.initial\", values: [1.0, 2.0]), \
             (path: \"vehicle.cg_to_front_axle_m\", values: [1.14, 1.25])])"
        )
    };
    std::fs::write(
        dir.path().join("two.sweep.ron"),
        format!(
            "Sweep(base: \"block-a.ron\", blocks: [{}, {}])",
            block("block-a.ron"),
            block("block-b.ron")
        ),
    )
    .unwrap();
    ok(&tvdsim(
        dir.path(),
        &["sweep", "two.sweep.ron", "--out", "two"],
        &[],
    ));
    let plot = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "plot",
            "two",
            "--x",
            "maneuver.steer_deg.initial",
            "--y",
            "vehicle.cg_to_front_axle_m",
            "--value",
            "radius_m",
            "--out",
            "map.png",
        ];
        args.extend(extra);
        tvdsim(dir.path(), &args, &[])
    };
    let refused = plot(&[]);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(err.contains("results.csv"), "{err}");
    assert!(err.contains("index 0, 4"), "{err}");
    assert!(
        err.contains("the cell maneuver.steer_deg.initial=1 vehicle.cg_to_front_axle_m=1.14"),
        "{err}"
    );
    assert!(err.contains("scene"), "{err}");
    assert!(
        err.contains("--only scene=block-a or --only scene=block-b"),
        "{err}"
    );
    assert!(!dir.path().join("map.png").exists());
    ok(&plot(&["--only", "scene=block-b"]));
    assert!(std::fs::metadata(dir.path().join("map.png")).unwrap().len() > 10_000);
}
