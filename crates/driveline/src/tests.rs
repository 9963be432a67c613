//! Tests of the network solver, the drivelines and the configuration analysis, with real numbers.

use nalgebra::{DMatrix, DVector};

use super::configs::{BrakeEffect, RavConfig, analyse, analyse_all};
use super::friction::{FrictionElement, FrictionLaw, SlipState};
use super::gearsets::RavRatios;
use super::layouts::{Driveline, DrivelineKind};
use super::network::{Constraint, Network};
use super::solve::{KktPath, LinearLoad};
use super::spec::{
    DrivelineSpec, OpenDiffParams, PAPER_WHEEL_INERTIA_KGM2, RavTvdParams, StcTvdParams,
};
use super::transfer::{actuator_transfer, step_with_wheels_held};

fn paper_rav() -> Driveline {
    DrivelineSpec::default()
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap()
}

fn idx(d: &Driveline, name: &str) -> usize {
    d.network.shaft_by_name(name).unwrap().0
}

/// The paper's equation (7), typed in here only to compare against what the general builder
/// assembled (order: in, w1, w2, b1, b2; F1, F2, F3).
fn paper_eq7() -> (DMatrix<f64>, DMatrix<f64>) {
    let (rr, rsl, rss) = (0.060, 0.040, 0.030);
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![0.18, 2.70, 2.70, 0.01, 0.01]));
    let g = DMatrix::from_row_slice(
        3,
        5,
        &[
            2.0,
            -1.0,
            -1.0,
            0.0,
            0.0, //
            rr,
            0.0,
            0.0,
            -rss,
            rss - rr, //
            -rr,
            -rsl,
            0.0,
            0.0,
            rsl + rr,
        ],
    );
    (m, g)
}

#[test]
fn rav_config2_network_is_the_papers_equation_7() {
    let d = paper_rav();
    let order: Vec<usize> = ["in", "w1", "w2", "b1", "b2"]
        .iter()
        .map(|n| idx(&d, n))
        .collect();
    let (m7, g7) = paper_eq7();
    let m = d.network.mass_matrix();
    let g = d.network.constraint_matrix();
    for (i, &oi) in order.iter().enumerate() {
        assert!((m[(oi, oi)] - m7[(i, i)]).abs() < 1e-15);
        for r in 0..3 {
            assert!(
                (g[(r, oi)] - g7[(r, i)]).abs() < 1e-15,
                "G[{r}][{i}]: {} vs paper {}",
                g[(r, oi)],
                g7[(r, i)]
            );
        }
    }
    // Solve the typed-in KKT system directly and compare with the general solver.
    let t7 = [20.0, -10.0, -10.0, -5.0, 0.0];
    let mut k = DMatrix::zeros(8, 8);
    k.view_mut((0, 0), (5, 5)).copy_from(&m7);
    k.view_mut((0, 5), (5, 3)).copy_from(&g7.transpose());
    k.view_mut((5, 0), (3, 5)).copy_from(&g7);
    let mut rhs = DVector::zeros(8);
    for i in 0..5 {
        rhs[i] = t7[i];
    }
    let x = k.lu().solve(&rhs).unwrap();
    let mut t = vec![0.0; 5];
    for (i, &oi) in order.iter().enumerate() {
        t[oi] = t7[i];
    }
    let (a, lambda) = d.network.solve_accelerations(&t);
    for (i, &oi) in order.iter().enumerate() {
        assert!((a[oi] - x[i]).abs() < 1e-9, "a_{i}: {} vs {}", a[oi], x[i]);
    }
    for r in 0..3 {
        assert!((lambda[r] - x[5 + r]).abs() < 1e-6);
    }
}

#[test]
fn constraint_drift_stays_at_rounding_level_over_a_million_steps() {
    let mut d = DrivelineSpec::default()
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap();
    d.set_rolling_speed(50.0);
    d.set_actuator_force(0, 3000.0);
    let n = d.network.shaft_count();
    let mut worst: f64 = 0.0;
    for k in 0..1_000_000 {
        let mut loads = vec![LinearLoad::default(); n];
        loads[d.input.0] = LinearLoad::constant(150.0 + 50.0 * (k as f64 * 1e-3).sin());
        for w in d.wheels {
            loads[w.0] = LinearLoad {
                torque_nm: -2.0 * d.speeds_radps[w.0],
                slope_nm_per_radps: -2.0,
            };
        }
        d.step(&loads, 1e-3);
        if k % 1000 == 0 {
            worst = worst.max(d.network.constraint_violation(&d.speeds_radps));
        }
    }
    assert!(worst < 1e-10, "constraint violation {worst}");
}

fn every_driveline() -> Vec<Driveline> {
    DrivelineKind::ALL
        .iter()
        .map(|&k| {
            DrivelineSpec::default_for(k)
                .build(PAPER_WHEEL_INERTIA_KGM2)
                .unwrap()
        })
        .collect()
}

#[test]
fn power_balances_every_step_for_every_driveline_slipping_and_stuck() {
    for mut d in every_driveline() {
        d.set_rolling_speed(30.0);
        let n = d.network.shaft_count();
        for k in 0..4000 {
            let t = k as f64 * 1e-3;
            // actuators cycle through open, slipping and (at low speed) stuck
            d.set_actuator_force(0, if t > 0.5 { 7200.0 } else { 0.0 });
            d.set_actuator_force(1, if t > 2.0 { 2000.0 } else { 0.0 });
            let mut loads = vec![LinearLoad::default(); n];
            loads[d.input.0] = LinearLoad::constant(40.0);
            loads[d.wheels[0].0] = LinearLoad {
                torque_nm: -30.0 - 5.0 * d.speeds_radps[d.wheels[0].0],
                slope_nm_per_radps: -5.0,
            };
            loads[d.wheels[1].0] = LinearLoad::constant(-60.0);
            let r = d.step(&loads, 1e-3).clone();
            let scale = 1.0 + r.external_power_w.abs() + r.friction_dissipation_w.abs();
            assert!(
                r.power_residual_w().abs() < 1e-9 * scale,
                "{}: t = {t}: residual {} W of {scale}",
                d.kind(),
                r.power_residual_w()
            );
            assert!(
                r.friction_dissipation_w >= -1e-9,
                "{}",
                r.friction_dissipation_w
            );
        }
    }
}

