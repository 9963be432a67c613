use super::*;
use crate::driveline::{
    DrivelineKind, DrivelineSpec, PAPER_WHEEL_INERTIA_KGM2, RavConfig, RavRatios, RavTvdParams,
    analyse,
};
use crate::vehicle::geometry::corners;

const TRACK_M: f64 = 1.8;
const RADIUS_M: f64 = 0.30;

/// Every driveline with actuators the controller must drive: SPC-TVD, STC-TVD and the Rav-TVD in
/// each configuration of Table 1 the lever analysis finds feasible.
fn tvds() -> Vec<(String, Driveline)> {
    let mut out = Vec::new();
    for kind in [DrivelineKind::SpcTvd, DrivelineKind::StcTvd] {
        let d = DrivelineSpec::default_for(kind)
            .build(PAPER_WHEEL_INERTIA_KGM2)
            .unwrap();
        out.push((kind.code().to_string(), d));
    }
    let valid: Vec<RavConfig> = RavConfig::all()
        .filter(|c| analyse(*c, &RavRatios::PAPER).feasible)
        .collect();
    assert!(
        valid.len() >= 2,
        "the lever analysis finds {} feasible configurations",
        valid.len()
    );
    for c in valid {
        let d = DrivelineSpec::RavTvd(RavTvdParams {
            config: c.no,
            ..RavTvdParams::default()
        })
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap();
        out.push((format!("Rav-TVD config {}", c.no), d));
    }
    out
}

/// The wheel-torque difference T_W1 - T_W2 (N m) the driveline's dynamic solver delivers with
/// these press-on forces, wheels held at 40 rad/s (driving straight) by stiff loads until the
/// step is quasi-static (the pattern of the driveline's own transfer test).
fn delivered_torque_difference_nm(d: &Driveline, forces_n: [f64; 2]) -> f64 {
    let mut d = d.clone();
    d.set_rolling_speed(40.0);
    for (a, f) in forces_n.iter().enumerate() {
        d.set_actuator_force(a, *f);
    }
    let r = crate::driveline::step_with_wheels_held(&mut d);
    -r.applied_torque_nm[d.wheels[0].0] + r.applied_torque_nm[d.wheels[1].0]
}

#[test]
fn every_tvd_and_every_valid_rav_configuration_delivers_the_demanded_yaw_moment_with_its_sign() {
    for (name, d) in tvds() {
        let authority = Authority::of(&d).unwrap_or_else(|| panic!("{name}: no authority"));
        for demand_nm in [150.0, -150.0] {
            let a = allocate(&authority, demand_nm, 7200.0, TRACK_M, RADIUS_M);
            let pressed: Vec<usize> = (0..2).filter(|&i| a.forces_n[i] > 0.0).collect();
            assert_eq!(
                pressed.len(),
                1,
                "{name}, {demand_nm} N m: exactly one actuator pressed, got {:?}",
                a.forces_n
            );
            assert!(
                !a.saturated,
                "{name}: {demand_nm} N m is within every TVD's reach"
            );
            // What the network really does with those forces, as a yaw moment on the car.
            let dt = delivered_torque_difference_nm(&d, a.forces_n);
            let moment = -dt * TRACK_M / (2.0 * RADIUS_M);
            assert!(
                moment * demand_nm > 0.0,
                "{name}: asked {demand_nm} N m, the driveline turns the car with {moment} N m \
                 (forces {:?})",
                a.forces_n
            );
            assert!(
                (moment - demand_nm).abs() < 0.01 * demand_nm.abs(),
                "{name}: asked {demand_nm} N m, delivered {moment} N m"
            );
        }
    }
}

