//! The driveline's findings at run level, headless, with real physics: a failed driveline solve
//! ends the run as diverged, the driveline's energy balances over a run, and a slipping brake's
//! power is reported as the physics gives it.

use crate::alloc_count::allocations;
use tvdsim_engine::analysis::{RunResult, run_scene, summarize};
use tvdsim_engine::driveline::LinearLoad;
use tvdsim_engine::scene::{Outcome, Scene};
use tvdsim_engine::sim::{build_car, run_to_end};
use tvdsim_engine::study::paper_scene;
use tvdsim_engine::tire::ContactInput;

/// Root cause: each driveline step built its loads, stuck rows, KKT matrix (twice: the LU took a
/// copy), residual and report as fresh vectors, a few dozen allocations a tick (about 5 % of a
/// headless tick in callgrind, malloc and free). The per-tick work of the car outside rapier and
/// Bevy, a driveline step and each tire's predict and commit, must allocate nothing once the
/// network has been stepped: here with B1 slipping at 60 km/h and B2 stuck at times (both states
/// of the active-set search, one solve per pass).
#[test]
fn a_driveline_step_and_the_tires_allocate_nothing_once_warm() {
    let scene = short("rav_b1_no_steer", 1.0);
    let mut car = build_car(&scene).unwrap();
    let w_in = 60.0 / 3.6 / car.params.wheel_radius_m;
    car.driveline.set_rolling_speed(w_in);
    let n = car.driveline.network.shaft_count();
    let dt = 0.005;
    let input = ContactInput {
        fz_n: 4000.0,
        vx_mps: 16.7,
        vy_mps: 0.1,
        omega_radps: 16.7 / 0.3 * 1.02,
        effective_radius_m: 0.3,
        camber_rad: 0.01,
        friction_scale: 1.0,
    };
    let mut loads = vec![LinearLoad::default(); n];
    let mut tick = |car: &mut tvdsim_engine::vehicle::Car, k: usize| {
        // B1 slips hard; B2 alternates between open and a light press that sticks or slips
        car.driveline.set_actuator_force(0, 7200.0);
        car.driveline
            .set_actuator_force(1, if k % 7 < 3 { 0.0 } else { 50.0 });
        for (i, l) in loads.iter_mut().enumerate() {
            *l = LinearLoad {
                torque_nm: if i == car.driveline.drive.0 {
                    80.0
                } else {
                    -40.0
                },
                slope_nm_per_radps: -30.0,
            };
        }
        let report = car.driveline.step(&loads, dt);
        assert!(!report.solve_failed);
        let mut state = car.wheels[0].tire_state;
        let f = car.tire.predict(&state, &input, dt);
        let g = car.tire.commit(&mut state, &input, dt);
        assert!(f.fx_n.is_finite() && g.fx_n.is_finite() && f.dfx_domega != 0.0);
        car.wheels[0].tire_state = state;
    };
    for k in 0..50 {
        tick(&mut car, k);
    }
    let before = allocations();
    for k in 50..250 {
        tick(&mut car, k);
    }
    let made = allocations() - before;
    assert_eq!(made, 0, "200 warm ticks allocated {made} times");
}

fn short(name: &str, duration_s: f64) -> Scene {
    let mut s = paper_scene(name);
    s.duration_s = duration_s;
    s
}

/// Root cause: a KKT solve that failed returned zero accelerations and the run went on as if the
/// driveline had done nothing. Here the drive torque goes to a massless shaft that nothing
/// constrains (0 a = T has no solution): the first tick's solve fails and the run must stop there
/// as diverged, saying so, instead of running its 3 s with the torque silently lost.
#[test]
fn a_failed_driveline_solve_ends_the_run_as_diverged() {
    let scene = short("rav_b1_no_steer", 3.0);
    let mut car = build_car(&scene).unwrap();
    let d = &mut car.driveline;
    let dead = d.network.add_shaft("dead", 0.0);
    d.speeds_radps.push(0.0);
    d.drive = dead;
    let run = run_to_end(&scene, car, |_| {}, |_| {});
    let s = summarize(&scene, "Rav-TVD", &run.telemetry, &run.status, 0.0, None);
    assert_eq!(s.outcome, Outcome::Diverged, "{}", s.outcome_reason);
    assert!(
        s.outcome_reason.contains("driveline solve failed at t = "),
        "{}",
        s.outcome_reason
    );
    // the very first tick: the controller asks for full torque at standstill
    let t0 = -scene.maneuver.launch_s;
    let t_fail = s.driveline_solver.solve_failed_at_s.unwrap();
    assert!(t_fail < t0 + 0.01, "failed at {t_fail}, launch from {t0}");
    assert_eq!(s.diverged_at_s, Some(t_fail));
}