/// A single shaft with a brake to the housing: the plainest stick/slip case.
fn braked_flywheel(
    torque_nm: f64,
    force_n: f64,
    w0: f64,
    dt: f64,
    steps: usize,
) -> Vec<(f64, SlipState)> {
    let mut net = Network::default();
    let s = net.add_shaft("fly", 0.5);
    let mut b = FrictionElement::brake("B", s, FrictionLaw::paper_default());
    b.force_n = force_n;
    net.add_friction(b);
    let mut w = vec![w0];
    (0..steps)
        .map(|_| {
            net.step(&mut w, &[LinearLoad::constant(torque_nm)], dt);
            (w[0], net.friction[0].state)
        })
        .collect()
}

#[test]
fn a_brake_below_its_static_capacity_holds_exactly_and_never_chatters() {
    let law = FrictionLaw::paper_default();
    let cap_s = law.static_torque_nm(7200.0);
    assert!(
        (law.kinetic_torque_nm(7200.0) - 230.0).abs() < 1e-9,
        "paper: 7200 N -> 230 N m"
    );
    for dt in [1e-4, 1e-3, 1e-2] {
        // Spinning at 10 rad/s, braked with 230 N m against 100 N m of drive: decelerates, sticks,
        // then holds the 100 N m with zero speed at every later step.
        let run = braked_flywheel(100.0, 7200.0, 10.0, dt, (2.0 / dt) as usize);
        let first_stuck = run
            .iter()
            .position(|(_, s)| *s == SlipState::Stuck)
            .unwrap();
        // deceleration (230 - 100) / 0.5 = 260 rad/s^2 reaches zero in 10/260 s
        let t_stick = (first_stuck + 1) as f64 * dt;
        assert!(
            (t_stick - 10.0 / 260.0).abs() <= dt + 1e-12,
            "dt {dt}: stuck at {t_stick}"
        );
        for (w, s) in &run[first_stuck..] {
            assert_eq!(*s, SlipState::Stuck);
            assert!(w.abs() < 1e-12, "dt {dt}: w = {w}");
        }
    }
    // Above the static capacity it breaks away and slides at the kinetic torque.
    let run = braked_flywheel(cap_s + 10.0, 7200.0, 0.0, 1e-3, 1000);
    assert_eq!(run[0].1, SlipState::Forward);
    let accel = (run[999].0 - run[0].0) / 0.999;
    assert!(
        (accel - (cap_s + 10.0 - 230.0) / 0.5).abs() < 1e-6,
        "accel {accel}"
    );
    // Just below it, it holds.
    let run = braked_flywheel(cap_s - 1e-6, 7200.0, 0.0, 1e-3, 1000);
    assert!(run.iter().all(|(w, s)| *s == SlipState::Stuck && *w == 0.0));
}

#[test]
fn a_clutch_locks_two_shafts_and_the_locked_pair_shares_the_load() {
    let mut net = Network::default();
    let a = net.add_shaft("a", 1.0);
    let b = net.add_shaft("b", 3.0);
    let mut c = FrictionElement::clutch("C", a, b, FrictionLaw::paper_default());
    c.force_n = 7200.0;
    net.add_friction(c);
    let mut w = vec![20.0, 0.0];
    let mut states = Vec::new();
    for _ in 0..1000 {
        net.step(
            &mut w,
            &[LinearLoad::constant(40.0), LinearLoad::default()],
            1e-3,
        );
        states.push(net.friction[0].state);
    }
    assert_eq!(*states.last().unwrap(), SlipState::Stuck);
    let first = states.iter().position(|s| *s == SlipState::Stuck).unwrap();
    assert!(states[first..].iter().all(|s| *s == SlipState::Stuck));
    assert!((w[0] - w[1]).abs() < 1e-12);
    // locked: 40 N m accelerates 4 kg m^2 at 10 rad/s^2, the clutch passes 3/4 of it = 30 N m
    assert!(
        (net.friction[0].torque_nm - 30.0).abs() < 1e-9,
        "{}",
        net.friction[0].torque_nm
    );
}

#[test]
fn a_stiff_implicit_wheel_load_is_stable_at_1_khz() {
    // A tire-like slope of -2e4 N m s/rad on a 0.34 kg m^2 wheel: h |D| / J = 59, far beyond the
    // explicit limit of 2; the implicit step must settle on the equilibrium speed without ringing.
    let mut d = OpenDiffParams::default().build(0.3381).unwrap();
    let n = d.network.shaft_count();
    let target = 50.0;
    let mut prev_err = f64::INFINITY;
    for _ in 0..200 {
        let mut loads = vec![LinearLoad::default(); n];
        loads[d.input.0] = LinearLoad::constant(100.0);
        for wh in d.wheels {
            let w = d.speeds_radps[wh.0];
            loads[wh.0] = LinearLoad {
                torque_nm: -2e4 * (w - target),
                slope_nm_per_radps: -2e4,
            };
        }
        d.step(&loads, 1e-3);
        let err = (d.speeds_radps[d.wheels[0].0] - (target + 50.0 / 2e4)).abs();
        assert!(
            err.is_finite() && err <= prev_err + 1e-9,
            "ringing: {err} after {prev_err}"
        );
        prev_err = err;
    }
    assert!(prev_err < 1e-6);
    // and the network exposes the reduced inertia the vehicle needs for its own stability checks
    let j = d.network.reduced_inertia_kgm2(d.wheels[0].0);
    assert!(
        j > 0.3381 && j < 0.3381 + 0.18 + 1e-9,
        "reduced inertia {j}"
    );
}

#[test]
fn halving_the_step_converges_at_first_order() {
    // Spin-down of a Rav-TVD with speed-proportional wheel drag and one brake slipping.
    let run = |dt: f64| {
        let mut d = paper_rav();
        d.set_rolling_speed(40.0);
        d.set_actuator_force(0, 1500.0);
        let n = d.network.shaft_count();
        for _ in 0..(1.0 / dt).round() as usize {
            let mut loads = vec![LinearLoad::default(); n];
            for w in d.wheels {
                let s = d.speeds_radps[w.0];
                loads[w.0] = LinearLoad {
                    torque_nm: -3.0 * s,
                    slope_nm_per_radps: -3.0,
                };
            }
            d.step(&loads, dt);
        }
        d.speeds_radps[d.wheels[0].0] - d.speeds_radps[d.wheels[1].0]
    };
    let (a, b, c) = (run(4e-3), run(2e-3), run(1e-3));
    let ratio = (a - b) / (b - c);
    assert!(
        (ratio - 2.0).abs() < 0.2,
        "error ratio {ratio} ({a}, {b}, {c})"
    );
    assert!(
        ((b - c) / c).abs() < 0.01,
        "1 ms vs 2 ms differ by {}",
        (b - c) / c
    );
}

