//! `sim::CarSnapshot`: a car's state taken from a stepper or a batch car and put back, in a
//! stepper or in any slot of a batch, gives the same run bit for bit every time; and the restored
//! run stays, to the rounding of the body's attitude, the run it was taken from.

use tvdsim_engine::scene::{Scene, load_scene};
use tvdsim_engine::sim::{Actuators, BatchStepper, Drive, Sample, StepCommand, Stepper};

use crate::common::repo;

fn scene() -> Scene {
    let mut s = load_scene(&repo("scenes/paper/rav_steer_5deg.ron")).unwrap();
    s.name = "snapshot".into();
    s.duration_s = 4.0;
    s
}

/// The launch: 60 km/h held, straight.
fn launch() -> StepCommand {
    StepCommand {
        steer_deg: 0.0,
        drive: Drive::TargetSpeedKmh(60.0),
        actuators: Actuators::ForcesN([0.0; 2]),
    }
}

/// A drive after the snapshot: a turn with yaw-moment requests of both signs.
fn after(k: u32) -> StepCommand {
    StepCommand {
        steer_deg: 3.0,
        drive: Drive::TargetSpeedKmh(60.0),
        actuators: Actuators::YawMomentNm(if k < 40 { 900.0 } else { -600.0 }),
    }
}

/// Every sample of 80 steps of 5 ticks.
fn drive_stepper(s: &mut Stepper) -> Vec<Sample> {
    (0..80)
        .map(|k| {
            s.step(&after(k), 5).unwrap();
            s.sample().unwrap().clone()
        })
        .collect()
}

fn text(samples: &[Sample]) -> String {
    // Rust prints an f64 as the shortest text that reads back to its bits: equal text, equal bits.
    format!("{samples:?}")
}

#[test]
fn a_snapshot_restores_to_the_same_run_wherever_it_is_restored() {
    let s = scene();
    let mut stepper = Stepper::new(&s).unwrap();
    stepper.step(&launch(), 1300).unwrap();
    let snap = stepper.snapshot().unwrap();
    assert_eq!(snap.tick(), 1300);
    assert_eq!(snap.time_s(), stepper.time_s());
    let taken = snap.sample().unwrap().clone();

    stepper.restore(&snap).unwrap();
    assert_eq!(stepper.tick(), 1300);
    assert_eq!(
        format!("{:?}", stepper.sample().unwrap()),
        format!("{taken:?}")
    );
    let first = drive_stepper(&mut stepper);
    // again, after the run went on
    stepper.restore(&snap).unwrap();
    let second = drive_stepper(&mut stepper);
    assert!(text(&first) == text(&second), "two restores, two runs");

    // a fresh stepper, and slots of a batch whose other cars do something else
    let mut other = Stepper::new(&s).unwrap();
    other.restore(&snap).unwrap();
    assert!(text(&drive_stepper(&mut other)) == text(&first));
    let mut batch = BatchStepper::new(&[s.clone(), s.clone(), s.clone()]).unwrap();
    let mut busy = launch();
    busy.steer_deg = -2.0;
    batch.step(&[busy, busy, busy], 700).unwrap();
    batch.restore_car(1, &snap).unwrap();
    assert_eq!(batch.car(1).unwrap().tick(), 1300);
    let mut in_batch = Vec::new();
    for k in 0..80 {
        batch.step(&[busy, after(k), busy], 5).unwrap();
        in_batch.push(batch.car(1).unwrap().sample().unwrap().clone());
    }
    assert!(
        text(&in_batch) == text(&first),
        "a batch slot, the stepper's run"
    );
    // a batch car's snapshot is the same state
    let from_batch = batch.snapshot_car(1).unwrap();
    stepper.restore(&from_batch).unwrap();
    assert_eq!(stepper.tick(), 1300 + 400);
    // the others were not disturbed: car 0 is still the straight run at -2 degrees
    assert_eq!(batch.car(0).unwrap().tick(), 700 + 400);
}

#[test]
fn a_restored_run_stays_within_rounding_of_the_run_it_was_taken_from() {
    let s = scene();
    let mut stepper = Stepper::new(&s).unwrap();
    stepper.step(&launch(), 1300).unwrap();
    let snap = stepper.snapshot().unwrap();
    let straight_on = drive_stepper(&mut stepper);
    stepper.restore(&snap).unwrap();
    let restored = drive_stepper(&mut stepper);
    let mut worst_y = 0.0_f64;
    let mut worst_r = 0.0_f64;
    for (a, b) in straight_on.iter().zip(&restored) {
        assert_eq!(a.t_s, b.t_s);
        worst_y = worst_y.max((a.y_m - b.y_m).abs());
        worst_r = worst_r.max((a.yaw_rate_degps - b.yaw_rate_degps).abs());
    }
    // 2 s of a turn at 60 km/h: the car has moved metres sideways and yaws at degrees a second;
    // a rounding of the attitude at the start stays far below a millimetre and 0.001 deg/s.
    assert!(restored.last().unwrap().y_m > 2.0);
    assert!(
        worst_y < 1e-3 && worst_r < 1e-3,
        "y {worst_y} m, yaw rate {worst_r} deg/s"
    );
}

#[test]
fn a_snapshot_is_refused_where_it_cannot_go() {
    let s = scene();
    let mut stepper = Stepper::new(&s).unwrap();
    stepper.step(&launch(), 10).unwrap();
    let snap = stepper.snapshot().unwrap();
    let mut other_scene = s.clone();
    other_scene.name = "another".into();
    let mut other = Stepper::new(&other_scene).unwrap();
    let e = other.restore(&snap).unwrap_err().to_string();
    assert!(e.contains("scene snapshot") && e.contains("another"), "{e}");
    let mut finer = s.clone();
    finer.step_s = 0.0025;
    let mut batch = BatchStepper::new(&[finer]).unwrap();
    let e = batch.restore_car(0, &snap).unwrap_err().to_string();
    assert!(e.contains("step_s"), "{e}");
    assert!(
        batch
            .restore_car(3, &snap)
            .unwrap_err()
            .to_string()
            .contains("no car 3")
    );
    assert!(batch.snapshot_car(5).is_err());
}
