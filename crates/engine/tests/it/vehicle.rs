//! The car on the pad, headless, with real physics: each test asserts measured numbers.

use crate::common::repo_text;
use tvdsim_engine::analysis::{RunResult, run_scene};
use tvdsim_engine::driveline::DrivelineKind;
use tvdsim_engine::scene::{Scene, Schedule};

fn run(scene: Scene) -> RunResult {
    run_scene(&scene, |_| {}).expect("scene runs")
}

fn scene(kind: DrivelineKind) -> Scene {
    let mut s = Scene {
        name: format!("test-{kind}"),
        ..Scene::default()
    };
    s.driveline = tvdsim_engine::driveline::DrivelineSpec::default_for(kind);
    s
}

fn steered(kind: DrivelineKind, deg: f64, duration_s: f64) -> Scene {
    let mut s = scene(kind);
    s.duration_s = duration_s;
    s.maneuver.steer_deg = Schedule {
        initial: 0.0,
        points: vec![(0.2, deg)],
        ..Schedule::default()
    };
    s
}

fn actuated(kind: DrivelineKind, actuator: usize) -> Scene {
    let mut s = scene(kind);
    let sched = Schedule {
        initial: 0.0,
        points: vec![(0.2, 7200.0)],
        ..Schedule::default()
    };
    if actuator == 0 {
        s.maneuver.actuator1_n = sched;
    } else {
        s.maneuver.actuator2_n = sched;
    }
    s
}

#[test]
fn open_differential_with_no_steer_drives_straight_within_a_centimetre() {
    let r = run(scene(DrivelineKind::OpenDiff));
    let y = r.summary.y_at[0].1.unwrap();
    assert!(y.abs() < 0.01, "y(5 s) = {y} m");
    assert!(
        r.history
            .iter()
            .filter(|s| s.t_s >= 0.0)
            .all(|s| s.y_m.abs() < 0.01)
    );
    assert_eq!(r.summary.outcome.label(), "straight");
    assert!(
        (r.summary.final_speed_kmh - 60.0).abs() < 1.0,
        "{}",
        r.summary.final_speed_kmh
    );
}

#[test]
fn each_tvds_two_actuators_turn_the_car_in_opposite_directions() {
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        let y1 = run(actuated(kind, 0)).summary.y_at[0].1.unwrap();
        let y2 = run(actuated(kind, 1)).summary.y_at[0].1.unwrap();
        // actuator 1 speeds up W1 (the left rear wheel): more drive on the left turns right
        assert!(y1 < -0.5 && y2 > 0.5, "{kind}: y(5 s) = {y1} and {y2}");
    }
}

#[test]
fn a_solid_axle_turns_wider_than_an_open_differential() {
    let sa = run(steered(DrivelineKind::SolidAxle, 5.0, 15.0)).summary;
    let od = run(steered(DrivelineKind::OpenDiff, 5.0, 15.0)).summary;
    let (r_sa, r_od) = (sa.radius_m.unwrap(), od.radius_m.unwrap());
    assert!(r_sa > r_od * 1.01, "SA {r_sa} m vs OD {r_od} m");
    // the two radius estimates agree on a steady circle
    for s in [&sa, &od] {
        let (fit, yaw) = (s.radius_m.unwrap(), s.radius_yaw_m.unwrap());
        assert!((fit - yaw).abs() < 0.01 * fit, "fit {fit} vs v/r {yaw}");
    }
}