#[test]
fn open_differential_splits_torque_equally_and_solid_axle_locks_the_wheels() {
    for kind in [DrivelineKind::OpenDiff, DrivelineKind::SolidAxle] {
        let mut d = DrivelineSpec::default_for(kind)
            .build(PAPER_WHEEL_INERTIA_KGM2)
            .unwrap();
        let n = d.network.shaft_count();
        // hold the wheels near different speeds with stiff speed-controlling loads
        let targets = [30.0, 34.0];
        let mut r = None;
        for _ in 0..3000 {
            let mut loads = vec![LinearLoad::default(); n];
            loads[d.input.0] = LinearLoad::constant(100.0);
            for (wh, tgt) in d.wheels.iter().zip(targets) {
                let w = d.speeds_radps[wh.0];
                loads[wh.0] = LinearLoad {
                    torque_nm: -1e3 * (w - tgt),
                    slope_nm_per_radps: -1e3,
                };
            }
            r = Some(d.step(&loads, 1e-3).clone());
        }
        let r = r.unwrap();
        let (t1, t2) = (
            -r.applied_torque_nm[d.wheels[0].0],
            -r.applied_torque_nm[d.wheels[1].0],
        );
        let (w1, w2) = (d.speeds_radps[d.wheels[0].0], d.speeds_radps[d.wheels[1].0]);
        match kind {
            DrivelineKind::OpenDiff => {
                assert!(
                    (t1 - 50.0).abs() < 1e-6 && (t2 - 50.0).abs() < 1e-6,
                    "{t1} {t2}"
                );
                assert!((w2 - w1 - 4.0).abs() < 0.2, "{w1} {w2}");
            }
            _ => {
                assert!((w1 - w2).abs() < 1e-12);
                assert!(
                    (t1 + t2 - 100.0).abs() < 1e-6 && (t1 - t2) > 1000.0,
                    "{t1} {t2}"
                );
            }
        }
    }
}

#[test]
fn rav_lever_transfer_matches_the_network_derivation_for_all_twelve_configs() {
    let ratios = RavRatios::PAPER;
    for a in analyse_all(&ratios) {
        let d = RavTvdParams {
            config: a.config.no,
            ..RavTvdParams::default()
        }
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap();
        for b in 0..2 {
            let lever = a.brakes[b].torque_transfer;
            let net = actuator_transfer(&d, b);
            assert!(
                (lever - net).abs() < 1e-9,
                "config {} B{}: {lever} vs {net}",
                a.config.no,
                b + 1
            );
            // the sign of the transfer is the brake's effect on W1
            assert_eq!(lever > 0.0, a.brakes[b].effect == BrakeEffect::Faster);
        }
    }
    // Configuration 2 moves +/-0.4 N m per N m: symmetric, the reason it was built.
    let c2 = analyse(RavConfig::table1(2).unwrap(), &ratios);
    assert!((c2.brakes[0].torque_transfer - 0.4).abs() < 1e-12);
    assert!((c2.brakes[1].torque_transfer + 0.4).abs() < 1e-12);
}

#[test]
fn the_dynamic_solver_moves_the_quasi_static_torque_for_every_tvd() {
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        for act in 0..2 {
            let mut d = DrivelineSpec::default_for(kind)
                .build(PAPER_WHEEL_INERTIA_KGM2)
                .unwrap();
            d.set_rolling_speed(40.0);
            d.set_actuator_force(act, 3600.0);
            let expected = actuator_transfer(&d, act);
            let r = step_with_wheels_held(&mut d);
            let f = d.actuator(act).unwrap();
            assert!(
                matches!(f.state, SlipState::Forward | SlipState::Backward),
                "{kind} {act}: {:?}",
                f.state
            );
            let t_act = f.torque_nm.abs();
            let dt = -r.applied_torque_nm[d.wheels[0].0] + r.applied_torque_nm[d.wheels[1].0];
            assert!(
                (dt - expected * t_act).abs() < 1e-3 * t_act,
                "{kind} actuator {act}: moved {dt} N m, quasi-static {expected} x {t_act}"
            );
            // actuator 1 makes W1 faster (more torque to W1), actuator 2 slower
            assert_eq!(
                expected > 0.0,
                act == 0,
                "{kind} actuator {act}: {expected}"
            );
        }
    }
}

#[test]
fn table1_verdicts_come_from_the_lever_and_do_not_depend_on_valid_ratios() {
    let base: Vec<bool> = analyse_all(&RavRatios::PAPER)
        .iter()
        .map(|a| a.feasible)
        .collect();
    // The digest: configuration 2 is a TVD, B1 makes W1 faster and B2 slower.
    let c2 = analyse(RavConfig::table1(2).unwrap(), &RavRatios::PAPER);
    assert!(c2.feasible);
    assert_eq!(c2.brakes[0].effect, BrakeEffect::Faster);
    assert_eq!(c2.brakes[1].effect, BrakeEffect::Slower);
    assert!(
        base.iter().any(|f| !f),
        "some arrangements must fail: {base:?}"
    );
    for (i_sl, i_ss) in [(1.1, 1.2), (1.5, 2.0), (2.0, 5.0), (3.0, 3.1)] {
        let r = RavRatios::new(i_sl, i_ss).unwrap();
        let v: Vec<bool> = analyse_all(&r).iter().map(|a| a.feasible).collect();
        assert_eq!(v, base, "ratios {i_sl}, {i_ss}");
    }
}

#[test]
fn impossible_ratios_and_configurations_are_refused_with_the_value_named() {
    let e = RavRatios::new(2.0, 1.5).unwrap_err();
    assert_eq!(e.field, "i_ss");
    assert!(e.to_string().contains("1.5") && e.allowed.contains("i_ss > i_sl"));
    assert_eq!(RavRatios::new(0.9, 2.0).unwrap_err().field, "i_sl");
    assert_eq!(RavRatios::new(f64::NAN, 2.0).unwrap_err().field, "i_sl");
    assert!(RavConfig::table1(0).is_err() && RavConfig::table1(13).is_err());
    let e = OpenDiffParams::default().build(-1.0).unwrap_err();
    assert_eq!(e.field, "wheel_inertia_kgm2");
    let bad = RavTvdParams {
        config: 13,
        ..RavTvdParams::default()
    };
    assert_eq!(
        bad.build(PAPER_WHEEL_INERTIA_KGM2).unwrap_err().field,
        "config"
    );
    let bad = RavTvdParams {
        ring_radius_m: f64::INFINITY,
        ..RavTvdParams::default()
    };
    assert!(bad.build(PAPER_WHEEL_INERTIA_KGM2).is_err());
}

