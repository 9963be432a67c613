//! The vehicle FMU called as an importer calls it: the same run as `tvdsim run` bit for bit,
//! several instances side by side, reset, the FMU state.

mod common;

use std::path::Path;

use common::{Fmu, OK, scene, unpack};
use tvdsim_engine::scene::Scene;
use tvdsim_engine::sim::{Sample, build_car, maneuver_command, run_to_end};
use tvdsim_fmu::FmuKind;

const SCENE: &str = "scenes/paper/actuation_ravtvd_5deg_b1.ron";

/// The outputs compared with a sample, by name.
fn outputs(s: &Sample) -> Vec<(&'static str, f64)> {
    vec![
        ("speed_kmh", s.speed_kmh),
        ("yaw_rate_degps", s.yaw_rate_degps),
        ("lateral_accel_mps2", s.lateral_accel_mps2),
        ("sideslip_deg", s.sideslip_deg),
        ("x_m", s.x_m),
        ("y_m", s.y_m),
        ("heading_deg", s.heading_deg),
        ("roll_deg", s.roll_deg),
        ("drive_torque_out_nm", s.drive_torque_nm),
        ("fl_omega_radps", s.wheels[0].omega_radps),
        ("fr_omega_radps", s.wheels[1].omega_radps),
        ("rl_omega_radps", s.wheels[2].omega_radps),
        ("rr_omega_radps", s.wheels[3].omega_radps),
        ("actuator1_applied_force_n", s.actuators[0].force_n),
        ("actuator1_torque_nm", s.actuators[0].torque_nm),
        ("actuator2_torque_nm", s.actuators[1].torque_nm),
    ]
}

/// Steps `fmu` over the scene's schedules in steps of `ticks` ticks, the inputs set at each
/// communication point from the schedules there; calls `each` after every step with the tick.
fn drive(fmu: &Fmu, scene: &Scene, ticks: u64, mut each: impl FnMut(u64)) {
    let dt = scene.step_s;
    let end = ((scene.maneuver.launch_s + scene.duration_s) / dt).round() as u64;
    let mut tick = 0;
    while tick < end {
        // The time the run's tick starts at (`SimSettings::time_at`).
        let t = tick as f64 * dt - scene.maneuver.launch_s;
        let c = maneuver_command(&scene.maneuver, t);
        assert_eq!(fmu.set("steer_deg", c.steer_deg), OK);
        assert_eq!(fmu.set("target_speed_kmh", c.target_speed_kmh), OK);
        assert_eq!(fmu.set("actuator1_force_n", c.actuator_n[0]), OK);
        assert_eq!(fmu.set("actuator2_force_n", c.actuator_n[1]), OK);
        let n = ticks.min(end - tick);
        assert_eq!(fmu.step(t, n as f64 * dt), OK, "{}", fmu.last_log());
        tick += n;
        each(tick);
    }
}

fn tick_of(scene: &Scene, t_s: f64) -> u64 {
    ((t_s + scene.maneuver.launch_s) / scene.step_s).round() as u64
}

#[test]
fn ten_millisecond_steps_give_the_headless_run_bit_for_bit() {
    let scene = scene(SCENE);
    let run = run_to_end(&scene, build_car(&scene).unwrap(), |_| {}, |_| {});
    let by_tick: std::collections::HashMap<u64, &Sample> = run
        .telemetry
        .history
        .iter()
        .map(|s| (tick_of(&scene, s.t_s), s))
        .collect();
    let u = unpack(&FmuKind::Vehicle(Box::new(scene.clone())));
    let fmu = Fmu::new(&u).unwrap();
    assert_eq!(fmu.start(-scene.maneuver.launch_s), OK);
    let mut compared = 0;
    drive(&fmu, &scene, 2, |tick| {
        if let Some(s) = by_tick.get(&tick) {
            for (name, want) in outputs(s) {
                let got = fmu.get(name);
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "{name} at tick {tick}: {got} vs {want}"
                );
            }
            assert_eq!(
                fmu.get_int("actuator1_state"),
                tvdsim_fmu::slip_code(s.actuators[0].state)
            );
            compared += 1;
        }
    });
    // The history's samples every 20 ms over 16 s, each at the end of a 10 ms step.
    assert!(compared > 790, "{compared} samples compared");
    let last = run.telemetry.latest.as_ref().unwrap();
    for (name, want) in outputs(last) {
        assert_eq!(fmu.get(name).to_bits(), want.to_bits(), "{name} at the end");
    }
    // The B1 brake moved torque: the comparison is of a car that turns and brakes.
    assert!(last.actuators[0].torque_nm.abs() > 100.0);
    assert!(last.yaw_rate_degps > 5.0);
}