#[test]
fn a_parked_car_stays_put_and_its_normal_loads_carry_its_weight() {
    let mut s = scene(DrivelineKind::RavTvd);
    s.maneuver.target_speed_kmh = Schedule::constant(0.0);
    s.maneuver.launch_s = 0.0;
    s.duration_s = 10.0;
    let r = run(s);
    let last = r.history.last().unwrap();
    assert!(
        last.x_m.abs() < 1e-3 && last.y_m.abs() < 1e-3,
        "moved to {} {}",
        last.x_m,
        last.y_m
    );
    assert!(last.speed_kmh < 1e-3, "{}", last.speed_kmh);
    let weight = r.scene.vehicle.mass_kg * 9.81;
    let fz: f64 = last.wheels.iter().map(|w| w.fz_n).sum();
    assert!(
        (fz - weight).abs() < 1e-3 * weight,
        "sum Fz {fz} vs weight {weight}"
    );
    // each tire is pressed down by its load over its radial stiffness
    let v = &r.scene.vehicle;
    for w in &last.wheels {
        let want = v.wheel_radius_m - w.fz_n / v.tire_vertical_stiffness_npm;
        assert!((w.loaded_radius_m - want).abs() < 1e-9, "{w:?}");
        assert!(v.wheel_radius_m - w.loaded_radius_m > 0.01);
    }
}

#[test]
fn the_same_scene_twice_gives_bit_identical_output() {
    let a = run(actuated(DrivelineKind::RavTvd, 0));
    let b = run(actuated(DrivelineKind::RavTvd, 0));
    assert_eq!(a.history, b.history);
    assert_eq!(a.summary.final_position_m, b.summary.final_position_m);
}

#[test]
fn halving_the_step_changes_the_headline_outputs_by_less_than_one_percent() {
    let at = |step_s: f64| {
        let mut s = actuated(DrivelineKind::RavTvd, 0);
        s.step_s = step_s;
        let y = run(s).summary.y_at[0].1.unwrap();
        let mut c = steered(DrivelineKind::RavTvd, 3.0, 12.0);
        c.step_s = step_s;
        (y, run(c).summary.radius_m.unwrap())
    };
    let (y1, r1) = at(0.005);
    let (y2, r2) = at(0.0025);
    assert!(((y1 - y2) / y2).abs() < 0.01, "y(5 s): {y1} vs {y2}");
    assert!(((r1 - r2) / r2).abs() < 0.01, "radius: {r1} vs {r2}");
}

#[test]
fn a_car_with_a_high_centre_of_gravity_rolls_over_and_lands_on_its_body() {
    let mut s = steered(DrivelineKind::RavTvd, 25.0, 10.0);
    s.vehicle.cg_height_m = 1.4;
    let r = run(s);
    assert_eq!(
        r.summary.outcome.label(),
        "rollover",
        "{}",
        r.summary.outcome_reason
    );
    assert!(r.summary.radius_m.is_none());
    // it really went over (roll past 90 degrees) and the body collider then rests on the pad
    assert!(r.history.iter().any(|s| s.roll_deg.abs() > 90.0));
    let last = r.history.last().unwrap();
    assert!(last.up_z < 0.5, "still upright: up_z = {}", last.up_z);
    assert!(
        last.wheels.iter().all(|w| w.fz_n == 0.0),
        "wheels off the pad when on its roof"
    );
}

#[test]
fn a_run_that_goes_non_finite_stops_as_diverged_without_writing_nan() {
    // Only possible by bypassing the scene validation, which refuses non-finite values.
    let mut s = scene(DrivelineKind::OpenDiff);
    s.vehicle.drag_coefficient = f64::NAN;
    s.maneuver.launch_s = 1.0;
    let r = run(s);
    assert_eq!(r.summary.outcome.label(), "diverged");
    let t = r.summary.diverged_at_s.expect("time of divergence");
    assert!(t < 0.0, "diverged at {t}");
    assert!(r.history.iter().all(|s| s.is_finite()));
    assert!(r.summary.final_position_m.iter().all(|v| v.is_finite()));
    assert!(
        serde_json::to_string(&r.summary)
            .unwrap()
            .contains("\"diverged\"")
    );
}

#[test]
fn a_scene_can_load_its_tire_from_a_tir_file() {
    // The shipped .tir holds Pacejka's table, the built-in set without its calibrated LKY: with
    // that LKY as the scene's factor the run must be bit-identical.
    let mut from_file = actuated(DrivelineKind::RavTvd, 1);
    from_file.tire.file = Some(repo_text("assets/tires/pac2002_205_60R15.tir"));
    from_file.tire.scaling.lky = Some(tvdsim_engine::scene::BUILTIN_LKY);
    let a = run(from_file.clone());
    let b = run(actuated(DrivelineKind::RavTvd, 1));
    assert_eq!(a.history, b.history);
    // a missing file is an error naming it, not a panic
    from_file.tire.file = Some(repo_text("assets/tires/no_such.tir"));
    let e = run_scene(&from_file, |_| {}).err().expect("missing file");
    assert!(format!("{e:#}").contains("no_such.tir"), "{e:#}");
}

