//! The yaw-rate controller on the car, headless, with real physics: the ISO 7401-style step steer
//! at 80 km/h (a plain steer schedule), passive and controlled, errors measured against one
//! reference series.

use tvdsim_engine::analysis::{
    RunResult, reference_yaw_rate_series_degps, resolve_control, run_scene,
};
use tvdsim_engine::driveline::{DrivelineKind, DrivelineSpec};
use tvdsim_engine::scene::{ControlMode, Interpolation, Scene, Schedule};
use tvdsim_engine::sim::build_car;

/// Start of the steer ramp (s) and its length (s): ISO 7401 asks for a ramp as fast as the
/// driver can (0.05-0.2 s); 0.1 s here.
const STEER_AT_S: f64 = 0.5;
const RAMP_S: f64 = 0.1;
/// Road-wheel angle (deg) giving about 4 m/s^2 at 80 km/h on the passive car.
const STEER_DEG: f64 = 1.5;

fn step_steer(kind: DrivelineKind, control: bool) -> Scene {
    let mut s = Scene {
        name: format!("step-steer-{kind}-{control}"),
        ..Scene::default()
    };
    s.driveline = DrivelineSpec::default_for(kind);
    s.duration_s = 4.0;
    s.maneuver.launch_s = 14.0;
    s.maneuver.target_speed_kmh = Schedule::constant(80.0);
    s.maneuver.steer_deg = Schedule {
        initial: 0.0,
        points: vec![(STEER_AT_S, 0.0), (STEER_AT_S + RAMP_S, STEER_DEG)],
        interpolation: Interpolation::Linear,
    };
    // every tick in the history, so the reference below is rebuilt at the controller's own step
    s.output.sample_every_s = s.step_s;
    // The controller's default target is the passive car's own gradient, measured on its steady
    // circle; both scenes carry it, so the passive run's reference (rebuilt below from the scene)
    // is the one the controlled run tracks.
    let mut controlled = s.clone();
    controlled.control.mode = ControlMode::YawRate;
    s.control.understeer_gradient_deg_per_g = resolve_control(&controlled)
        .expect("the passive circle runs")
        .control
        .understeer_gradient_deg_per_g;
    if control {
        s.control.mode = ControlMode::YawRate;
    }
    s
}

fn run(s: &Scene) -> RunResult {
    run_scene(s, |_| {}).expect("scene runs")
}

/// The controller's reference rebuilt from a run's history with the controller's own functions
/// and parameters (the library's, which the suite uses for passive runs), one value per sample,
/// rad/s.
fn reference_series(s: &Scene, r: &RunResult) -> Vec<f64> {
    reference_yaw_rate_series_degps(s, &r.history)
        .unwrap()
        .into_iter()
        .map(f64::to_radians)
        .collect()
}