#[test]
fn an_infeasible_rav_configuration_cannot_turn_one_way_and_says_so() {
    let infeasible = RavConfig::all()
        .find(|c| !analyse(*c, &RavRatios::PAPER).feasible)
        .expect("Table 1 has infeasible configurations");
    let d = DrivelineSpec::RavTvd(RavTvdParams {
        config: infeasible.no,
        ..RavTvdParams::default()
    })
    .build(PAPER_WHEEL_INERTIA_KGM2)
    .unwrap();
    let authority = Authority::of(&d).unwrap();
    let m = [0, 1].map(|i| authority.moment_per_n(i, TRACK_M, RADIUS_M));
    assert!(m[0] * m[1] > 0.0, "both brakes act the same way: {m:?}");
    // The direction neither brake gives: nothing pressed, reported as saturated.
    let a = allocate(
        &authority,
        -m[0].signum() * 100.0,
        7200.0,
        TRACK_M,
        RADIUS_M,
    );
    assert_eq!(a.forces_n, [0.0, 0.0]);
    assert!(a.saturated);
}

#[test]
fn the_allocator_saturates_at_the_force_limit() {
    let d = DrivelineSpec::default_for(DrivelineKind::RavTvd)
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .unwrap();
    let authority = Authority::of(&d).unwrap();
    let limit_n = 7200.0;
    let full = [0, 1].map(|i| authority.moment_per_n(i, TRACK_M, RADIUS_M) * limit_n);
    for (i, &full_i) in full.iter().enumerate() {
        // twice what the actuator can give: clipped at the limit, flagged, moment at its maximum
        let a = allocate(&authority, 2.0 * full_i, limit_n, TRACK_M, RADIUS_M);
        assert_eq!(a.forces_n[i], limit_n);
        assert_eq!(a.forces_n[1 - i], 0.0);
        assert!(a.saturated);
        assert!((a.moment_nm - full_i).abs() < 1e-9 * full_i.abs());
        // just inside: not saturated, below the limit
        let a = allocate(&authority, 0.99 * full_i, limit_n, TRACK_M, RADIUS_M);
        assert!(!a.saturated && a.forces_n[i] < limit_n);
    }
    // The paper's numbers: configuration 2 moves 0.4 N m per N m of brake torque, 230 N m at
    // 7200 N, so its full moment is 0.4 x 230 x track / (2 r).
    let paper = 0.4 * 230.0 * TRACK_M / (2.0 * RADIUS_M);
    assert!(
        (full[0].abs() - paper).abs() < 1e-6 * paper,
        "{full:?} vs {paper}"
    );
}

fn controller(kind: DrivelineKind) -> YawController {
    let params = VehicleParams::default();
    let d = DrivelineSpec::default_for(kind)
        .build(params.wheel_inertia_kgm2)
        .unwrap();
    let spec = ControlSpec {
        mode: ControlMode::YawRate,
        ..ControlSpec::default()
    };
    YawController::for_car(
        &spec,
        &params,
        [&MfCoefficients::default(); 2],
        &corners(&params),
        &d,
    )
}

fn input(speed_mps: f64, steer_deg: f64, yaw_rate_degps: f64) -> ControlInput {
    ControlInput {
        speed_mps,
        steer_rad: steer_deg.to_radians(),
        yaw_rate_radps: yaw_rate_degps.to_radians(),
        surface_mu_scale: Some(1.0),
        rear_radius_m: RADIUS_M,
        actuator_slip_sign: [0.0; 2],
        rear_slip_ratio: [0.0; 2],
        rear_mu_scale: [1.0; 2],
        dt_s: 0.005,
    }
}