#[test]
fn a_restart_starts_over_with_the_new_car_like_a_fresh_run() {
    use tvdsim_engine::sim::{
        Restart, RunCause, SimClock, SimSettings, SimStatus, Telemetry, build_car, headless_app,
    };
    use tvdsim_engine::vehicle::Car;

    let first = scene(DrivelineKind::OpenDiff);
    let mut app = headless_app(&first, build_car(&first).unwrap(), |_| {});
    for _ in 0..30 {
        app.update();
    }
    let mut second = actuated(DrivelineKind::RavTvd, 1);
    second.duration_s = 2.0;
    let car = build_car(&second).unwrap();
    app.world_mut()
        .write_message(Restart::new(second.clone(), car, RunCause::Settings));
    app.update(); // the old car goes
    app.update(); // the new one starts
    while !app.world().resource::<SimStatus>().finished {
        app.update();
    }
    let world = app.world_mut();
    let kinds: Vec<_> = world
        .query::<&Car>()
        .iter(world)
        .map(|c| c.driveline.kind())
        .collect();
    assert_eq!(kinds, [DrivelineKind::RavTvd], "exactly the new car");
    let ticks = world.resource::<SimClock>().tick;
    assert_eq!(ticks, SimSettings::new(second.clone()).total_ticks);
    let restarted = world.resource::<Telemetry>().history.clone();
    let fresh = run(second).history;
    assert_eq!(restarted.len(), fresh.len());
    // Bit for bit: a replay re-simulates each segment of a drive in a fresh app.
    let k = restarted.iter().zip(&fresh).position(|(a, b)| a != b);
    assert_eq!(k, None, "restarted and fresh runs differ from sample {k:?}");
}

#[test]
fn an_external_throttle_command_drives_the_powertrain_directly() {
    use tvdsim_engine::sim::{CommandSource, build_car, headless_app};
    use tvdsim_engine::vehicle::{Car, DriveCommand};

    let s = scene(DrivelineKind::OpenDiff);
    let mut app = headless_app(&s, build_car(&s).unwrap(), |_| {});
    app.insert_resource(CommandSource::Driver);
    app.insert_resource(DriveCommand {
        throttle: Some(0.5),
        ..DriveCommand::default()
    });
    for _ in 0..20 {
        app.update();
    }
    let world = app.world_mut();
    let car = world.query::<&Car>().single(world).unwrap();
    assert_eq!(car.drive_torque_nm, 0.5 * car.params.max_drive_torque_nm);
    // target speed is 0 in this command: only the throttle can have moved the car
    let v = car.wheel_speed_radps(2) * car.params.wheel_radius_m;
    assert!(
        v > 1.0,
        "rear wheel surface speed {v} m/s after ~2 s at half throttle"
    );
}

/// Means of the steady part of a run: the samples from `from_s` on.
fn steady(r: &RunResult, from_s: f64) -> Vec<&tvdsim_engine::sim::Sample> {
    r.history.iter().filter(|s| s.t_s >= from_s).collect()
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    sum / n as f64
}

