//! The driveline FMU fed a run's wheel speeds gives the run's hub torques.

mod common;

use common::{Fmu, OK, scene, unpack};
use tvdsim_engine::sim::{Stepper, maneuver_command};
use tvdsim_fmu::{FmuKind, hub_torques};

/// One tick of a run: what the driveline FMU is fed and what it should give.
struct Tick {
    drive_torque_nm: f64,
    force_n: [f64; 2],
    end_speeds_radps: [f64; 2],
    hub_torque_nm: [f64; 2],
    shafts_radps: Vec<f64>,
}

fn run_ticks(path: &str, seconds: f64) -> (tvdsim_engine::scene::Scene, Vec<Tick>) {
    let scene = scene(path);
    let mut stepper = Stepper::new(&scene).unwrap();
    let n = (seconds / scene.step_s).round() as u64;
    let mut ticks = Vec::new();
    for k in 0..n {
        let t = k as f64 * scene.step_s - scene.maneuver.launch_s;
        stepper
            .step_drive_command(maneuver_command(&scene.maneuver, t), 1)
            .unwrap();
        let s = stepper.sample().unwrap();
        ticks.push(Tick {
            drive_torque_nm: s.drive_torque_nm,
            force_n: [s.actuators[0].force_n, s.actuators[1].force_n],
            end_speeds_radps: [s.wheels[2].omega_radps, s.wheels[3].omega_radps],
            hub_torque_nm: hub_torques(&stepper),
            shafts_radps: s.shafts_radps.clone(),
        });
    }
    (scene, ticks)
}

/// Feeds the ticks to a driveline FMU of the scene's driveline and gives the largest deviation
/// of its hub torques (N m) and of its shaft speeds (rad/s) from the run's.
fn replay(scene: &tvdsim_engine::scene::Scene, ticks: &[Tick]) -> (f64, f64, f64) {
    let u = unpack(&FmuKind::Driveline(scene.driveline.clone()));
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.start(0.0), OK);
    let shafts: Vec<String> = common::names_of(&u)
        .into_iter()
        .filter(|n| n.starts_with("shaft_"))
        .collect();
    let run_names = run_shaft_names(scene);
    // The run's shafts by the FMU's names (the FMU leaves out the front wheels').
    let index: Vec<usize> = shafts
        .iter()
        .map(|n| {
            run_names
                .iter()
                .position(|r| format!("shaft_{r}_radps") == *n)
                .unwrap()
        })
        .collect();
    assert_eq!(
        index.len() + 2,
        run_names.len(),
        "{shafts:?} vs {run_names:?}"
    );
    let (mut torque_off, mut speed_off, mut largest) = (0.0f64, 0.0f64, 0.0f64);
    for (k, tick) in ticks.iter().enumerate() {
        assert_eq!(f.set("input_torque_nm", tick.drive_torque_nm), OK);
        assert_eq!(f.set("w1_speed_radps", tick.end_speeds_radps[0]), OK);
        assert_eq!(f.set("w2_speed_radps", tick.end_speeds_radps[1]), OK);
        assert_eq!(f.set("actuator1_force_n", tick.force_n[0]), OK);
        assert_eq!(f.set("actuator2_force_n", tick.force_n[1]), OK);
        assert_eq!(
            f.step(k as f64 * scene.step_s, scene.step_s),
            OK,
            "{}",
            f.last_log()
        );
        for (w, name) in ["w1_hub_torque_nm", "w2_hub_torque_nm"].iter().enumerate() {
            let want = tick.hub_torque_nm[w];
            torque_off = torque_off.max((f.get(name) - want).abs());
            largest = largest.max(want.abs());
        }
        for (i, name) in shafts.iter().enumerate() {
            speed_off = speed_off.max((f.get(name) - tick.shafts_radps[index[i]]).abs());
        }
    }
    (torque_off, speed_off, largest)
}

fn run_shaft_names(scene: &tvdsim_engine::scene::Scene) -> Vec<String> {
    Stepper::new(scene).unwrap().telemetry().shaft_names.clone()
}

#[test]
fn the_driveline_fed_a_runs_wheel_speeds_gives_its_hub_torques() {
    // The Rav-TVD launching, then turning with B1 applied from 0.2 s: the brake slips and moves
    // torque, so the hub torques differ side to side.
    for path in [
        "scenes/paper/actuation_ravtvd_5deg_b1.ron",
        "scenes/paper/actuation_spctvd_5deg_c1.ron",
        "scenes/everyday/constant_steer_circle.ron",
    ] {
        let (scene, ticks) = run_ticks(path, 7.0);
        let (torque_off, speed_off, largest) = replay(&scene, &ticks);
        eprintln!(
            "{path}: hub torque off by {torque_off:e} N m (largest {largest} N m), shaft speeds by {speed_off:e} rad/s"
        );
        assert!(largest > 100.0, "{path}: the run drove its wheels");
        assert!(torque_off <= 1e-9 * largest, "{path}: {torque_off} N m");
        assert!(speed_off <= 1e-9, "{path}: {speed_off} rad/s");
    }
}