/// Root cause: after its pass limit the stick/slip search took the last pass's solution without a
/// word. A flywheel at 0.01 rad/s under a 230 N m brake needs two passes: the first (sliding)
/// would drive it backwards through the brake, the second sticks it. Cut to one pass, the step
/// must say it did not settle; with the normal limit it settles in two and says nothing.
#[test]
fn a_stick_slip_search_cut_short_by_its_pass_limit_is_flagged_unsettled() {
    let run = |max_passes: usize| {
        let mut net = Network::default();
        let s = net.add_shaft("fly", 0.5);
        let mut b = FrictionElement::brake("B", s, FrictionLaw::paper_default());
        b.force_n = 7200.0;
        net.add_friction(b);
        let mut w = vec![0.01];
        let r = net.step_with_pass_limit(&mut w, &[LinearLoad::constant(100.0)], 1e-3, max_passes);
        (r, w[0])
    };
    let (cut, w_cut) = run(1);
    assert!(cut.unsettled, "{cut:?}");
    assert!(!cut.solve_failed);
    assert_eq!(cut.friction_passes, 1);
    // what the unsettled step accepted: the brake turned the shaft backwards, 0.01 - 0.26 rad/s
    assert!(
        (w_cut - (0.01 - 1e-3 * (230.0 - 100.0) / 0.5)).abs() < 1e-12,
        "{w_cut}"
    );
    let (full, w_full) = run(super::solve::MAX_FRICTION_PASSES);
    assert!(!full.unsettled && !full.solve_failed, "{full:?}");
    assert_eq!(full.friction_passes, 2);
    assert_eq!(w_full, 0.0);
}

/// Root cause: a KKT system with no solution fell through LU and the SVD fallback and came back
/// as a least-squares "solution" (or zeros) with no flag. A massless shaft that nothing
/// constrains, under a torque, makes the matrix singular AND inconsistent (0 a = T): the step must
/// report a failed solve and keep the speeds. A singular but consistent system (two copies of one
/// rigid coupling) is no failure: the SVD's minimum-norm multipliers give the unique motion.
#[test]
fn a_singular_inconsistent_kkt_system_is_reported_as_a_failed_solve() {
    let mut net = Network::default();
    net.add_shaft("massless", 0.0);
    let mut w = vec![3.0];
    let r = net.step(&mut w, &[LinearLoad::constant(10.0)], 1e-3);
    assert!(r.solve_failed, "{r:?}");
    assert_eq!(r.accel, vec![0.0]);
    assert_eq!(w, vec![3.0]);

    let mut net = Network::default();
    let a = net.add_shaft("a", 1.0);
    let b = net.add_shaft("b", 3.0);
    net.add_constraint(Constraint::rigid("one", a, b));
    net.add_constraint(Constraint::rigid("the same again", a, b));
    let mut w = vec![0.0, 0.0];
    let loads = [LinearLoad::constant(8.0), LinearLoad::default()];
    let r = net.step(&mut w, &loads, 1e-3);
    assert!(!r.solve_failed && !r.unsettled, "{r:?}");
    for a in &r.accel {
        assert!((a - 8.0 / 4.0).abs() < 1e-9, "{:?}", r.accel);
    }

    // a non-finite load is a failed solve too, not a hang in the SVD or a NaN speed
    let mut net = Network::default();
    net.add_shaft("s", 1.0);
    let mut w = vec![1.0];
    let r = net.step(&mut w, &[LinearLoad::constant(f64::NAN)], 1e-3);
    assert!(r.solve_failed);
    assert_eq!(w, vec![1.0]);
}

/// Root cause: the STC-TVD's default (4:1 sets, PG2 with its ring on the carrier) moved +4 / -5
/// N m per N m of brake torque against the SPC-TVD's +1 / -1, so "equal actuator force" compared
/// sizes. The sizing rule (stc_tvd.rs): equal transfer per N m of actuator torque as close as a
/// braked sun allows; a braked sun moves z = R_r / R_s, so the closest physical set is the smallest
/// buildable z, on both sides alike.
#[test]
fn stc_and_spc_defaults_move_like_torque_per_newton_metre_of_actuator_torque() {
    let build = |k| {
        DrivelineSpec::default_for(k)
            .build(PAPER_WHEEL_INERTIA_KGM2)
            .unwrap()
    };
    let (spc, stc) = (build(DrivelineKind::SpcTvd), build(DrivelineKind::StcTvd));
    let spc_t = [actuator_transfer(&spc, 0), actuator_transfer(&spc, 1)];
    let stc_t = [actuator_transfer(&stc, 0), actuator_transfer(&stc, 1)];
    // both symmetric: the two actuators move the same torque in opposite directions
    assert!((spc_t[0] + spc_t[1]).abs() < 1e-9, "SPC {spc_t:?}");
    assert!((stc_t[0] + stc_t[1]).abs() < 1e-9, "STC {stc_t:?}");
    assert!(stc_t[0] > 0.0 && spc_t[0] > 0.0);
    // the STC-TVD's transfer exceeds the SPC-TVD's by no more than the physical limit on z forces
    let z_min = StcTvdParams::MIN_PHYSICAL_RING_SUN_RATIO;
    assert!(
        stc_t[0] - spc_t[0] <= (z_min - 1.0) + 1e-9,
        "STC {stc_t:?} vs SPC {spc_t:?}"
    );
    // and a braked sun moves exactly z: no smaller z would be buildable
    for z in [1.5, 2.0, 4.0] {
        let d = StcTvdParams {
            ring_sun_ratio: z,
            ..StcTvdParams::default()
        }
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap();
        assert!((actuator_transfer(&d, 0) - z).abs() < 1e-9, "z {z}");
        assert!((actuator_transfer(&d, 1) + z).abs() < 1e-9, "z {z}");
    }
}