/// Runs the scene to the end in steps of `ticks` and gives the final outputs.
fn final_outputs(fmu: &Fmu, scene: &Scene, ticks: u64) -> Vec<f64> {
    drive(fmu, scene, ticks, |_| {});
    ["x_m", "y_m", "yaw_rate_degps", "rl_hub_torque_nm"]
        .map(|n| fmu.get(n))
        .to_vec()
}

#[test]
fn instances_side_by_side_keep_their_own_state_and_a_reset_runs_again() {
    let mut scene = scene(SCENE);
    scene.duration_s = 1.0;
    let u = unpack(&FmuKind::Vehicle(Box::new(scene.clone())));
    let a = Fmu::new(&u).unwrap();
    let b = Fmu::new(&u).unwrap();
    // b heavier: its own parameters as well as its own state.
    assert_eq!(b.set("mass_kg", 1900.0), OK, "{}", b.last_log());
    assert_eq!(a.start(-scene.maneuver.launch_s), OK);
    assert_eq!(b.start(-scene.maneuver.launch_s), OK);
    assert_eq!(b.get("mass_kg"), 1900.0);
    assert_ne!(a.get("mass_kg"), 1900.0);
    let t0 = -scene.maneuver.launch_s;
    let (mut ta, mut tb) = (t0, t0);
    for k in 0..700 {
        assert_eq!(a.set("target_speed_kmh", 60.0), OK);
        assert_eq!(a.step(ta, 0.01), OK, "{}", a.last_log());
        ta += 0.01;
        if k % 2 == 0 {
            assert_eq!(b.set("target_speed_kmh", 30.0), OK);
            assert_eq!(b.step(tb, 0.02), OK, "{}", b.last_log());
            tb += 0.02;
        }
    }
    let (va, vb) = (a.get("speed_kmh"), b.get("speed_kmh"));
    assert!(
        (va - 60.0).abs() < 3.0 && (vb - 30.0).abs() < 3.0,
        "{va} {vb}"
    );
    // a alone, after a reset, gives what a fresh instance gives.
    assert_eq!(a.reset(), OK);
    assert_eq!(a.start(t0), OK);
    let again = final_outputs(&a, &scene, 2);
    let fresh = Fmu::new(&u).unwrap();
    assert_eq!(fresh.start(t0), OK);
    let first = final_outputs(&fresh, &scene, 4);
    assert_eq!(
        again, first,
        "reset instance vs fresh one (steps of 10 and 20 ms)"
    );
}

#[test]
fn a_saved_state_goes_on_the_same_way_each_time_it_is_restored() {
    let mut scene = scene(SCENE);
    scene.duration_s = 2.0;
    let u = unpack(&FmuKind::Vehicle(Box::new(scene.clone())));
    let fmu = Fmu::new(&u).unwrap();
    let t0 = -scene.maneuver.launch_s;
    assert_eq!(fmu.start(t0), OK);
    assert_eq!(fmu.set("steer_deg", 3.0), OK);
    let mut t = t0;
    for _ in 0..650 {
        assert_eq!(fmu.step(t, 0.01), OK);
        t += 0.01;
    }
    let saved = fmu.save();
    let go_on = |t: f64| {
        let mut t = t;
        for _ in 0..50 {
            assert_eq!(fmu.step(t, 0.01), OK, "{}", fmu.last_log());
            t += 0.01;
        }
        ["x_m", "y_m", "yaw_rate_degps"].map(|n| fmu.get(n))
    };
    let straight_on = go_on(t);
    fmu.restore(saved);
    let first = go_on(t);
    fmu.restore(saved);
    let second = go_on(t);
    fmu.free_state(saved);
    assert_eq!(first, second, "two restores of one state");
    // A restore is the state it was taken from to the rounding of the body's attitude (the
    // engine's CarSnapshot, whose own test bounds it so): below a millimetre and 0.001 deg/s
    // after half a second of the turn, not bit for bit.
    for (a, b) in first.iter().zip(&straight_on) {
        assert!((a - b).abs() < 1e-3, "{first:?} vs {straight_on:?}");
    }
    assert!(straight_on[2] > 5.0, "the car yaws: {straight_on:?}");
}