fn b1_run() -> RunResult {
    let mut s = short("rav_b1_no_steer", 4.0);
    s.output.sample_every_s = 0.01;
    run_scene(&s, |_| {}).unwrap()
}

/// Over the measured part of a run with B1 slipping, the drive energy in equals the tire work plus
/// the slip heat plus the change of the shafts' kinetic energy. Each step's power balance holds to
/// rounding (implicit Euler at the velocity level: the constraints do no work on mid-step speeds),
/// so the integral must too: within 1e-9 of the drive energy.
#[test]
fn the_drivelines_energy_balances_over_a_run_with_a_slipping_brake() {
    let r = b1_run();
    let e = &r.summary.driveline_energy;
    assert_eq!(e.actuators, ["B1".to_string(), "B2".to_string()]);
    assert!(e.drive_in_kj > 10.0, "{e:?}");
    assert!(e.tire_work_kj > 0.0 && e.slip_energy_kj[0] > 0.0, "{e:?}");
    assert_eq!(e.slip_energy_kj[1], 0.0, "B2 is open: {e:?}");
    let rhs =
        e.tire_work_kj + e.slip_energy_kj[0] + e.slip_energy_kj[1] + e.kinetic_energy_change_kj;
    assert!(
        (e.drive_in_kj - rhs).abs() <= 1e-9 * e.drive_in_kj,
        "drive in {} kJ, tire + slip + kinetic {} kJ",
        e.drive_in_kj,
        rhs
    );
    assert!((e.balance_residual_kj - (e.drive_in_kj - rhs)).abs() < 1e-12);
    assert_eq!(r.summary.driveline_solver.unsettled_steps, 0);
    assert_eq!(r.summary.driveline_solver.solve_failed_at_s, None);
}

/// B1 of configuration 2 brakes the small sun; driving straight at 60 km/h every member turns at
/// the carrier's speed, so it slips at about 53.8 rad/s under its 230 N m: about 12.4 kW, all the
/// time. The reported slip power must be the brake's torque times the small sun's speed, read here
/// from the sampled shaft speed, not from the reported number.
#[test]
fn brake_b1_of_configuration_2_reports_its_slip_power_at_60_kmh() {
    let r = b1_run();
    let ss = r.shaft_names.iter().position(|n| n == "b1").unwrap();
    let steady: Vec<_> = r.history.iter().filter(|s| s.t_s >= 1.0).collect();
    assert!(steady.len() > 200);
    for s in &steady {
        let a = &s.actuators[0];
        let expected = a.torque_nm * s.shafts_radps[ss];
        assert!(
            (a.slip_power_w - expected).abs() <= 2e-3 * expected,
            "t = {}: reported {} W, torque x speed {expected} W",
            s.t_s,
            a.slip_power_w
        );
        assert!((a.torque_nm - 230.0).abs() < 1e-6, "{}", a.torque_nm);
    }
    let speed_radps = steady.last().unwrap().speed_kmh / 3.6 / 0.31;
    let mean = r.summary.driveline_energy.mean_slip_power_w[0];
    // over 0..4 s, B1 is open for the first 0.2 s
    assert!(
        (mean - 230.0 * speed_radps * 3.8 / 4.0).abs() < 0.03 * mean,
        "mean {mean} W at {speed_radps} rad/s"
    );
    assert!(mean > 11_000.0 && mean < 13_000.0, "{mean} W");
}