/// Root cause: the paper's 1 kg m^2 powertrain inertia sat on the propshaft ahead of the 3.9
/// final drive, so the carrier saw 3.9^2 = 15.2 kg m^2 of it. It belongs at the differential input
/// (the paper's eq. 7 has I_in there and no final drive): the carrier's reduced inertia grows by
/// exactly 1 kg m^2, and the carrier shaft itself carries 1 kg m^2 plus its own 0.18.
#[test]
fn the_powertrain_inertia_adds_one_kgm2_at_the_carrier_not_fifteen() {
    for kind in DrivelineKind::ALL {
        let bare = DrivelineSpec::default_for(kind).build(0.3381).unwrap();
        let own = bare.network.shafts[bare.input.0].inertia_kgm2;
        let before = bare.network.reduced_inertia_kgm2(bare.input.0);
        let d = bare.with_powertrain(1.0, 3.9).unwrap();
        let after = d.network.reduced_inertia_kgm2(d.input.0);
        assert!(
            (after - before - 1.0).abs() < 1e-9,
            "{kind}: carrier reduced inertia {before} -> {after} kg m^2"
        );
        let carrier = d.network.shafts[d.input.0].inertia_kgm2;
        assert!((carrier - (own + 1.0)).abs() < 1e-12, "{kind}: {carrier}");
        // drive torque still enters at the propshaft, through the final drive
        assert_ne!(d.drive, d.input);
        let mut w = d.speeds_radps.clone();
        let mut net = d.network.clone();
        let mut loads = vec![LinearLoad::default(); net.shaft_count()];
        loads[d.drive.0] = LinearLoad::constant(10.0);
        let r = net.step(&mut w, &loads, 1e-3);
        assert!(!r.solve_failed);
        assert!(
            (r.accel[d.input.0] - 39.0 / after).abs() < 1e-6 * r.accel[d.input.0],
            "{kind}: {} vs {}",
            r.accel[d.input.0],
            39.0 / after
        );
    }
}

/// The slip power of each element is its torque times its mid-step relative speed, >= 0, and the
/// elements' powers sum to the step's dissipation: B1 of configuration 2 at 60 km/h (53.8 rad/s
/// wheels) under 7200 N slips at the small sun's speed and makes about 230 N m x 53.8 rad/s.
#[test]
fn each_friction_elements_slip_power_is_its_torque_times_its_slip_speed() {
    let mut d = paper_rav();
    let w_wheel = 60.0 / 3.6 / 0.31;
    d.set_rolling_speed(w_wheel);
    d.set_actuator_force(0, 7200.0);
    let n = d.network.shaft_count();
    let b1 = d.actuators[0].friction;
    let ss = idx(&d, "b1");
    let mut loads = vec![LinearLoad::default(); n];
    for wh in d.wheels {
        loads[wh.0] = LinearLoad {
            torque_nm: -1e5 * (d.speeds_radps[wh.0] - w_wheel),
            slope_nm_per_radps: -1e5,
        };
    }
    loads[d.input.0] = LinearLoad::constant(300.0);
    let w_before = d.speeds_radps[ss];
    let r = d.step(&loads, 1e-3).clone();
    let w_mid = 0.5 * (w_before + d.speeds_radps[ss]);
    let torque = d.network.friction[b1].torque_nm;
    assert!((torque - 230.0).abs() < 1e-9, "{torque}");
    let p = r.friction_power_w[b1];
    assert!(
        (p - torque * w_mid).abs() < 1e-9 * p,
        "{p} vs {}",
        torque * w_mid
    );
    assert!(
        p > 0.95 * 230.0 * w_wheel && p < 1.05 * 230.0 * w_wheel,
        "{p} W"
    );
    let sum: f64 = r.friction_power_w.iter().sum();
    assert!((sum - r.friction_dissipation_w).abs() < 1e-9 * sum);
}

/// Every driveline as the car builds it: the powertrain on the carrier behind a massless
/// propshaft (final drive 3.9), and the two front wheels as shafts no row touches.
fn every_driveline_as_in_the_car() -> Vec<Driveline> {
    every_driveline()
        .into_iter()
        .map(|d| {
            let mut d = d.with_powertrain(1.0, 3.9).unwrap();
            d.add_free_shaft("fl", PAPER_WHEEL_INERTIA_KGM2).unwrap();
            d.add_free_shaft("fr", PAPER_WHEEL_INERTIA_KGM2).unwrap();
            d
        })
        .collect()
}

/// Every driveline as the car builds it, at four rolling speeds from standstill to speed, with
/// tire-like load slopes and a drive torque of `80 case + drive_offset_nm`, in every stuck set of
/// its friction elements: `f(driveline, rolling speed, shaft speeds, loads, stuck set)`.
fn each_kkt_case(
    drive_offset_nm: f64,
    mut f: impl FnMut(&mut Driveline, f64, &[f64], &[LinearLoad], &[usize]),
) {
    for mut d in every_driveline_as_in_the_car() {
        let n = d.network.shaft_count();
        let elements = d.network.friction.len();
        for (case, w_in) in [0.0, 3.0, 40.0, 150.0].into_iter().enumerate() {
            d.set_rolling_speed(w_in);
            let w = d.speeds_radps.clone();
            let mut loads = vec![LinearLoad::default(); n];
            loads[d.drive.0] = LinearLoad::constant(80.0 * case as f64 + drive_offset_nm);
            for (j, wh) in d.wheels.into_iter().enumerate() {
                loads[wh.0] = LinearLoad {
                    torque_nm: -30.0 - (5.0 + j as f64) * w[wh.0],
                    slope_nm_per_radps: -2e3 * case as f64,
                };
            }
            for set in 0..1usize << elements {
                let stuck: Vec<usize> = (0..elements).filter(|e| set >> e & 1 == 1).collect();
                f(&mut d, w_in, &w, &loads, &stuck);
            }
        }
    }
}

/// Pulses of brake force at time `t` (s) that lock an actuator at low slip and let it go again:
/// the two actuators' forces (N), for the stepping tests that follow the stuck set.
fn pulsed_actuator_forces_n(t: f64) -> (f64, f64) {
    let f0 = if (t * 2.0).fract() < 0.5 { 9000.0 } else { 0.0 };
    let f1 = if (t * 1.3).fract() < 0.3 { 6000.0 } else { 0.0 };
    (f0, f1)
}

/// Tick `k` (of 5 ms) of the pulsed scenario: every driveline in `ds` gets the tick's
/// [`pulsed_actuator_forces_n`], and the tick's time and [`pulsed_loads`] (of the first) come
/// back.
fn pulse(ds: &mut [&mut Driveline], k: usize) -> (f64, Vec<LinearLoad>) {
    let t = k as f64 * 5e-3;
    let (f0, f1) = pulsed_actuator_forces_n(t);
    for d in ds.iter_mut() {
        d.set_actuator_force(0, f0);
        d.set_actuator_force(1, f1);
    }
    (t, pulsed_loads(ds[0], t))
}