#[test]
fn an_actuator_slipping_against_its_straight_direction_moves_torque_the_other_way() {
    // A wheel spinning up on ice can overtake a clutch's overdrive: the clutch then slips the
    // other way, its torque acts the other way, and the allocator must press the other clutch
    // for the same moment (found on split-mu: with the straight-ahead sign the controller
    // pushed the car further into its yaw).
    for kind in [DrivelineKind::SpcTvd, DrivelineKind::StcTvd] {
        let a = controller(kind).authority.unwrap();
        let straight = allocate(&a, 500.0, 7200.0, TRACK_M, RADIUS_M);
        let flipped_signs = a.straight_slip_sign.map(|s| -s);
        let flipped = a.in_state(flipped_signs, [0.0; 2], [1.0; 2]);
        for i in 0..2 {
            assert_eq!(
                flipped.torque_difference_per_n[i], -a.torque_difference_per_n[i],
                "{kind}"
            );
        }
        let other = allocate(&flipped, 500.0, 7200.0, TRACK_M, RADIUS_M);
        let used = |x: &Allocation| x.forces_n.iter().position(|&f| f > 0.0);
        assert!(
            used(&straight).is_some() && used(&other).is_some(),
            "{kind}"
        );
        assert_ne!(used(&straight), used(&other), "{kind}");
        assert!(other.moment_nm > 0.0, "{kind}: {other:?}");
        // Stuck (0) or slipping the straight way: the straight-ahead authority.
        assert_eq!(a.in_state([0.0; 2], [0.0; 2], [1.0; 2]), a);
        assert_eq!(a.in_state(a.straight_slip_sign, [0.0; 2], [1.0; 2]), a);
    }
}

#[test]
fn no_actuator_may_move_torque_to_a_wheel_past_its_force_peak() {
    // On split-mu the wheel on the ice spins: torque moved to it spins it faster and gives no
    // force, so the actuator that would feed it is refused, and the one that feeds the other
    // wheel stays.
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        let a = controller(kind).authority.unwrap();
        let to_w1 = (0..2)
            .find(|&i| a.torque_difference_per_n[i] > 0.0)
            .unwrap();
        // A slip of 0.03: far below the dry peak, past half the peak on ice (0.1 of dry's
        // friction: peak slip 0.01).
        let dry = a.in_state([0.0; 2], [0.03, 0.0], [1.0; 2]);
        assert_eq!(dry, a, "{kind}");
        let spinning_w1 = a.in_state([0.0; 2], [0.03, 0.0], [0.1, 1.0]);
        assert_eq!(spinning_w1.torque_difference_per_n[to_w1], 0.0, "{kind}");
        assert_eq!(
            spinning_w1.torque_difference_per_n[1 - to_w1],
            a.torque_difference_per_n[1 - to_w1],
            "{kind}"
        );
        // Just below half the dry peak: untouched.
        assert_eq!(
            a.in_state([0.0; 2], [0.45 * PEAK_SLIP_RATIO; 2], [1.0; 2]),
            a,
            "{kind}"
        );
        // Both past the peak: nothing left to press.
        let both = a.in_state([0.0; 2], [1.0, -1.0], [1.0; 2]);
        assert_eq!(both.torque_difference_per_n, [0.0; 2], "{kind}");
    }
}

#[test]
fn sa_and_od_have_no_actuator_and_the_controller_commands_nothing() {
    for kind in [DrivelineKind::SolidAxle, DrivelineKind::OpenDiff] {
        let mut c = controller(kind);
        assert!(c.authority.is_none(), "{kind}");
        assert_eq!(c.step(&input(20.0, 2.0, 0.0)), None, "{kind}");
        assert_eq!(c.state.status, ControlStatus::NoActuator);
        assert_eq!(c.state.moment_demand_nm, 0.0);
    }
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        assert!(controller(kind).step(&input(20.0, 2.0, 0.0)).is_some());
    }
}

#[test]
fn the_controller_asks_for_a_left_moment_when_the_car_yaws_too_little_to_the_left() {
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        for sign in [1.0, -1.0] {
            let mut c = controller(kind);
            // steering left (right) at 20 m/s while the car does not yaw at all
            let f = c.step(&input(20.0, sign * 2.0, 0.0)).unwrap();
            assert!(sign * c.state.moment_demand_nm > 0.0, "{kind} {sign}");
            let a = c.authority.unwrap();
            let moment: f64 = (0..2)
                .map(|i| f[i] * a.moment_per_n(i, TRACK_M, RADIUS_M))
                .sum();
            assert!(
                sign * moment > 0.0,
                "{kind} {sign}: {f:?} gives {moment} N m"
            );
        }
    }
}

