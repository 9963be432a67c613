//! An interrupt (the Python package's Ctrl-C) stops runs, batches and sweeps at their next update
//! and makes them the error `Interrupted`; a scope that is never interrupted changes nothing.

use std::time::{Duration, Instant};

use crate::common::repo;

use tvdsim_engine::analysis::{RunResult, run_scene, run_scenes};
use tvdsim_engine::scene::{Scene, load_scene};
use tvdsim_engine::sim::{Interrupt, Interrupted};
use tvdsim_engine::sweep::{
    PlanRecord, Shard, SweepDir, parse_plan, results_csv, run_points, run_shard,
};

/// The brake-only turn for an hour of simulated time (minutes of wall time if it ran).
fn hour_long() -> Scene {
    let mut s = load_scene(&repo("scenes/paper/rav_b1_no_steer.ron")).unwrap();
    s.duration_s = 3600.0;
    s.output.sample_every_s = 1.0;
    s
}

fn is_interrupted(r: &anyhow::Result<RunResult>) -> bool {
    r.as_ref()
        .err()
        .is_some_and(|e| e.downcast_ref::<Interrupted>().is_some())
}

#[test]
fn an_interrupted_run_stops_at_once_with_the_error_interrupted() {
    let i = Interrupt::new();
    let for_thread = i.clone();
    let asker = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(200));
        for_thread.request();
    });
    let start = Instant::now();
    let r = i.scope(|| run_scene(&hour_long(), |_| {}));
    asker.join().unwrap();
    assert!(is_interrupted(&r));
    // An hour at about 1,000x real time would be seconds; it stopped within an update of 0.2 s.
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn an_interrupted_batch_answers_every_scene_with_interrupted_and_does_not_panic() {
    let i = Interrupt::new();
    i.request();
    let scenes = vec![hour_long(), hour_long(), hour_long()];
    let start = Instant::now();
    let runs = i.scope(|| run_scenes(&scenes));
    assert_eq!(runs.len(), 3);
    assert!(runs.iter().all(is_interrupted));
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn an_interrupted_sweep_stops_on_all_cores() {
    let base = repo("scenes/paper/rav_b1_no_steer.ron");
    let text = format!(
        r#"Sweep(base: "{}", parameters: [(path: "driveline.i_sl", linear: (1.2, 1.8, 8)), (path: "duration_s", values: [3600.0])])"#,
        base.display()
    );
    let plan = parse_plan(&text, &repo("it.sweep.ron")).unwrap();
    let points = plan.points().unwrap();
    let i = Interrupt::new();
    i.request();
    let start = Instant::now();
    let r = i.scope_parallel(|| run_points(&points)).unwrap();
    let e = r.expect_err("the sweep was interrupted");
    assert!(e.downcast_ref::<Interrupted>().is_some(), "{e:#}");
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn a_scope_never_interrupted_changes_nothing() {
    let mut s = load_scene(&repo("scenes/paper/rav_b1_no_steer.ron")).unwrap();
    s.duration_s = 2.0;
    let alone = run_scene(&s, |_| {}).unwrap();
    let scoped = Interrupt::new().scope(|| run_scene(&s, |_| {})).unwrap();
    assert_eq!(
        format!("{:?}", alone.history),
        format!("{:?}", scoped.history)
    );
}

#[test]
fn run_points_gives_the_rows_a_sweep_folder_gets() {
    let base = repo("scenes/paper/rav_b1_no_steer.ron");
    let text = format!(
        r#"Sweep(base: "{}", parameters: [(path: "driveline.i_sl", values: [1.35, 1.65]), (path: "duration_s", values: [2.0, 3.0])])"#,
        base.display()
    );
    let plan = parse_plan(&text, &repo("it.sweep.ron")).unwrap();
    let points = plan.points().unwrap();
    let in_memory = run_points(&points).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = SweepDir::new(tmp.path().join("s"));
    let record =
        PlanRecord::from_stream(plan.path(), plan.parameter_paths(), plan.stream()).unwrap();
    assert_eq!(
        record,
        PlanRecord::new(plan.path(), plan.parameter_paths(), &points)
    );
    let run = run_shard(&record, plan.stream(), Shard::ALL, &dir, false, |_, _| {}).unwrap();
    assert_eq!((run.shard_points, run.ran, run.resumed), (4, 4, 0));
    let params = plan.parameter_paths();
    assert_eq!(in_memory.len(), 4);
    let expected = results_csv(&params, &in_memory).unwrap();
    assert_eq!(
        results_csv(&params, &dir.read_rows().unwrap()).unwrap(),
        expected
    );
    // Two shards from the streamed points into one folder, the second resumed after its first
    // point's row was there: the same rows again.
    let shards = SweepDir::new(tmp.path().join("shards"));
    let (a, b) = (Shard::new(0, 2).unwrap(), Shard::new(1, 2).unwrap());
    let first = run_shard(&record, plan.stream(), a, &shards, false, |_, _| {}).unwrap();
    assert_eq!((first.ran, first.resumed), (2, 0));
    let row_of_1 = in_memory.iter().find(|r| r.index == 1).unwrap().clone();
    shards.write_part(b, &[row_of_1]).unwrap();
    let second = run_shard(&record, plan.stream(), b, &shards, true, |_, _| {}).unwrap();
    assert_eq!((second.ran, second.resumed, second.shard_points), (1, 1, 2));
    assert_eq!(
        results_csv(&params, &shards.read_rows().unwrap()).unwrap(),
        expected
    );
}