/// The loads beside [`pulsed_actuator_forces_n`]: a drive torque swinging with time and tire-like
/// wheel loads (drag growing with speed, a steep slope, a side-to-side difference).
fn pulsed_loads(d: &Driveline, t: f64) -> Vec<LinearLoad> {
    let mut loads = vec![LinearLoad::default(); d.network.shaft_count()];
    loads[d.drive.0] = LinearLoad::constant(60.0 * (t * 0.7).sin());
    for (j, wh) in d.wheels.into_iter().enumerate() {
        let w = d.speeds_radps[wh.0];
        loads[wh.0] = LinearLoad {
            torque_nm: -(20.0 + 10.0 * j as f64) * w.signum() - 2.0 * w,
            slope_nm_per_radps: -300.0,
        };
    }
    loads
}

/// The structured LU's KKT solution (the full system, not the reduced one) equals the dense LU
/// port's (the solver as it was, itself
/// nalgebra's LU bit for bit) exactly, to the last bit (tolerance 0), for every driveline, every
/// stuck set of its actuators (open or sliding elements differ only in the load vector) and loads
/// from standstill to speed, with tire-like slopes. The all-stuck TVDs are singular, so the SVD
/// fallback is compared too.
#[test]
fn the_structured_lu_kkt_solve_equals_the_dense_lu_for_every_driveline_and_stuck_set() {
    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    let mut compared = 0;
    each_kkt_case(0.0, |d, w_in, w, loads, stuck| {
        let dense = d
            .network
            .kkt_solution(w, loads, stuck, 5e-3, KktPath::DenseLu);
        let dense = (dense.0, dense.1);
        let structured = d
            .network
            .kkt_solution(w, loads, stuck, 5e-3, KktPath::FullLu);
        let structured = (structured.0, structured.1);
        assert_eq!(structured.1, dense.1, "{} {stuck:?}: failed", d.kind());
        assert!(!dense.1, "{} {stuck:?}: no solution", d.kind());
        assert_eq!(
            bits(&structured.0),
            bits(&dense.0),
            "{} at {w_in} rad/s, stuck {stuck:?}: {:?} vs {:?}",
            d.kind(),
            structured.0,
            dense.0
        );
        compared += 1;
    });
    // 5 drivelines x 4 speeds; SA and OD one stuck set each, the three TVDs four
    assert_eq!(compared, 4 * (1 + 1 + 4 * 3));
}

/// The structure a solve works on (which entries of the KKT matrix can be nonzero) depends on
/// the stuck set, which changes within a step and from step to step, while the buffers holding it
/// are reused. Stepped by the full structured LU in lockstep with a copy that solves by the dense
/// LU alone, through every
/// driveline's brakes and clutches opening, slipping, locking and breaking away, every step's
/// speeds and report must agree bit for bit; the scenario is checked to change the stuck set, in
/// both directions, many times.
#[test]
fn reused_solver_buffers_follow_every_change_of_the_stuck_set() {
    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    for mut d in every_driveline_as_in_the_car() {
        d.network.use_full_lu_only();
        let mut oracle = d.clone();
        oracle.network.use_dense_lu_only();
        d.set_rolling_speed(5.0);
        oracle.set_rolling_speed(5.0);
        let (mut grew, mut shrank) = (0, 0);
        let mut last_stuck = 0;
        for k in 0..3000 {
            let (t, loads) = pulse(&mut [&mut d, &mut oracle], k);
            let r = d.step(&loads, 5e-3).clone();
            let o = oracle.step(&loads, 5e-3).clone();
            assert_eq!(
                bits(&d.speeds_radps),
                bits(&oracle.speeds_radps),
                "{} t={t}",
                d.kind()
            );
            assert_eq!(bits(&r.accel), bits(&o.accel));
            assert_eq!(bits(&r.constraint_forces), bits(&o.constraint_forces));
            assert_eq!(bits(&r.friction_power_w), bits(&o.friction_power_w));
            assert_eq!(
                (r.friction_passes, r.unsettled, r.solve_failed),
                (o.friction_passes, o.unsettled, o.solve_failed)
            );
            let stuck = d
                .network
                .friction
                .iter()
                .filter(|f| f.state == SlipState::Stuck)
                .count();
            grew += usize::from(stuck > last_stuck);
            shrank += usize::from(stuck < last_stuck);
            last_stuck = stuck;
        }
        if d.kind().has_actuators() {
            assert!(
                grew >= 10 && shrank >= 10,
                "{}: the stuck set grew {grew} and shrank {shrank} times",
                d.kind()
            );
        }
    }
}

/// How far the reduced (Schur complement) solve may be from the dense LU: relative to the
/// largest entry of the solution, 1e-11. The two differ by rounding alone, a few 1e-16 per
/// operation over some tens of operations on entries of similar size (inertias 0.01..3 kg m^2,
/// gear coefficients 0.03..4); 1e-11 leaves room for the conditioning of the all-stuck cases
/// and is far below anything physical (1e-11 of a 1000 N m torque).
const REDUCED_SOLVE_TOLERANCE: f64 = 1e-11;

/// Whether `x` agrees with the oracle `y` to [`REDUCED_SOLVE_TOLERANCE`]; the largest
/// relative difference.
fn relative_gap(x: &[f64], y: &[f64]) -> f64 {
    let scale = y.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
    x.iter()
        .zip(y)
        .fold(0.0_f64, |a, (p, q)| a.max((p - q).abs() / scale))
}