/// Root cause: the strut force acted along the body's up axis, so a body rolled by a
/// turn got a sideways push of about m g sin(roll) from its own springs (0.6 kN of 9.5 kN at
/// 3 degrees of roll). In a steady turn the centripetal force m v r must come from the tires'
/// ground-plane forces alone; with the old strut direction they fell short by about that push.
#[test]
fn a_car_rolled_by_a_steady_turn_gets_no_lateral_force_from_its_springs() {
    let r = run(steered(DrivelineKind::OpenDiff, 5.0, 20.0));
    let m = r.scene.vehicle.mass_kg;
    let samples = steady(&r, 14.0);
    let roll = mean(samples.iter().map(|s| s.roll_deg.abs()));
    assert!(roll > 2.0, "the turn should roll the body: {roll} deg");
    let centripetal_n = mean(
        samples
            .iter()
            .map(|s| m * s.speed_kmh / 3.6 * s.yaw_rate_degps.to_radians()),
    );
    // The tire forces perpendicular to the CG's velocity (drag acts along it).
    let tires_n = mean(samples.iter().map(|s| {
        let beta = s.sideslip_deg.to_radians();
        let steer = s.command.steer_deg.to_radians();
        s.wheels
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let d = if k < 2 { steer } else { 0.0 } - beta;
                w.fy_n * d.cos() + w.fx_n * d.sin()
            })
            .sum::<f64>()
    }));
    let gap = (centripetal_n - tires_n) / centripetal_n;
    assert!(
        gap.abs() < 0.005,
        "m v r = {centripetal_n:.0} N, tires {tires_n:.0} N ({:.2} %) at {roll:.2} deg roll",
        gap * 100.0
    );
}

/// Root cause: a suspension ray that starts inside the pad (a hardpoint under the
/// ground while the car tips over) hit at distance 0, and the bump stop then pushed that wheel
/// with over 150 kN. Such a ray is now no contact at all: the body's collider carries the car.
#[test]
fn a_car_tipping_onto_its_roof_gets_no_bump_stop_kick() {
    let mut s = steered(DrivelineKind::RavTvd, 25.0, 10.0);
    s.vehicle.cg_height_m = 1.4;
    let r = run(s);
    assert!(
        r.history.iter().any(|s| s.roll_deg.abs() > 150.0),
        "not over"
    );
    let weight = r.scene.vehicle.mass_kg * 9.81;
    let (t, peak) = r
        .history
        .iter()
        .flat_map(|s| s.wheels.iter().map(move |w| (s.t_s, w.fz_n)))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!(
        peak < 2.0 * weight,
        "a wheel load of {peak:.0} N at t = {t} s, the car weighs {weight:.0} N"
    );
}

/// An axle's steady-state lateral load transfer (Milliken and Milliken, *Race Car Vehicle
/// Dynamics*, ch. 18, with the tires' vertical compliance in series): with roll stiffness K
/// (springs and anti-roll bar, `t^2 (k_spring / 2 + k_bar)`), tire roll stiffness
/// `Kt = t^2 cz / 2`, roll centre height h and the axle's lateral force Fy, a body rolled by phi
/// moves `dW = (h Fy + K phi) / (t (1 + K / Kt))` to the outer wheel: `h Fy / t` through the
/// links (geometric), the rest through the springs (elastic).
fn textbook_axle_transfer_n(
    v: &tvdsim_engine::vehicle::VehicleParams,
    axle: &tvdsim_engine::vehicle::AxleParams,
    fy_n: f64,
    roll_rad: f64,
) -> f64 {
    let t = v.track_m;
    let k = t * t * (v.suspension.spring_npm / 2.0 + axle.anti_roll_bar_npm);
    let kt = t * t * v.tire_vertical_stiffness_npm / 2.0;
    (axle.roll_centre_height_m * fy_n + k * roll_rad) / (t * (1.0 + k / kt))
}

