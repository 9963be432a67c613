//! The batch runner (many scenes as many cars in one app) against each scene run alone: every
//! car's telemetry history, bit for bit, and its summary must be the solo run's.

use crate::common::repo;

use tvdsim_engine::analysis::{RunResult, run_scene, run_scenes};
use tvdsim_engine::scene::{ControlMode, Outcome, Scene, Schedule, load_scene};

fn scene(path: &str) -> Scene {
    load_scene(&repo(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Everything of a result that must not depend on the other cars: the summary with its two
/// machine fields (wall time, real-time factor) cleared, and the history, as their `Debug` text
/// (Rust prints an f64 as the shortest text that reads back to the same bits, so equal text is
/// equal bits for every finite value, and -0.0 prints as itself).
fn physics_of(r: &RunResult) -> (String, String, Vec<String>) {
    let mut summary = r.summary.clone();
    summary.wall_time_s = 0.0;
    summary.real_time_factor = 0.0;
    (
        format!("{summary:?}"),
        format!("{:?}", r.history),
        r.shaft_names.clone(),
    )
}

/// A car that spins: 100 km/h, then 12 degrees of steer at t = 1 s.
fn spinner() -> Scene {
    let mut s = scene("scenes/paper/rav_steer_5deg.ron");
    s.name = "batch-spinner".into();
    s.maneuver.target_speed_kmh = Schedule::constant(100.0);
    s.maneuver.launch_s = 12.0;
    s.maneuver.steer_deg = Schedule {
        initial: 0.0,
        points: vec![(1.0, 12.0)],
        ..Schedule::default()
    };
    s.duration_s = 20.0;
    s
}

#[test]
fn a_batch_gives_each_car_its_solo_run_bit_for_bit() {
    let short = |path: &str, duration_s: f64| {
        let mut s = scene(path);
        s.duration_s = s.duration_s.min(duration_s);
        s
    };
    let mut controlled = scene("scenes/maneuvers/step_steer.ron");
    controlled.name = "batch-step-steer-controlled".into();
    controlled.control.mode = ControlMode::YawRate;
    let mut fine_step = short("scenes/paper/rav_steer_1deg.ron", 3.0);
    fine_step.step_s = 0.0025;
    let scenes = vec![
        // steer, Rav-TVD
        short("scenes/paper/rav_steer_5deg.ron", 6.0),
        // brake only, Rav-TVD's B1
        short("scenes/paper/rav_b1_no_steer.ron", 8.0),
        // clutch, SPC-TVD, steer
        short("scenes/paper/actuation_spctvd_5deg_c1.ron", 5.0),
        // open differential on a split-mu surface (the car's own surface)
        scene("scenes/surfaces/split_mu_launch.ron"),
        // the step steer kind, passive and controlled
        scene("scenes/maneuvers/step_steer.ron"),
        controlled,
        // the lane change: its course and cones are its car's own
        scene("scenes/maneuvers/double_lane_change.ron"),
        // a car that stops early while the others run on
        spinner(),
        // another step: its own app in the batch
        fine_step,
    ];
    // every tick's sample in the history, so every sample is compared
    let scenes: Vec<Scene> = scenes
        .into_iter()
        .map(|mut s| {
            s.output.sample_every_s = s.step_s;
            s
        })
        .collect();
    let solo: Vec<RunResult> = scenes
        .iter()
        .map(|s| run_scene(s, |_| {}).unwrap_or_else(|e| panic!("{}: {e:#}", s.name)))
        .collect();
    let batch = run_scenes(&scenes);
    assert_eq!(batch.len(), scenes.len());
    // The batch has a car that ends early and cars that run on after it.
    let spin = &solo[7].summary;
    assert_eq!(
        spin.outcome,
        Outcome::Spin,
        "the spinner did not spin: {}",
        spin.outcome_reason
    );
    assert!(
        solo.iter()
            .any(|r| r.summary.sim_time_s > spin.sim_time_s + 1.0)
    );
    for ((s, alone), together) in scenes.iter().zip(&solo).zip(batch) {
        let together = together.unwrap_or_else(|e| panic!("{}: {e:#}", s.name));
        assert!(!alone.history.is_empty(), "{}", s.name);
        let (a, b) = (physics_of(alone), physics_of(&together));
        assert!(
            a.0 == b.0,
            "{}: summaries differ\nalone {}\nbatch {}",
            s.name,
            a.0,
            b.0
        );
        assert!(a.1 == b.1, "{}: telemetry histories differ", s.name);
        assert_eq!(a.2, b.2, "{}", s.name);
    }
}