/// The reduced solve (the shafts with inertia eliminated, what a step tries first) agrees with
/// the dense LU for every driveline as the car builds it, every stuck set and loads from
/// standstill to speed, to [`REDUCED_SOLVE_TOLERANCE`]; and it is the reduced system that
/// answered whenever nothing is stuck (with elements stuck its residual may miss the rounding
/// level it must meet, and the full LU answers).
#[test]
fn the_reduced_kkt_solve_matches_the_dense_lu_for_every_driveline_and_stuck_set() {
    let (mut reduced_count, mut fallback_count, mut worst) = (0, 0, 0.0_f64);
    each_kkt_case(5.0, |d, w_in, w, loads, stuck| {
        let (dense, dense_failed, _) =
            d.network
                .kkt_solution(w, loads, stuck, 5e-3, KktPath::DenseLu);
        let (x, failed, reduced) = d
            .network
            .kkt_solution(w, loads, stuck, 5e-3, KktPath::Default);
        assert!(!failed && !dense_failed, "{} {stuck:?}", d.kind());
        let gap = relative_gap(&x, &dense);
        assert!(
            gap <= REDUCED_SOLVE_TOLERANCE,
            "{} at {w_in} rad/s, stuck {stuck:?}: {gap:e}\n{x:?}\n{dense:?}",
            d.kind()
        );
        worst = worst.max(gap);
        if reduced {
            reduced_count += 1;
        } else {
            assert!(
                !stuck.is_empty(),
                "{} {stuck:?}: the reduced system did not answer",
                d.kind()
            );
            fallback_count += 1;
        }
    });
    // 56 solves, 20 of them with nothing stuck, which the reduced system must answer
    assert!(
        reduced_count >= 20,
        "{reduced_count} reduced, {fallback_count} fell back"
    );
    eprintln!("reduced {reduced_count}, fell back {fallback_count}, worst gap {worst:e}");
}

/// The reduced system's shape (how many multipliers, which rows touch which shaft) follows the
/// stuck set, which changes within a step and from step to step while its buffers are reused.
/// Stepping every driveline through its actuators opening, slipping, locking and breaking away,
/// each step's first solve, by the reused buffers as a step does it, agrees with a dense LU of
/// the same system to [`REDUCED_SOLVE_TOLERANCE`], and the reduced system answered at changes of
/// the stuck set.
#[test]
fn the_reduced_solve_follows_every_change_of_the_stuck_set() {
    for mut d in every_driveline_as_in_the_car() {
        d.set_rolling_speed(5.0);
        let (mut changes, mut reduced_at_a_change) = (0, 0);
        let mut last: Vec<usize> = Vec::new();
        for k in 0..3000 {
            let (t, loads) = pulse(&mut [&mut d], k);
            let stuck: Vec<usize> = (0..d.network.friction.len())
                .filter(|&e| d.network.friction[e].state == SlipState::Stuck)
                .collect();
            let w = d.speeds_radps.clone();
            let (x, _, reduced) =
                d.network
                    .kkt_solution(&w, &loads, &stuck, 5e-3, KktPath::Default);
            let (dense, _, _) = d
                .network
                .kkt_solution(&w, &loads, &stuck, 5e-3, KktPath::DenseLu);
            let gap = relative_gap(&x, &dense);
            assert!(
                gap <= REDUCED_SOLVE_TOLERANCE,
                "{} t={t} stuck {stuck:?}: {gap:e}",
                d.kind()
            );
            if stuck != last {
                changes += 1;
                reduced_at_a_change += usize::from(reduced);
            }
            last = stuck;
            d.step(&loads, 5e-3);
        }
        if d.kind().has_actuators() {
            assert!(
                changes >= 20 && reduced_at_a_change >= 10,
                "{}: {changes} changes of the stuck set, {reduced_at_a_change} solved reduced",
                d.kind()
            );
        }
    }
}

/// The bits of every number of a step's report and of the speeds after it.
fn step_bits(d: &Driveline) -> Vec<u64> {
    let r = &d.last_step;
    let scalars = [
        r.external_power_w,
        r.kinetic_energy_rate_w,
        r.friction_dissipation_w,
    ];
    let flags = [
        r.friction_passes as u64,
        u64::from(r.unsettled),
        u64::from(r.solve_failed),
    ];
    d.speeds_radps
        .iter()
        .chain(&r.accel)
        .chain(&r.constraint_forces)
        .chain(&r.applied_torque_nm)
        .chain(&r.friction_power_w)
        .chain(&r.shaft_power_w)
        .chain(&scalars)
        .map(|v| v.to_bits())
        .chain(flags)
        .collect()
}

/// The reduced solve on H and G held apart (what a step does) gives the reduced solve on the
/// dense matrix (the solver as it was) exactly, to the last bit: the same solution, the same
/// failure flag and the same decision to take the reduced answer or fall back to the full LU,
/// for every driveline as the car builds it, every stuck set, loads from standstill to speed, two
/// drive torques and two steps. Both outcomes of the residual test are checked to occur, so the
/// fallback decision is compared, not only the reduced answer.
#[test]
fn the_sparse_reduced_solve_equals_the_dense_one_bit_for_bit_for_every_driveline_and_stuck_set() {
    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    let (mut reduced_count, mut fallback_count) = (0, 0);
    for offset_nm in [0.0, 5.0] {
        each_kkt_case(offset_nm, |d, w_in, w, loads, stuck| {
            for dt_s in [5e-3, 1e-3] {
                let (x, failed, reduced) =
                    d.network
                        .kkt_solution(w, loads, stuck, dt_s, KktPath::Default);
                let (dense, dense_failed, dense_reduced) =
                    d.network
                        .kkt_solution(w, loads, stuck, dt_s, KktPath::DenseSchur);
                assert_eq!(
                    (failed, reduced),
                    (dense_failed, dense_reduced),
                    "{} at {w_in} rad/s, stuck {stuck:?}, step {dt_s}: (failed, reduced)",
                    d.kind()
                );
                assert_eq!(
                    bits(&x),
                    bits(&dense),
                    "{} at {w_in} rad/s, stuck {stuck:?}, step {dt_s}: {x:?} vs {dense:?}",
                    d.kind()
                );
                if reduced {
                    reduced_count += 1;
                } else {
                    fallback_count += 1;
                }
            }
        });
    }
    assert!(
        reduced_count >= 40 && fallback_count >= 4,
        "{reduced_count} reduced, {fallback_count} fell back"
    );
}

/// A step by the sparse reduced solve equals a step by the dense one (the solver as it was) bit
/// for bit, speeds and every number of the report, through every driveline's brakes and
/// clutches opening, slipping, locking and breaking away (the stuck set, and with it the shape
/// of G, changes within steps and from step to step while the buffers are reused).
#[test]
fn a_step_by_the_sparse_reduced_solve_equals_the_dense_one_through_stuck_set_changes() {
    step_beside_oracle(|n| n.use_dense_schur());
}