/// RMS of yaw rate minus reference (deg/s) from the steer's start to the end.
fn rms_error_degps(r: &RunResult, reference: &[f64]) -> f64 {
    let e: Vec<f64> = r
        .history
        .iter()
        .zip(reference)
        .filter(|(x, _)| x.t_s >= STEER_AT_S)
        .map(|(x, rr)| x.yaw_rate_degps - rr.to_degrees())
        .collect();
    (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt()
}

fn peak_forces_n(r: &RunResult) -> [f64; 2] {
    [0, 1].map(|a| {
        r.history
            .iter()
            .map(|x| x.actuators[a].force_n)
            .fold(0.0, f64::max)
    })
}

#[test]
fn the_controlled_rav_tvd_tracks_the_reference_yaw_rate_better_than_the_passive_car() {
    let passive_scene = step_steer(DrivelineKind::RavTvd, false);
    let passive = run(&passive_scene);
    let reference = reference_series(&passive_scene, &passive);
    let tail: Vec<f64> = passive
        .history
        .iter()
        .filter(|x| x.t_s >= passive_scene.duration_s - 0.5)
        .map(|x| x.lateral_accel_mps2)
        .collect();
    let steady_ay = tail.iter().sum::<f64>() / tail.len() as f64;
    eprintln!(
        "passive Rav-TVD: {:.2} m/s^2 steady, final speed {:.1} km/h",
        steady_ay,
        passive.history.last().unwrap().speed_kmh
    );
    assert!(
        (3.5..4.5).contains(&steady_ay.abs()),
        "the step steer should reach about 4 m/s^2: {steady_ay}"
    );
    // the passive car runs with the flag off: no reference, no demand, forces untouched
    assert!(passive.history.iter().all(|x| x.yaw_rate_ref_degps == 0.0));
    assert_eq!(peak_forces_n(&passive), [0.0, 0.0]);
    let passive_rms = rms_error_degps(&passive, &reference);

    let controlled = run(&step_steer(DrivelineKind::RavTvd, true));
    let controlled_rms = rms_error_degps(&controlled, &reference);
    // the in-loop reference is the same series, up to the two runs' small speed difference
    let last = controlled.history.last().unwrap();
    let rebuilt = reference.last().unwrap().to_degrees();
    assert!(
        (last.yaw_rate_ref_degps - rebuilt).abs() < 0.02 * rebuilt.abs(),
        "in-loop r_ref {} vs rebuilt {rebuilt} deg/s",
        last.yaw_rate_ref_degps
    );
    let forces = peak_forces_n(&controlled);
    eprintln!(
        "Rav-TVD RMS yaw-rate error: passive {passive_rms:.3} deg/s, controlled \
         {controlled_rms:.3} deg/s; peak forces {forces:?} N"
    );
    assert!(
        controlled_rms < passive_rms,
        "controlled {controlled_rms} deg/s vs passive {passive_rms} deg/s"
    );
    assert!(
        forces.iter().any(|&f| f > 0.0),
        "the controller pressed nothing"
    );
}

#[test]
fn every_tvd_under_control_reports_its_tracking_error_and_effort() {
    let passive_scene = step_steer(DrivelineKind::OpenDiff, false);
    let passive = run(&passive_scene);
    let reference = reference_series(&passive_scene, &passive);
    eprintln!(
        "OD passive: RMS error {:.3} deg/s",
        rms_error_degps(&passive, &reference)
    );
    for kind in DrivelineKind::ALL {
        let r = run(&step_steer(kind, true));
        let rms = rms_error_degps(&r, &reference);
        let forces = peak_forces_n(&r);
        eprintln!("{kind} controlled: RMS error {rms:.3} deg/s, peak forces {forces:?} N");
        if !kind.has_actuators() {
            // nothing to command: the controller leaves the car passive and says so by its
            // zero demand
            assert_eq!(forces, [0.0, 0.0], "{kind}");
            assert!(r.history.iter().all(|x| x.yaw_moment_demand_nm == 0.0));
        } else {
            assert!(forces.iter().all(|&f| f <= 7200.0), "{kind}: {forces:?}");
        }
    }
}

/// A window-like drive on the Rav-TVD: steering in, then the controller switched on by the
/// driver's flag (not by the scene), recorded by the replay plugin.
fn drive_with_the_controller_switched_on(switch_on: bool) -> tvdsim_engine::replay::Replay {
    use tvdsim_engine::replay::{Recording, ReplayPlugin};
    use tvdsim_engine::sim::{CommandSource, SimClock, headless_app};
    use tvdsim_engine::vehicle::DriveCommand;

    let mut s = step_steer(DrivelineKind::RavTvd, false);
    s.maneuver.launch_s = 0.0;
    s.duration_s = 60.0;
    let mut app = headless_app(&s, build_car(&s).unwrap(), |app| {
        app.add_plugins(ReplayPlugin)
            .insert_resource(Recording::new(20));
    });
    let mut drive = |yaw_control: bool, steer_deg: f64, updates: usize| {
        app.insert_resource(CommandSource::Driver);
        app.insert_resource(DriveCommand {
            target_speed_kmh: 60.0,
            steer_deg,
            yaw_control,
            ..DriveCommand::default()
        });
        for _ in 0..updates {
            app.update();
        }
    };
    drive(false, 0.0, 60);
    drive(false, 2.0, 10);
    drive(switch_on, 2.0, 20);
    let tick = app.world().resource::<SimClock>().tick;
    app.world().resource::<Recording>().to_replay(tick)
}

#[test]
fn a_replay_records_the_controller_flag_and_re_simulates_bit_for_bit() {
    use std::path::Path;
    use tvdsim_engine::replay::{Replay, first_divergence, resimulate};

    let on = drive_with_the_controller_switched_on(true);
    let bytes = on.to_bytes();
    let back = Replay::from_bytes(&bytes, Path::new("mem")).unwrap();
    assert!(back == on, "the flag must survive the file");
    let commands = &back.segments[0].commands;
    assert!(commands.iter().any(|(_, c)| c.yaw_control));
    assert!(commands.iter().any(|(_, c)| !c.yaw_control));
    let again = resimulate(&back).unwrap();
    let samples: Vec<_> = again.into_iter().map(|(_, s)| s).collect();
    assert_eq!(first_divergence(&back, &samples), None);
    // and the flag is what made the drive differ: without it the same drive ends elsewhere
    let off = drive_with_the_controller_switched_on(false);
    let last = |r: &Replay| r.segments[0].samples.last().unwrap().values;
    assert_ne!(last(&on), last(&off));
}

#[test]
fn a_scene_with_a_bad_control_field_names_the_file_place_field_and_what_is_allowed() {
    use std::path::Path;
    use tvdsim_engine::scene::parse_scene;

    let path = Path::new("scenes/bad_control.ron");
    // a gain out of range: the field, its line and the allowed range
    let text = "(\n    control: (\n        mode: YawRate,\n        kp: -2.0,\n    ),\n)";
    let e = parse_scene(text, path).unwrap_err();
    assert_eq!(e.field, "control.kp", "{e}");
    assert_eq!(e.line, 4, "{e}");
    assert!(e.allowed.contains("0 <= kp <= 20"), "{e}");
    assert!(e.to_string().contains("bad_control.ron"), "{e}");
    // an unknown mode: the modes there are
    let e = parse_scene("(control: (mode: Yaw))", path).unwrap_err();
    assert_eq!(e.field, "control.mode", "{e}");
    assert!(
        e.allowed.contains("Off") && e.allowed.contains("YawRate"),
        "{e}"
    );
    // an oversteering target is refused (its reference has a pole at the critical speed)
    let e = parse_scene(
        "(control: (mode: YawRate, understeer_gradient_deg_per_g: Some(-1.0)))",
        path,
    )
    .unwrap_err();
    assert_eq!(e.field, "control.understeer_gradient_deg_per_g", "{e}");
    // and a good one loads with its values
    let s = parse_scene(
        "(control: (mode: YawRate, understeer_gradient_deg_per_g: Some(2.5)))",
        path,
    )
    .unwrap();
    assert_eq!(s.control.mode, ControlMode::YawRate);
    assert_eq!(s.control.understeer_gradient_deg_per_g, Some(2.5));
}

/// Root cause: the feedback gain, scheduled only by the model's inverse steady gain, stayed as
/// high at 20 km/h as at 80 while the tires' relaxation lag sigma / v grew fourfold: the Rav-TVD's
/// B2 cycled between open and 7200 N at about 25 Hz (total variation 75 kN in 0.55 s). The gains
/// now shrink with v below `full_gain_speed_mps`.
/// B2's total variation (N) between 1.45 and 2.0 s of a launch from rest with 4 degrees of steer
/// from 1 s, the controller on (it switches on at 5 m/s, about 1.4 s), and the speeds there.
fn low_speed_brake_variation_n(full_gain_speed_mps: f64) -> (f64, f64, f64) {
    let mut s = step_steer(DrivelineKind::RavTvd, true);
    s.maneuver.launch_s = 0.0;
    s.maneuver.target_speed_kmh = Schedule::constant(40.0);
    s.maneuver.steer_deg = Schedule {
        initial: 0.0,
        points: vec![(1.0, 0.0), (1.1, 4.0)],
        interpolation: Interpolation::Linear,
    };
    s.control.full_gain_speed_mps = full_gain_speed_mps;
    let r = run(&s);
    let part: Vec<_> = r
        .history
        .iter()
        .filter(|x| (1.45..2.0).contains(&x.t_s))
        .collect();
    let total: f64 = part
        .windows(2)
        .map(|w| (w[1].actuators[1].force_n - w[0].actuators[1].force_n).abs())
        .sum();
    (total, part[0].speed_kmh, part[part.len() - 1].speed_kmh)
}

#[test]
fn at_low_speed_the_controlled_brake_does_not_cycle() {
    // two full strokes (open -> 7200 N -> open, twice) is all a settling brake needs
    let limit_n = 4.0 * 7200.0;
    let (total_n, v0, v1) = low_speed_brake_variation_n(15.0);
    eprintln!("B2 total variation {total_n:.0} N over {v0:.0}-{v1:.0} km/h");
    assert!(total_n < limit_n, "B2 cycles: total variation {total_n} N");
    // the root cause, shown: full gain down to 1 m/s (the schedule as it was) cycles
    let (old_n, _, _) = low_speed_brake_variation_n(1.0);
    eprintln!("with full gain down to 1 m/s: {old_n:.0} N");
    assert!(old_n > limit_n, "{old_n} N");
}

/// Accelerating, steer held straight, from 60 km/h on dry onto split-mu (ice under the left
/// wheels, dry under the right): the heading (degrees) after `after_s` seconds on the split.
/// The target speed's rise on the split (m/s^2): about what the ice side carries (the rear
/// wheel on ice, 2.6 kN at 0.1 of dry's friction, holds some 260 N, the same again through the
/// open differential to the dry wheel: 0.35 m/s^2 for the 1.5 t car), so the speed controller
/// asks for a little more than the ice wheel holds.
const ACCEL: f64 = 0.4;
fn split_mu_heading_deg(kind: DrivelineKind, control: bool, after_s: f64) -> (f64, RunResult) {
    use tvdsim_engine::scene::launch_distance_m;
    use tvdsim_engine::vehicle::SurfaceSpec;
    let mut s = Scene {
        name: format!("split-mu-{kind}-{control}"),
        ..Scene::default()
    };
    s.driveline = DrivelineSpec::default_for(kind);
    s.duration_s = after_s;
    s.maneuver.launch_s = 14.0;
    // 60 km/h at t = 0 (the launch ramps the target so the rear-driven car does not spin), then
    // a target that rises at ACCEL.
    s.maneuver.target_speed_kmh = Schedule {
        initial: 0.0,
        points: vec![
            (-14.0, 0.0),
            (-3.0, 60.0),
            (0.0, 60.0),
            (4.0, 60.0 + 3.6 * 4.0 * ACCEL),
        ],
        interpolation: Interpolation::Linear,
    };
    s.surface = SurfaceSpec::named("split_mu").unwrap();
    // The split begins where the car is at t = 0 (it drives onto it at 60 km/h).
    let x0 = launch_distance_m(60.0, 14.0) - 3.0 * 0.5 * 60.0 / 3.6;
    for r in &mut s.surface.regions {
        r.x_m.0 = x0;
    }
    if control {
        s.control.mode = ControlMode::YawRate;
        s.control.understeer_gradient_deg_per_g = Some(1.0);
    }
    let r = run(&s);
    let last = r.history.last().unwrap();
    (last.heading_deg, r)
}

#[test]
fn on_split_mu_the_controller_keeps_the_heading() {
    // Ice under the left wheels, dry under the right, the speed controller asking a little more
    // than the ice wheel holds: with the controller on, asked for no yaw rate (steer 0), every TVD
    // keeps the heading within half a degree over 4 s on the split. It can only do so by not
    // feeding the ice wheel: a TVD moves torque between the wheels, and torque moved to a
    // spinning wheel spins it faster (the allocator refuses it; before it did, the controller
    // turned the car 2 degrees, against 0.26 for the passive car).
    for kind in [
        DrivelineKind::SpcTvd,
        DrivelineKind::StcTvd,
        DrivelineKind::RavTvd,
    ] {
        let (passive, rp) = split_mu_heading_deg(kind, false, 4.0);
        let (controlled, rc) = split_mu_heading_deg(kind, true, 4.0);
        let ice = |r: &RunResult| r.history.last().unwrap().wheels[2].mu_scale;
        let v = |r: &RunResult| r.history.last().unwrap().speed_kmh;
        println!(
            "{kind}: heading after 4 s on split-mu: passive {passive:.3} deg, controlled \
             {controlled:.3} deg; speed {:.1} / {:.1} km/h",
            v(&rp),
            v(&rc),
        );
        assert_eq!(ice(&rc), 0.1, "{kind}: the left rear wheel is on the ice");
        assert!(
            v(&rc) > 64.0,
            "{kind}: the car accelerated ({} km/h)",
            v(&rc)
        );
        assert!(
            controlled.abs() < 0.5,
            "{kind}: controlled heading {controlled}"
        );
    }
}