/// With `actuator_mode` 3 the car takes each actuator's kinetic torque and carries it as the
/// press-on force of that actuator's law (`F = T / (mu_k r_eff n)`): the run with the torques
/// of the scene's forces is the run with the forces, but for the last bit the law's division
/// rounds. A torque beyond the law's largest is refused by name.
#[test]
fn actuator_torque_commands_drive_the_car_as_their_forces_do() {
    let scene = scene(SCENE);
    let law = build_car(&scene)
        .unwrap()
        .driveline
        .actuator(0)
        .unwrap()
        .law;
    let u = unpack(&FmuKind::Vehicle(Box::new(scene.clone())));
    let by_force = Fmu::new(&u).unwrap();
    let by_torque = Fmu::new(&u).unwrap();
    assert_eq!(by_torque.set_int("actuator_mode", 3), OK);
    assert_eq!(by_force.start(-scene.maneuver.launch_s), OK);
    assert_eq!(by_torque.start(-scene.maneuver.launch_s), OK);
    let dt = scene.step_s;
    let end = ((scene.maneuver.launch_s + scene.duration_s) / dt).round() as u64;
    let (mut tick, mut largest_force_n) = (0, 0.0_f64);
    while tick < end {
        let t = tick as f64 * dt - scene.maneuver.launch_s;
        let c = maneuver_command(&scene.maneuver, t);
        for f in [&by_force, &by_torque] {
            assert_eq!(f.set("steer_deg", c.steer_deg), OK);
            assert_eq!(f.set("target_speed_kmh", c.target_speed_kmh), OK);
        }
        for a in 0..2 {
            let name = format!("actuator{}", a + 1);
            let torque_nm = law.kinetic_torque_nm(c.actuator_n[a]);
            assert_eq!(
                by_force.set(&format!("{name}_force_n"), c.actuator_n[a]),
                OK
            );
            assert_eq!(
                by_torque.set(&format!("{name}_torque_command_nm"), torque_nm),
                OK
            );
        }
        let n = 2.min(end - tick);
        assert_eq!(by_force.step(t, n as f64 * dt), OK);
        assert_eq!(
            by_torque.step(t, n as f64 * dt),
            OK,
            "{}",
            by_torque.last_log()
        );
        tick += n;
        let (want, got) = (
            by_force.get("actuator1_applied_force_n"),
            by_torque.get("actuator1_applied_force_n"),
        );
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{got} vs {want}"
        );
        largest_force_n = largest_force_n.max(want);
    }
    assert!(
        largest_force_n > 1000.0,
        "the scene presses B1: {largest_force_n} N"
    );
    let (y_force, y_torque) = (by_force.get("y_m"), by_torque.get("y_m"));
    assert!(y_force.abs() > 1.0, "the car turned: y = {y_force} m");
    assert!((y_force - y_torque).abs() < 1e-6, "{y_force} vs {y_torque}");
    // Beyond the law's torque at the largest force: refused, naming the input and the range.
    let t = end as f64 * dt - scene.maneuver.launch_s;
    let too_much_nm = law.kinetic_torque_nm(1e6);
    assert_eq!(
        by_torque.set("actuator2_torque_command_nm", too_much_nm),
        OK
    );
    assert_ne!(by_torque.step(t, dt), OK);
    assert!(
        by_torque.last_log().contains("actuator2_torque_command_nm"),
        "{}",
        by_torque.last_log()
    );
}

/// The FMU carries every tire file its scene reads: the shared one and each axle's own, two
/// files of one name kept apart. Packed, the scene names them beside itself, and the FMU runs as
/// the scene does with the files where they were.
#[test]
fn each_axle_s_tire_file_travels_in_the_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let tir =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/tires/pac2002_205_60R15.tir");
    let front = std::fs::read(&tir).unwrap();
    let mut rear = front.clone();
    rear.extend_from_slice(b"\n! the rear axle's copy\n");
    for (sub, bytes) in [("a", &front), ("b", &rear)] {
        std::fs::create_dir_all(dir.path().join(sub)).unwrap();
        std::fs::write(dir.path().join(sub).join("t.tir"), bytes).unwrap();
    }
    let mut s = scene(SCENE);
    s.tire.file = Some(dir.path().join("a/t.tir").display().to_string());
    s.tire.rear.file = Some(dir.path().join("b/t.tir").display().to_string());
    s.tire.rear.scaling.lmuy = Some(0.9);
    let run = run_to_end(&s, build_car(&s).unwrap(), |_| {}, |_| {});
    let by_tick: std::collections::HashMap<u64, &Sample> = run
        .telemetry
        .history
        .iter()
        .map(|x| (tick_of(&s, x.t_s), x))
        .collect();
    let u = unpack(&FmuKind::Vehicle(Box::new(s.clone())));
    let res = u.dir.path().join("resources");
    assert_eq!(std::fs::read(res.join("t.tir")).unwrap(), front);
    assert_eq!(std::fs::read(res.join("rear_file_t.tir")).unwrap(), rear);
    // The files it was made from are gone; the FMU reads its own.
    std::fs::remove_dir_all(dir.path().join("a")).unwrap();
    std::fs::remove_dir_all(dir.path().join("b")).unwrap();
    let fmu = Fmu::new(&u).unwrap();
    assert_eq!(fmu.start(-s.maneuver.launch_s), OK);
    let mut compared = 0;
    drive(&fmu, &s, 2, |tick| {
        if let Some(x) = by_tick.get(&tick) {
            for (name, want) in outputs(x) {
                assert_eq!(
                    fmu.get(name).to_bits(),
                    want.to_bits(),
                    "{name} at tick {tick}"
                );
            }
            compared += 1;
        }
    });
    assert!(compared > 100, "{compared} samples compared");
}