/// The roll stiffness split, the roll centres and the tires' vertical compliance set how a
/// steady turn's load transfer divides between the axles, as the textbook's axle law says; the
/// body's roll gradient lies in the range of passenger cars.
#[test]
fn a_steady_turn_transfers_load_per_axle_as_the_roll_stiffness_split_and_roll_centres_say() {
    let r = run(steered(DrivelineKind::OpenDiff, 3.0, 20.0));
    let v = &r.scene.vehicle;
    let samples = steady(&r, 14.0);
    let fy = |k: usize| mean(samples.iter().map(|s| s.wheels[k].fy_n));
    let fz = |k: usize| mean(samples.iter().map(|s| s.wheels[k].fz_n));
    let roll = mean(samples.iter().map(|s| s.roll_deg)).to_radians();
    let ay = mean(
        samples
            .iter()
            .map(|s| s.speed_kmh / 3.6 * s.yaw_rate_degps.to_radians()),
    );
    // left turn: the right wheels (fr, rr) are the outer ones
    let meas_f = (fz(1) - fz(0)) / 2.0;
    let meas_r = (fz(3) - fz(2)) / 2.0;
    let want_f = textbook_axle_transfer_n(v, &v.front, fy(0) + fy(1), roll);
    let want_r = textbook_axle_transfer_n(v, &v.rear, fy(2) + fy(3), roll);
    for (what, got, want) in [("front", meas_f, want_f), ("rear", meas_r, want_r)] {
        assert!(
            ((got - want) / want).abs() < 0.01,
            "{what} load transfer: {got:.1} N simulated, {want:.1} N by the axle law"
        );
    }
    // Roll gradient: passenger cars roll about 3-7 degrees per g (Gillespie, ch. 8).
    let gradient_deg_per_g = roll.to_degrees() / (ay / 9.81);
    assert!(
        (3.0..7.0).contains(&gradient_deg_per_g),
        "roll gradient {gradient_deg_per_g:.2} deg/g"
    );
}

/// The wheels lean with the body by their axle's roll camber (plus the static camber), and the
/// Magic Formula feels it: a front axle whose wheels lean out with the roll loses lateral force
/// and the car runs wider (more understeer), as the roll-camber coefficient is meant to do.
#[test]
fn the_wheels_lean_with_the_body_by_their_roll_camber_and_the_front_lean_adds_understeer() {
    let with = run(steered(DrivelineKind::OpenDiff, 3.0, 20.0));
    let v = &with.scene.vehicle;
    let last = with.history.last().unwrap();
    for (k, w) in last.wheels.iter().enumerate() {
        let axle = if k < 2 { &v.front } else { &v.rear };
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        // tire frame (ISO, top to the tire's right positive; right-hand tires mirrored)
        let want = -axle.static_camber_deg + side * axle.roll_camber * last.roll_deg;
        assert!(
            (w.camber_deg - want).abs() < 0.02,
            "wheel {k}: camber {} deg, roll {} deg, expected {want}",
            w.camber_deg,
            last.roll_deg
        );
    }
    let mut upright = steered(DrivelineKind::OpenDiff, 3.0, 20.0);
    upright.vehicle.front.roll_camber = 0.0;
    let without = run(upright);
    let (r_with, r_without) = (
        with.summary.radius_m.unwrap(),
        without.summary.radius_m.unwrap(),
    );
    assert!(
        r_with > 1.01 * r_without,
        "front roll camber {}: {r_with:.2} m, none: {r_without:.2} m",
        v.front.roll_camber
    );
}

/// One tick of a car's body as rapier left it: its pose and velocity (as bits) and whether its
/// shell collider was off for the step.
type BodyTick = ([u32; 13], bool);

#[derive(bevy::prelude::Resource, Default)]
struct BodyTrace(Vec<BodyTick>);

/// Turns the car over at its 100th tick: on its roof, 1.2 m up (the shell's roof 0.45 m above
/// the pad), falling, sliding and spinning, so it comes down on its roof.
fn turn_over_at_tick_100(
    mut tick: bevy::prelude::Local<u32>,
    mut car: bevy::prelude::Query<
        (
            &mut bevy::prelude::Transform,
            &mut bevy::prelude::GlobalTransform,
            &mut bevy_rapier3d::prelude::Velocity,
        ),
        bevy::prelude::With<tvdsim_engine::vehicle::Car>,
    >,
) {
    use bevy::prelude::*;
    *tick += 1;
    if *tick != 100 {
        return;
    }
    for (mut tf, mut global, mut vel) in &mut car {
        tf.translation.y = 1.2;
        tf.rotation = Quat::from_rotation_x(std::f32::consts::PI) * Quat::from_rotation_y(0.3);
        // Rapier takes a moved body from its `GlobalTransform`, which Bevy propagates from the
        // `Transform` of a body with children only after the fixed ticks.
        *global = GlobalTransform::from(*tf);
        vel.linear = Vec3::new(10.0, -2.0, 1.0);
        vel.angular = Vec3::new(0.4, 0.6, -0.2);
    }
}