#[test]
fn the_integrator_stops_growing_while_saturated_and_recovers_at_once() {
    let mut c = controller(DrivelineKind::RavTvd);
    // A car that does not follow at all: 3 degrees of steer at 20 m/s, no yaw. The Rav-TVD's
    // ~280 N m cannot close that (the model needs thousands): saturated from the first tick.
    let stuck = input(20.0, 3.0, 0.0);
    c.step(&stuck);
    assert_eq!(c.state.status, ControlStatus::Saturated);
    for _ in 0..40 {
        c.step(&stuck);
    }
    let settled = c.state.pi.integral_nm;
    for _ in 0..200 {
        c.step(&stuck);
        assert_eq!(c.state.status, ControlStatus::Saturated);
    }
    assert_eq!(
        c.state.pi.integral_nm, settled,
        "the integral grew while saturated"
    );
    // Now the car overshoots: yaw rate 20 % above the reference. A wound-up integrator would
    // keep pressing the left-turning actuator for a long time; this one lets go within 50 ms.
    let r_ref_degps = c.state.yaw_rate_ref_radps.to_degrees();
    let over = input(20.0, 3.0, 1.2 * r_ref_degps);
    let a = c.authority.unwrap();
    let left = (0..2)
        .find(|&i| a.moment_per_n(i, TRACK_M, RADIUS_M) > 0.0)
        .unwrap();
    let mut ticks = 0;
    loop {
        let f = c.step(&over).unwrap();
        ticks += 1;
        if f[left] == 0.0 {
            break;
        }
        assert!(
            ticks < 10,
            "still pressing the left actuator after {ticks} ticks: {f:?}"
        );
    }
}

#[test]
fn the_reference_settles_at_the_steady_single_track_yaw_rate() {
    let mut c = controller(DrivelineKind::RavTvd);
    c.spec.understeer_gradient_deg_per_g = Some(2.0);
    let (v, steer_deg) = (20.0, 1.0);
    for _ in 0..1000 {
        c.step(&input(v, steer_deg, 0.0));
    }
    // The steady turn: delta = L / R + K a_y with a_y = v^2 / R, so R = (L + K v^2) / delta and
    // r = v / R. K = 2 deg/g in rad per m/s^2.
    let k = 2.0_f64.to_radians() / 9.81;
    let radius_m = (2.6 + k * v * v) / steer_deg.to_radians();
    let expected = v / radius_m;
    let r = c.state.yaw_rate_ref_radps;
    assert!((r - expected).abs() < 1e-9 * expected, "{r} vs {expected}");
    // and below the neutral-steer value v delta / L, as an understeering target must be
    assert!(r < v * steer_deg.to_radians() / 2.6);
}

#[test]
fn the_reference_is_bounded_by_the_grip_of_the_surface() {
    let mut c = controller(DrivelineKind::RavTvd);
    let v = 25.0;
    for mu_scale in [1.0, 0.5, 0.1] {
        c.idle();
        let mut i = input(v, 8.0, 0.0);
        i.surface_mu_scale = Some(mu_scale);
        for _ in 0..400 {
            c.step(&i);
        }
        // the steady lateral acceleration v r_ref is the grip fraction of mu g, no more
        let a_y = v * c.state.yaw_rate_ref_radps;
        let limit = c.spec.grip_fraction * c.nominal_mu * mu_scale * 9.81;
        assert!(
            (a_y - limit).abs() < 1e-9 * limit,
            "mu x {mu_scale}: {a_y} vs {limit}"
        );
    }
    assert!(c.nominal_mu > 0.5 && c.nominal_mu < 1.5, "{}", c.nominal_mu);
    // a small steer stays in the linear range, below the bound
    c.idle();
    for _ in 0..400 {
        c.step(&input(v, 0.5, 0.0));
    }
    assert!(v * c.state.yaw_rate_ref_radps < 0.5 * c.nominal_mu * 9.81);
}