/// Steps every driveline as the car builds it and a copy of it (`oracle` chooses the copy's
/// solve path) side by side through 3000 pulsed steps from 5 rad/s ([`pulse`]): after each the
/// speeds, every number of the report and the friction states must be the same to the bit, and
/// a driveline with actuators must have changed its stuck set at least 20 times. Returns each
/// driveline with its copy and the active-set passes it took, for the caller's own checks.
fn step_beside_oracle(oracle: impl Fn(&mut Network)) -> Vec<(Driveline, Driveline, usize)> {
    let states = |d: &Driveline| {
        d.network
            .friction
            .iter()
            .map(|f| f.state)
            .collect::<Vec<_>>()
    };
    let mut out = Vec::new();
    for mut d in every_driveline_as_in_the_car() {
        let mut copy = d.clone();
        oracle(&mut copy.network);
        d.set_rolling_speed(5.0);
        copy.set_rolling_speed(5.0);
        let mut changes = 0;
        let mut last_stuck = Vec::new();
        let mut passes = 0;
        for k in 0..3000 {
            let (t, loads) = pulse(&mut [&mut d, &mut copy], k);
            d.step(&loads, 5e-3);
            copy.step(&loads, 5e-3);
            assert_eq!(step_bits(&d), step_bits(&copy), "{} t={t}", d.kind());
            let stuck = states(&d);
            assert_eq!(stuck, states(&copy), "{} t={t}", d.kind());
            changes += usize::from(stuck != last_stuck);
            last_stuck = stuck;
            passes += d.last_step.friction_passes;
        }
        if d.kind().has_actuators() {
            assert!(changes >= 20, "{}: {changes} changes", d.kind());
        }
        out.push((d, copy, passes));
    }
    out
}

/// One KKT solve by the small step's fixed-size path equals the general solve (the solver as it
/// was, reduced system first on H and G held apart) bit for bit, and takes the same decision to
/// answer or to leave the solve to the full LU, for every driveline as the car builds it, every
/// stuck set, loads from standstill to speed, two drive torques and two steps. Both outcomes
/// are checked to occur.
#[test]
fn the_small_kkt_solve_equals_the_general_one_bit_for_bit_for_every_driveline_and_stuck_set() {
    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    let (mut answered, mut left) = (0, 0);
    for offset_nm in [0.0, 5.0] {
        each_kkt_case(offset_nm, |d, w_in, w, loads, stuck| {
            for dt_s in [5e-3, 1e-3] {
                let (general, failed, reduced) =
                    d.network
                        .kkt_solution(w, loads, stuck, dt_s, KktPath::Default);
                let small = d.network.small_kkt_solution(w, loads, stuck, dt_s);
                let case = format!("{} at {w_in} rad/s, stuck {stuck:?}, step {dt_s}", d.kind());
                assert_eq!(small.is_some(), reduced && !failed, "{case}: answered");
                if let Some(x) = small {
                    assert_eq!(bits(&x), bits(&general), "{case}: {x:?} vs {general:?}");
                    answered += 1;
                } else {
                    left += 1;
                }
            }
        });
    }
    assert!(
        answered >= 40 && left >= 4,
        "{answered} answered, {left} left"
    );
}

/// A step by the small path on fixed-size buffers (what the car does) equals a step by the
/// general path (the step as it was, vectors sized per solve) bit for bit, speeds and every
/// number of the report, through every driveline's brakes and clutches opening, slipping,
/// locking and breaking away: the stuck set (and with it G and the reduced system) changes
/// within steps and from step to step while the fixed buffers are reused, and both the small
/// answer and the fallback to the general solve occur.
#[test]
fn a_step_by_the_small_path_equals_the_general_one_through_stuck_set_changes() {
    for (d, oracle, passes) in step_beside_oracle(|n| n.use_general_step()) {
        // The small path answered on exactly the passes on which the general step's reduced
        // system answered (the first step goes the general way): its fallback is taken only
        // where the general solve leaves the reduced system too, never for a stale plan.
        let small = d.network.small_solves();
        let first = d.network.general_reduced_solves();
        assert_eq!(
            small + first,
            oracle.network.general_reduced_solves(),
            "{}: {small} of {passes} passes solved small",
            d.kind()
        );
        assert!(small >= passes / 2, "{}: {small} of {passes}", d.kind());
    }
}

/// What the small step keeps of the network's structure (G's entries per stuck set, the rows'
/// terms) follows a change of that structure after the network has been stepped: every
/// driveline, stepped through stuck-set changes, then given a new shaft geared to a wheel and a
/// brake on it, steps on bit for bit as the general step does (which derives everything afresh
/// each solve), and the small path keeps answering after the change.
#[test]
fn the_small_step_follows_a_change_of_the_network_after_it_was_stepped() {
    for mut d in every_driveline_as_in_the_car() {
        let mut oracle = d.clone();
        oracle.network.use_general_step();
        d.set_rolling_speed(5.0);
        oracle.set_rolling_speed(5.0);
        let mut small_before_change = 0;
        for k in 0..1600 {
            if k == 800 {
                small_before_change = d.network.small_solves();
                for x in [&mut d, &mut oracle] {
                    let wheel = x.wheels[0];
                    let extra = x.add_free_shaft("extra", 0.5).unwrap();
                    x.speeds_radps[extra.0] = 2.0 * x.speeds_radps[wheel.0];
                    x.network.add_constraint(Constraint::gear_pair(
                        "extra mesh",
                        wheel,
                        extra,
                        2.0,
                    ));
                    x.network.add_friction(FrictionElement::brake(
                        "B3",
                        extra,
                        FrictionLaw::paper_default(),
                    ));
                }
            }
            let (t, loads) = pulse(&mut [&mut d, &mut oracle], k);
            if k >= 800 {
                // the new brake pulses too, so the new stuck sets are met
                let f = if (t * 1.7).fract() < 0.4 { 3000.0 } else { 0.0 };
                for x in [&mut d, &mut oracle] {
                    let last = x.network.friction.len() - 1;
                    x.network.friction[last].force_n = f;
                }
            }
            d.step(&loads, 5e-3);
            oracle.step(&loads, 5e-3);
            assert_eq!(step_bits(&d), step_bits(&oracle), "{} t={t}", d.kind());
        }
        let after = d.network.small_solves() - small_before_change;
        assert!(
            after >= 400,
            "{}: {after} small solves after the change",
            d.kind()
        );
        assert_eq!(
            d.network.small_solves() + d.network.general_reduced_solves(),
            oracle.network.general_reduced_solves(),
            "{}: the small path fell back where the general solve did not",
            d.kind()
        );
    }
}