fn trace_body(
    mut trace: bevy::prelude::ResMut<BodyTrace>,
    car: bevy::prelude::Query<
        (&bevy::prelude::Transform, &bevy_rapier3d::prelude::Velocity),
        bevy::prelude::With<tvdsim_engine::vehicle::Car>,
    >,
    shell: bevy::prelude::Query<
        bevy::prelude::Has<bevy_rapier3d::prelude::ColliderDisabled>,
        bevy::prelude::With<tvdsim_engine::vehicle::BodyShell>,
    >,
) {
    for ((tf, vel), off) in car.iter().zip(&shell) {
        let t = tf.translation.to_array();
        let r = tf.rotation.to_array();
        let (l, a) = (vel.linear.to_array(), vel.angular.to_array());
        let all = [
            t[0], t[1], t[2], r[0], r[1], r[2], r[3], l[0], l[1], l[2], a[0], a[1], a[2],
        ];
        trace.0.push((all.map(f32::to_bits), off));
    }
}

/// The car turned over onto its roof, with the shell gated (`vehicle::gate_body_shells`) or kept
/// on throughout: its body's trace, tick by tick.
fn turned_over_run(keep_shell_on: bool) -> Vec<BodyTick> {
    use bevy::prelude::*;
    use tvdsim_engine::sim::SimSystems;
    let mut s = scene(DrivelineKind::OpenDiff);
    s.duration_s = 4.0;
    let (_, mut app) = tvdsim_engine::analysis::run_scene_with(
        &s,
        |_| {},
        |app| {
            if keep_shell_on {
                app.insert_resource(tvdsim_engine::vehicle::KeepBodyShellsOn);
            }
            app.init_resource::<BodyTrace>()
                .add_systems(
                    FixedUpdate,
                    turn_over_at_tick_100.in_set(SimSystems::Command),
                )
                .add_systems(FixedUpdate, trace_body.in_set(SimSystems::Sampled));
        },
    )
    .expect("scene runs");
    std::mem::take(&mut app.world_mut().resource_mut::<BodyTrace>().0)
}

#[test]
fn the_gated_body_shell_gives_the_always_on_shells_run_bit_for_bit() {
    let gated = turned_over_run(false);
    let always_on = turned_over_run(true);
    assert!(gated.len() > 300, "{} ticks", gated.len());
    assert_eq!(gated.len(), always_on.len());
    for (k, (g, a)) in gated.iter().zip(&always_on).enumerate() {
        assert_eq!(g.0, a.0, "tick {k}: the body differs");
    }
    // The gate did its work: off in driving, until the car was turned over (its CG thrown from
    // 0.55 to 1.2 m up), and on for the landing.
    let y_m = |t: &BodyTick| f32::from_bits(t.0[1]);
    let turned = gated
        .iter()
        .position(|t| y_m(t) > 1.0)
        .expect("turned over");
    assert!(turned > 50, "turned over at tick {turned}");
    assert!(
        gated[..turned].iter().all(|t| t.1),
        "the shell is off in driving"
    );
    assert!(gated[turned..].iter().any(|t| !t.1), "the shell came on");
    assert!(always_on.iter().all(|t| !t.1));
    // And the shell carried the car: it came to rest on its roof, the CG 0.2 + 0.55 m up.
    let vy_mps = |t: &BodyTick| f32::from_bits(t.0[8]);
    let last = gated.last().unwrap();
    assert!((y_m(last) - 0.75).abs() < 0.02, "CG {} m up", y_m(last));
    assert!(
        vy_mps(last).abs() < 0.05,
        "vertical speed {} m/s",
        vy_mps(last)
    );
    assert!(
        gated[turned..].iter().all(|t| y_m(t) > 0.7),
        "the body went into the pad"
    );
}