#[test]
fn the_driveline_driven_by_tire_torques_integrates_the_wheels() {
    let spec = tvdsim_fmu::read_driveline("OD").unwrap();
    let u = unpack(&FmuKind::Driveline(spec));
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.set_int("wheel_input", 1), OK);
    assert_eq!(f.start(0.0), OK);
    // 200 N m in, 1 N m held back on W1 only: the open differential splits the input evenly,
    // so W1 (held) turns slower than W2 and both speed up.
    assert_eq!(f.set("input_torque_nm", 200.0), OK);
    assert_eq!(f.set("w1_tire_torque_nm", -1.0), OK);
    for k in 0..100 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), OK, "{}", f.last_log());
    }
    let (w1, w2) = (f.get("w1_omega_radps"), f.get("w2_omega_radps"));
    assert!(w1 > 1.0 && w2 > w1, "{w1} {w2}");
    let (t1, t2) = (f.get("w1_hub_torque_nm"), f.get("w2_hub_torque_nm"));
    assert!(
        (t1 - t2).abs() < 1e-6 * t1.abs(),
        "the open differential's even split: {t1} {t2}"
    );
}

/// With `actuator_input` 1 the driveline takes each actuator's kinetic torque, carried as the
/// force of its law: the hub torques with the torques of a run's forces are those of the forces,
/// but for the last bits the law's division rounds.
#[test]
fn actuator_torque_commands_load_the_driveline_as_their_forces_do() {
    let (scene, ticks) = run_ticks("scenes/paper/actuation_ravtvd_5deg_b1.ron", 8.0);
    let law = Stepper::new(&scene)
        .unwrap()
        .car()
        .driveline
        .actuator(0)
        .unwrap()
        .law;
    let u = unpack(&FmuKind::Driveline(scene.driveline.clone()));
    let (by_force, by_torque) = (Fmu::new(&u).unwrap(), Fmu::new(&u).unwrap());
    assert_eq!(by_torque.set_int("actuator_input", 1), OK);
    assert_eq!(by_force.start(0.0), OK);
    assert_eq!(by_torque.start(0.0), OK);
    let (mut worst_nm, mut largest_nm) = (0.0_f64, 0.0_f64);
    for (k, tick) in ticks.iter().enumerate() {
        let t = k as f64 * scene.step_s;
        for f in [&by_force, &by_torque] {
            assert_eq!(f.set("input_torque_nm", tick.drive_torque_nm), OK);
            assert_eq!(f.set("w1_speed_radps", tick.end_speeds_radps[0]), OK);
            assert_eq!(f.set("w2_speed_radps", tick.end_speeds_radps[1]), OK);
        }
        for a in 0..2 {
            let name = format!("actuator{}", a + 1);
            let torque_nm = law.kinetic_torque_nm(tick.force_n[a]);
            assert_eq!(
                by_force.set(&format!("{name}_force_n"), tick.force_n[a]),
                OK
            );
            assert_eq!(
                by_torque.set(&format!("{name}_torque_command_nm"), torque_nm),
                OK
            );
        }
        assert_eq!(by_force.step(t, scene.step_s), OK);
        assert_eq!(
            by_torque.step(t, scene.step_s),
            OK,
            "{}",
            by_torque.last_log()
        );
        for w in ["w1_hub_torque_nm", "w2_hub_torque_nm"] {
            let (want, got) = (by_force.get(w), by_torque.get(w));
            worst_nm = worst_nm.max((got - want).abs());
            largest_nm = largest_nm.max(want.abs());
        }
    }
    assert!(
        largest_nm > 100.0,
        "the wheels carry torque: {largest_nm} N m"
    );
    assert!(worst_nm < 1e-9, "hub torques differ by {worst_nm} N m");
    // A torque beyond what the law gives at the largest force is refused by name.
    let t = ticks.len() as f64 * scene.step_s;
    assert_eq!(
        by_torque.set("actuator1_torque_command_nm", law.kinetic_torque_nm(1e6)),
        OK
    );
    assert_ne!(by_torque.step(t, scene.step_s), OK);
    assert!(
        by_torque.last_log().contains("actuator1_torque_command_nm"),
        "{}",
        by_torque.last_log()
    );
}