#[test]
fn the_reference_follows_a_steer_step_with_the_first_order_lag() {
    let mut c = controller(DrivelineKind::RavTvd);
    let tau = c.spec.reference_time_constant_s;
    let dt = 0.005;
    // straight first, then a step to 1 degree
    c.step(&input(20.0, 0.0, 0.0));
    let steps = (tau / dt).round() as usize;
    for _ in 0..steps {
        c.step(&input(20.0, 1.0, 0.0));
    }
    let after_tau = c.state.yaw_rate_ref_radps;
    for _ in 0..(40 * steps) {
        c.step(&input(20.0, 1.0, 0.0));
    }
    let steady = c.state.yaw_rate_ref_radps;
    // one time constant after the step: 1 - 1/e of the way
    let frac = after_tau / steady;
    assert!((frac - (1.0 - (-1.0f64).exp())).abs() < 1e-9, "{frac}");
}

#[test]
fn the_steady_moment_matches_the_single_track_model_integrated_to_rest() {
    // The linear bicycle model with an external yaw moment, integrated in time until it settles:
    // its steady yaw rate must be the one the feedforward formula says that moment holds.
    let m = SingleTrack {
        mass_kg: 1200.0,
        cg_to_front_m: 1.14,
        cg_to_rear_m: 1.46,
        front_cornering_stiffness_n_per_rad: 80_000.0,
        rear_cornering_stiffness_n_per_rad: 90_000.0,
    };
    let (iz, v, delta, mz) = (1900.0, 20.0, 0.02, 800.0);
    let (a, b) = (m.cg_to_front_m, m.cg_to_rear_m);
    let (cf, cr) = (
        m.front_cornering_stiffness_n_per_rad,
        m.rear_cornering_stiffness_n_per_rad,
    );
    let (mut beta, mut r) = (0.0, 0.0);
    let dt = 1e-4;
    for _ in 0..200_000 {
        let fyf = cf * (delta - beta - a * r / v);
        let fyr = cr * (-beta + b * r / v);
        let beta_dot = (fyf + fyr) / (m.mass_kg * v) - r;
        let r_dot = (a * fyf - b * fyr + mz) / iz;
        beta += beta_dot * dt;
        r += r_dot * dt;
    }
    let predicted = m.steady_moment_nm(v, delta, r);
    assert!((predicted - mz).abs() < 1e-6 * mz, "{predicted} vs {mz}");
    // with no moment the model's own gradient gives r = v delta / (L + K v^2)
    let k = m.understeer_gradient_rad_per_mps2();
    let r0 = steady_yaw_rate_radps(v, delta, m.wheelbase_m(), k);
    assert!(m.steady_moment_nm(v, delta, r0).abs() < 1e-9);
}

#[test]
fn below_the_minimum_speed_the_controller_commands_nothing() {
    let mut c = controller(DrivelineKind::RavTvd);
    let f = c.step(&input(2.0, 10.0, 0.0)).unwrap();
    assert_eq!(f, [0.0, 0.0]);
    assert_eq!(c.state.status, ControlStatus::Inactive);
    let mut i = input(20.0, 2.0, 0.0);
    i.surface_mu_scale = None;
    assert_eq!(c.step(&i).unwrap(), [0.0, 0.0]);
}

#[test]
fn the_spec_refuses_numbers_out_of_range_naming_the_field() {
    assert!(ControlSpec::default().validate().is_ok());
    let bad = ControlSpec {
        kp: -1.0,
        ..ControlSpec::default()
    };
    assert_eq!(bad.validate().unwrap_err().field, "kp");
    let bad = ControlSpec {
        understeer_gradient_deg_per_g: Some(-1.0),
        ..ControlSpec::default()
    };
    assert_eq!(
        bad.validate().unwrap_err().field,
        "understeer_gradient_deg_per_g"
    );
    let bad = ControlSpec {
        grip_fraction: f64::NAN,
        ..ControlSpec::default()
    };
    assert_eq!(bad.validate().unwrap_err().field, "grip_fraction");
}
