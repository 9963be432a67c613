//! The external-stepping core (`sim::Stepper`, `sim::BatchStepper`): a car driven from outside
//! tick by tick gives, bit for bit, what a headless run gives (the timeline's own commands: the
//! scene's `run_to_end`; any commands: the replay recorder's re-simulation), a reset gives a new
//! stepper's run, a batch gives each car its stepper's run, bad commands are typed errors, and a
//! yaw-moment request yaws the car its way.

use std::path::Path;

use crate::common::repo;

use tvdsim_engine::replay::{
    Recording, Replay, ReplayFiles, ReplayPlugin, first_divergence, resimulate, sample_every_ticks,
};
use tvdsim_engine::scene::{ControlMode, Scene, load_scene};
use tvdsim_engine::sim::{
    Actuators, BatchStepper, CommandError, Drive, SimClock, StepCommand, StepError, Stepper,
    build_car, maneuver_command, run_to_end,
};

fn scene(path: &str) -> Scene {
    load_scene(&repo(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A command at speed `kmh` with steer and actuators.
fn at_speed(kmh: f64, steer_deg: f64, actuators: Actuators) -> StepCommand {
    StepCommand {
        steer_deg,
        drive: Drive::TargetSpeedKmh(kmh),
        actuators,
    }
}

/// The whole run's telemetry and status as text: Rust prints an f64 as the shortest text that
/// reads back to the same bits, so equal text is equal bits for every sample field (the history,
/// the latest sample, the energy tally, the maneuver trace).
fn run_text(stepper: &Stepper) -> (String, String) {
    (
        format!("{:?}", stepper.telemetry()),
        format!("{:?}", stepper.status()),
    )
}

/// Steps the scene's own timeline commands (schedules kind) one tick at a time to the end.
fn step_the_timeline(stepper: &mut Stepper) {
    let scene = stepper.scene().clone();
    while !stepper.status().finished {
        let mut c = maneuver_command(&scene.maneuver, stepper.time_s());
        c.yaw_control = scene.control.is_on();
        stepper.step_drive_command(c, 1).unwrap();
    }
}

#[test]
fn a_stepper_fed_the_timeline_commands_gives_the_headless_run_bit_for_bit() {
    let mut controlled = scene("scenes/paper/rav_steer_5deg.ron");
    controlled.name = "stepper-rav-controlled".into();
    controlled.control.mode = ControlMode::YawRate;
    controlled.control.understeer_gradient_deg_per_g = Some(1.5);
    controlled.duration_s = 6.0;
    let mut od = scene("scenes/paper/sa_vs_od_5deg_od.ron");
    od.duration_s = 8.0;
    for mut s in [
        od,
        scene("scenes/paper/actuation_ravtvd_5deg_b1.ron"),
        controlled,
    ] {
        // every tick in the history, so every sample is compared
        s.output.sample_every_s = s.step_s;
        let run = run_to_end(&s, build_car(&s).unwrap(), |_| {}, |_| {});
        let mut stepper = Stepper::new(&s).unwrap();
        assert_eq!(stepper.tick(), 0);
        assert_eq!(stepper.time_s(), -s.maneuver.launch_s);
        assert!(stepper.sample().is_none());
        step_the_timeline(&mut stepper);
        let ticks = ((s.maneuver.launch_s + s.duration_s) / s.step_s).round() as u64;
        assert_eq!(stepper.tick(), ticks, "{}", s.name);
        assert_eq!(
            stepper.telemetry().history.len(),
            run.telemetry.history.len()
        );
        assert!(run.telemetry.history.len() as u64 >= ticks, "{}", s.name);
        let (telemetry, status) = run_text(&stepper);
        assert!(
            telemetry == format!("{:?}", run.telemetry),
            "{}: the stepper's telemetry differs from the headless run's",
            s.name
        );
        assert_eq!(status, format!("{:?}", run.status), "{}", s.name);
        assert_eq!(stepper.status().stop_reason, "reached the scene's duration");
    }
}

/// A drive with every kind of command, in steps of 20 ticks: a launch, yaw-moment requests of
/// both signs, drive torque, throttle, forces, the scene's controller.
fn varied_drive(stepper: &mut Stepper) {
    let max_torque = stepper.car().params.max_drive_torque_nm;
    let plan: Vec<(u32, StepCommand)> = vec![
        (40, at_speed(70.0, 0.0, Actuators::ForcesN([0.0; 2]))),
        (10, at_speed(70.0, 2.0, Actuators::YawMomentNm(1200.0))),
        (10, at_speed(70.0, 2.0, Actuators::YawMomentNm(-800.5))),
        (
            5,
            StepCommand {
                steer_deg: 1.0,
                drive: Drive::TorqueNm(0.37 * max_torque),
                actuators: Actuators::YawMomentNm(2500.0),
            },
        ),
        (
            5,
            StepCommand {
                steer_deg: -1.5,
                drive: Drive::Throttle(0.2),
                actuators: Actuators::ForcesN([1500.0, 0.0]),
            },
        ),
        (10, at_speed(65.0, 3.0, Actuators::YawControl)),
        (
            5,
            StepCommand {
                steer_deg: 0.5,
                drive: Drive::TorqueNm(-40.25),
                actuators: Actuators::ForcesN([0.0, 3000.0]),
            },
        ),
    ];
    for (steps, command) in plan {
        for _ in 0..steps {
            stepper.step(&command, 20).unwrap();
        }
    }
}

#[test]
fn a_stepper_drive_recorded_by_the_replay_recorder_re_simulates_bit_for_bit() {
    let mut s = scene("scenes/paper/rav_steer_5deg.ron");
    s.name = "stepper-recorded".into();
    s.duration_s = 60.0;
    let every = sample_every_ticks(&s);
    let mut stepper = Stepper::with_setup(&s, |app| {
        app.add_plugins(ReplayPlugin)
            .insert_resource(Recording::new(every));
    })
    .unwrap();
    varied_drive(&mut stepper);
    let first_ticks = stepper.tick();
    // a reset: the recording's second segment, a fresh run
    stepper.reset();
    assert_eq!(stepper.tick(), 0);
    varied_drive(&mut stepper);
    let replay = stepper
        .world()
        .resource::<Recording>()
        .to_replay(stepper.tick());
    assert_eq!(replay.segments.len(), 2);
    assert_eq!(replay.segments[0].header.end_tick, Some(first_ticks));
    let commands = &replay.segments[1].commands;
    assert!(
        commands
            .iter()
            .any(|(_, c)| c.yaw_moment_nm == Some(-800.5))
    );
    assert!(
        commands
            .iter()
            .any(|(_, c)| c.drive_torque_nm == Some(-40.25))
    );
    assert!(commands.iter().any(|(_, c)| c.yaw_control));
    assert!(replay.segments[1].samples.len() > 40);

    // the file round-trips, in memory and on disk
    let back = Replay::from_bytes(&replay.to_bytes(), Path::new("mem.tvdr")).unwrap();
    assert!(back == replay, "the replay must survive its bytes");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stepper.tvdr");
    replay.write_new(&path).unwrap();
    let read = Replay::read(&path).unwrap();
    assert!(read == replay);

    let again = resimulate(&read).unwrap();
    let samples: Vec<_> = again.into_iter().map(|(_, s)| s).collect();
    assert_eq!(first_divergence(&read, &samples), None);

    // and the recorded commands are what made the drive: the same drive without the yaw moments
    // ends elsewhere
    let mut changed = read.clone();
    for (_, c) in &mut changed.segments[1].commands {
        if let Some(m) = &mut c.yaw_moment_nm {
            *m = -*m;
        }
    }
    let again = resimulate(&changed).unwrap();
    let samples: Vec<_> = again.into_iter().map(|(_, s)| s).collect();
    let d = first_divergence(&changed, &samples).expect("opposite moments, another drive");
    assert!(d.starts_with("segment 2"), "{d}");
}

#[test]
fn a_reset_gives_a_new_steppers_run_bit_for_bit() {
    let mut s = scene("scenes/paper/actuation_spctvd_5deg_c1.ron");
    s.duration_s = 3.0;
    s.maneuver.launch_s = 2.0;
    s.output.sample_every_s = s.step_s;
    let episode = |stepper: &mut Stepper| {
        let mut k = 0u32;
        while !stepper.status().finished {
            let m = 1500.0 * (f64::from(k) * 0.3).sin();
            stepper
                .step(&at_speed(60.0, 2.0, Actuators::YawMomentNm(m)), 7)
                .unwrap();
            k += 1;
        }
        run_text(stepper)
    };
    let mut stepper = Stepper::new(&s).unwrap();
    let first = episode(&mut stepper);
    // the run is over: a step is refused, naming why, and changes nothing
    let e = stepper
        .step(&StepCommand::default(), 1)
        .expect_err("the run is over");
    assert_eq!(
        e,
        StepError::RunOver {
            ticks: 1000,
            reason: "reached the scene's duration".into()
        }
    );
    assert_eq!(run_text(&stepper), first);
    stepper.reset();
    assert_eq!(stepper.tick(), 0);
    assert!(stepper.sample().is_none());
    let second = episode(&mut stepper);
    assert!(second == first, "the second episode differs from the first");
    let fresh = episode(&mut Stepper::new(&s).unwrap());
    assert!(fresh == first, "a new stepper's episode differs");
    // a reset before the first tick, and in the middle of a run, too
    let mut stepper = Stepper::new(&s).unwrap();
    stepper.reset();
    assert!(episode(&mut stepper) == first);
    let mut stepper = Stepper::new(&s).unwrap();
    stepper
        .step(&at_speed(80.0, 5.0, Actuators::ForcesN([0.0, 4000.0])), 300)
        .unwrap();
    stepper.reset();
    assert!(episode(&mut stepper) == first);
}

#[test]
fn a_bad_command_is_a_typed_error_naming_the_field_and_changes_nothing() {
    let s = scene("scenes/paper/rav_steer_5deg.ron");
    let mut stepper = Stepper::new(&s).unwrap();
    stepper
        .step(&at_speed(30.0, 1.0, Actuators::ForcesN([0.0; 2])), 5)
        .unwrap();
    let before = run_text(&stepper);
    let max_torque = stepper.car().params.max_drive_torque_nm;
    let base = at_speed(30.0, 0.0, Actuators::ForcesN([0.0; 2]));
    let cases = [
        (
            StepCommand {
                steer_deg: 45.5,
                ..base
            },
            "steer_deg",
            "-45 <= steer_deg <= 45 degrees",
        ),
        (
            StepCommand {
                steer_deg: f64::NAN,
                ..base
            },
            "steer_deg",
            "steer lock",
        ),
        (
            StepCommand {
                drive: Drive::TargetSpeedKmh(-1.0),
                ..base
            },
            "target_speed_kmh",
            "0 <= target_speed_kmh <= 250 km/h",
        ),
        (
            StepCommand {
                drive: Drive::Throttle(1.5),
                ..base
            },
            "throttle",
            "-1 <= throttle <= 1",
        ),
        (
            StepCommand {
                drive: Drive::Throttle(f64::NAN),
                ..base
            },
            "throttle",
            "-1 <= throttle <= 1",
        ),
        (
            StepCommand {
                drive: Drive::TorqueNm(max_torque * 1.01),
                ..base
            },
            "drive_torque_nm",
            "drive-torque limit",
        ),
        (
            StepCommand {
                actuators: Actuators::ForcesN([0.0, -1.0]),
                ..base
            },
            "actuator_n[1]",
            "0 <= actuator_n[1] <= 50000 N",
        ),
        (
            StepCommand {
                actuators: Actuators::ForcesN([f64::INFINITY, 0.0]),
                ..base
            },
            "actuator_n[0]",
            "0 <= actuator_n[0] <= 50000 N",
        ),
        (
            StepCommand {
                actuators: Actuators::YawMomentNm(f64::NEG_INFINITY),
                ..base
            },
            "yaw_moment_nm",
            "a finite yaw moment",
        ),
        (
            StepCommand {
                actuators: Actuators::YawMomentNm(f64::NAN),
                ..base
            },
            "yaw_moment_nm",
            "a finite yaw moment",
        ),
    ];
    for (command, field, allowed) in cases {
        match stepper.step(&command, 3) {
            Err(StepError::Command(CommandError {
                field: f,
                allowed: a,
                ..
            })) => {
                assert_eq!(f, field, "{command:?}");
                assert!(a.contains(allowed), "{field}: {a}");
            }
            other => panic!("{command:?}: {other:?}"),
        }
    }
    let e = stepper.step(&base, 0).unwrap_err();
    assert_eq!(e, StepError::ZeroTicks);
    assert!(e.to_string().contains("allowed: 1 or more"), "{e}");
    let e = stepper
        .step(
            &StepCommand {
                steer_deg: 90.0,
                ..base
            },
            1,
        )
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "command field steer_deg = 90 is out of range (allowed: -45 <= steer_deg <= 45 degrees \
         at the road wheels, the steer lock)"
    );
    // nothing ran, nothing changed
    assert_eq!(stepper.tick(), 5);
    assert_eq!(run_text(&stepper), before);
    // the limits' edges are allowed
    stepper
        .step(
            &StepCommand {
                steer_deg: -45.0,
                drive: Drive::TorqueNm(-max_torque),
                actuators: Actuators::ForcesN([50_000.0, 0.0]),
            },
            1,
        )
        .unwrap();

    // a batch: one command per car, and a bad one names its car
    let mut batch = BatchStepper::new(&[s.clone(), s.clone()]).unwrap();
    let e = batch.step(&[base], 1).unwrap_err();
    assert_eq!(
        e,
        StepError::CommandCount {
            commands: 1,
            cars: 2
        }
    );
    let bad = StepCommand {
        drive: Drive::Throttle(-2.0),
        ..base
    };
    match batch.step(&[base, bad], 1).unwrap_err() {
        StepError::CarCommand { car: 1, error } => assert_eq!(error.field, "throttle"),
        other => panic!("{other:?}"),
    }
    assert_eq!(batch.car(0).unwrap().tick(), 0);
    let e = batch.reset_car(2, &s).unwrap_err();
    assert!(e.to_string().contains("no car 2"), "{e}");
    let mut fine = s.clone();
    fine.step_s = 0.001;
    let e = batch.reset_car(0, &fine).unwrap_err();
    assert!(e.to_string().contains("step_s 0.001 s"), "{e}");
    let e = BatchStepper::new(&[s.clone(), fine]).unwrap_err();
    assert!(e.to_string().contains("car 1"), "{e}");
    assert!(BatchStepper::new(&[]).is_err());
}

/// Car `i`'s command at step `k`: each car its own drive, every kind of command among them.
fn car_command(i: usize, k: u32) -> StepCommand {
    let t = f64::from(k);
    let launch = k < 60;
    let speed = 50.0 + 10.0 * i as f64;
    if launch {
        return at_speed(speed, 0.0, Actuators::ForcesN([0.0; 2]));
    }
    match i % 4 {
        0 => at_speed(speed, 2.0, Actuators::YawMomentNm(1000.0 * (0.2 * t).sin())),
        1 => StepCommand {
            steer_deg: 3.0 * (0.1 * t).sin(),
            drive: Drive::TorqueNm(60.0),
            actuators: Actuators::ForcesN([if k % 20 < 10 { 2000.0 } else { 0.0 }, 0.0]),
        },
        2 => at_speed(speed, 4.0, Actuators::YawControl),
        _ => StepCommand {
            steer_deg: -2.0,
            drive: Drive::Throttle(0.1),
            actuators: Actuators::YawMomentNm(-700.0),
        },
    }
}

#[test]
fn a_batch_stepper_gives_each_car_its_steppers_run_bit_for_bit_through_resets() {
    let short = |path: &str, duration_s: f64| {
        let mut s = scene(path);
        s.duration_s = duration_s;
        s.maneuver.launch_s = 2.0;
        s.output.sample_every_s = s.step_s;
        s
    };
    let rav = short("scenes/paper/rav_steer_5deg.ron", 4.0);
    let spc = short("scenes/paper/actuation_spctvd_5deg_c1.ron", 4.0);
    let od = short("scenes/paper/sa_vs_od_5deg_od.ron", 4.0);
    let split = short("scenes/surfaces/split_mu_launch.ron", 4.0);
    // ends early: its slot is reset while the others run on
    let early = short("scenes/paper/rav_b1_no_steer.ron", 1.0);
    let scenes = vec![rav.clone(), spc.clone(), early.clone(), split.clone()];
    let mut batch = BatchStepper::new(&scenes).unwrap();
    let mut solos: Vec<Stepper> = scenes.iter().map(|s| Stepper::new(s).unwrap()).collect();
    // (step, car, scene): car 1 gets another scene, car 0 its own again, car 2 once it ended
    let resets = [
        (70, 1, od.clone()),
        (100, 0, rav.clone()),
        (140, 2, spc.clone()),
    ];
    let mut steps = [0u32; 4];
    let mut compared = 0;
    for k in 0..260 {
        for (at, i, s) in &resets {
            if *at == k {
                if *i == 2 {
                    assert!(
                        batch.car(2).unwrap().status().finished,
                        "the early car ended"
                    );
                }
                batch.reset_car(*i, s).unwrap();
                solos[*i] = Stepper::new(s).unwrap();
                steps[*i] = 0;
            }
        }
        let commands: Vec<StepCommand> = (0..4).map(|i| car_command(i, steps[i])).collect();
        batch.step(&commands, 10).unwrap();
        for (i, solo) in solos.iter_mut().enumerate() {
            if !solo.status().finished {
                solo.step(&commands[i], 10).unwrap();
            }
            steps[i] += 1;
            let car = batch.car(i).unwrap();
            assert_eq!(car.tick(), solo.tick(), "car {i} at step {k}");
            assert!(
                format!("{:?}", car.sample()) == format!("{:?}", solo.sample()),
                "car {i} at step {k}: the batch's sample differs from its stepper's"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 4 * 260);
    for (i, solo) in solos.iter().enumerate() {
        let car = batch.car(i).unwrap();
        assert!(
            format!("{:?}", car.telemetry()) == format!("{:?}", solo.telemetry()),
            "car {i}: the batch's telemetry differs from its stepper's"
        );
        assert_eq!(
            format!("{:?}", car.status()),
            format!("{:?}", solo.status())
        );
    }
    // every car's last run reached its scene's end (1200 ticks of 5 ms), and each kind of command
    // took part
    assert!(batch.cars().all(|c| c.status().finished));
    assert_eq!(batch.car(1).unwrap().scene().name, od.name);
    assert!(batch.car(3).unwrap().telemetry().history.len() >= 1200);
}

/// What a yaw-moment request did to the Rav-TVD at 80 km/h, straight, after 1 s of it.
struct RequestResponse {
    /// Yaw rate at the end (deg/s).
    yaw_rate_degps: f64,
    /// The single-track model's steady yaw rate for the requested moment (deg/s).
    model_degps: f64,
    /// The yaw moment the four tires' longitudinal forces make about the CG (N m).
    tire_moment_nm: f64,
    /// The actuators' forces (N).
    forces_n: [f64; 2],
}

fn yaw_under_request(moment_nm: f64) -> RequestResponse {
    let mut s = scene("scenes/paper/rav_steer_5deg.ron");
    s.duration_s = 60.0;
    let mut stepper = Stepper::new(&s).unwrap();
    let straight = at_speed(80.0, 0.0, Actuators::ForcesN([0.0; 2]));
    // the launch: up to speed and settled (30 s)
    for _ in 0..300 {
        stepper.step(&straight, 20).unwrap();
    }
    let v = stepper.sample().unwrap().speed_kmh;
    assert!((v - 80.0).abs() < 1.0, "{v} km/h");
    for _ in 0..50 {
        stepper
            .step(&at_speed(80.0, 0.0, Actuators::YawMomentNm(moment_nm)), 4)
            .unwrap();
    }
    let sample = stepper.sample().unwrap();
    let car = stepper.car();
    let model = &car.yaw_control.model;
    let steady_radps = moment_nm / model.moment_per_yaw_rate(sample.speed_kmh / 3.6);
    // ISO: a right wheel (fr, rr) driving harder than its left one turns the car left; the wheels
    // point straight ahead (no steer)
    let w = &sample.wheels;
    let half_track = 0.5 * car.params.track_m;
    RequestResponse {
        yaw_rate_degps: sample.yaw_rate_degps,
        model_degps: steady_radps.to_degrees(),
        tire_moment_nm: ((w[1].fx_n - w[0].fx_n) + (w[3].fx_n - w[2].fx_n)) * half_track,
        forces_n: sample.actuators.map(|a| a.force_n),
    }
}

#[test]
fn a_yaw_moment_request_yaws_the_car_its_way_by_what_the_single_track_model_predicts() {
    let none = yaw_under_request(0.0);
    // no request, no moment: straight on, both actuators open
    assert!(
        none.yaw_rate_degps.abs() < 0.05,
        "{} deg/s",
        none.yaw_rate_degps
    );
    assert_eq!(none.forces_n, [0.0, 0.0]);
    for m in [150.0, -150.0] {
        let r = yaw_under_request(m);
        // one actuator pressed, below the controller's force limit, the other open (their
        // moments oppose)
        let pressed: Vec<f64> = r.forces_n.into_iter().filter(|&f| f > 0.0).collect();
        assert!(
            pressed.len() == 1 && pressed[0] < 7200.0,
            "{m} N m: {:?}",
            r.forces_n
        );
        // the tires make the moment asked for (the allocator's transfer is quasi-static)
        let made = r.tire_moment_nm / m;
        assert!(
            (0.9..1.1).contains(&made),
            "{m} N m: the tires make {} N m",
            r.tire_moment_nm
        );
        // it turns the car its way, by what the car's own single-track model gives a steady
        // moment of that size (its cornering stiffnesses at the static loads, no roll or
        // compliance: within 25 %)
        assert!(
            r.yaw_rate_degps * m > 0.0,
            "{m} N m: {} deg/s",
            r.yaw_rate_degps
        );
        let ratio = r.yaw_rate_degps / r.model_degps;
        assert!(
            (0.8..1.25).contains(&ratio),
            "{m} N m: yaw rate {} deg/s, the single-track model's steady {} deg/s",
            r.yaw_rate_degps,
            r.model_degps
        );
    }
    // past the driveline's envelope the allocator holds the force at its limit (the scene's
    // `control.max_actuator_force_n`, 7200 N), and the tires make less than was asked
    let r = yaw_under_request(800.0);
    assert_eq!(r.forces_n, [0.0, 7200.0]);
    assert!(
        r.tire_moment_nm > 150.0 && r.tire_moment_nm < 400.0,
        "{} N m",
        r.tire_moment_nm
    );
}

#[test]
fn a_stepper_is_the_cars_clock() {
    let s = scene("scenes/paper/rav_steer_5deg.ron");
    let mut stepper = Stepper::new(&s).unwrap();
    let out = stepper.step(&StepCommand::default(), 20).unwrap();
    assert_eq!((out.ticks, out.finished), (20, false));
    assert_eq!(stepper.world().resource::<SimClock>().tick, 20);
    assert_eq!(stepper.time_s(), 20.0 * 0.005 - s.maneuver.launch_s);
    assert_eq!(stepper.sample().unwrap().t_s, stepper.time_s());
    // a step past the end stops at the run's last tick
    let total = ((s.maneuver.launch_s + s.duration_s) / s.step_s).round() as u64;
    let out = stepper
        .step(&StepCommand::default(), u32::try_from(total).unwrap())
        .unwrap();
    assert_eq!(u64::from(out.ticks), total - 20);
    assert!(out.finished);
    assert_eq!(stepper.tick(), total);
}

/// The command records of a replay file's first segment begin here (after the magic, version,
/// header length, header and command count).
fn first_command_at(bytes: &[u8]) -> usize {
    let header_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    16 + header_len + 8
}

fn with_valid_crc(bytes: &mut [u8]) {
    let body_end = bytes.len() - 12;
    let crc = crc32fast::hash(&bytes[..body_end]);
    bytes[body_end..body_end + 4].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn version_3_replays_read_as_before_and_version_4_refuses_unknown_command_flags() {
    let old_path = repo("tests/replays/rav_step_steer.tvdr");
    let old_bytes = std::fs::read(&old_path).unwrap();
    assert_eq!(&old_bytes[8..12], &3u32.to_le_bytes(), "a version 3 file");
    let old = Replay::read(&old_path).unwrap();
    assert!(
        old.segments[0]
            .commands
            .iter()
            .all(|(_, c)| { c.yaw_moment_nm.is_none() && c.drive_torque_nm.is_none() })
    );
    // written again (version 5: the header's list of embedded files, empty for the built-in
    // tire, is all that is added), it reads back the same drive, its records 49 bytes each as
    // before
    let new_bytes = old.to_bytes();
    assert_eq!(&new_bytes[8..12], &5u32.to_le_bytes());
    assert_eq!(new_bytes.len(), old_bytes.len() + br#","files":[]"#.len());
    let back = Replay::from_bytes(&new_bytes, Path::new("v5.tvdr")).unwrap();
    assert!(back.segments == old.segments && back.tool_version == old.tool_version);
    assert_eq!(old.files, ReplayFiles::OnDisk { format_version: 3 });
    assert_eq!(back.files, ReplayFiles::Embedded(Default::default()));
    // a version 3 file is read as its builds read it: only bits 0 and 1 of the flag byte
    let flag_at = first_command_at(&old_bytes) + 8 + 4 * 8;
    let mut v3 = old_bytes.clone();
    v3[flag_at] |= 0x04;
    with_valid_crc(&mut v3);
    assert!(Replay::from_bytes(&v3, Path::new("v3.tvdr")).unwrap() == old);
    // from version 4 on an unknown bit is refused at its byte
    let flag_at = first_command_at(&new_bytes) + 8 + 4 * 8;
    let mut v4 = new_bytes.clone();
    v4[flag_at] |= 0x10;
    with_valid_crc(&mut v4);
    let e = Replay::from_bytes(&v4, Path::new("v4.tvdr")).unwrap_err();
    assert_eq!(e.offset, flag_at, "{e}");
    assert!(e.what.contains("unknown bits"), "{e}");
    // and a yaw-moment bit whose value the file does not hold is a truncation, never a misread
    let mut v4 = new_bytes;
    v4[flag_at] |= 0x04;
    with_valid_crc(&mut v4);
    assert!(Replay::from_bytes(&v4, Path::new("v4.tvdr")).is_err());
}

#[test]
fn a_stepper_and_a_batch_step_on_another_thread_as_on_this_one() {
    fn send<T: Send>(t: T) -> T {
        t
    }
    let mut s = scene("scenes/paper/rav_steer_5deg.ron");
    s.duration_s = 2.0;
    let drive = |stepper: &mut Stepper| {
        for k in 0..50 {
            let m = if k % 2 == 0 { 300.0 } else { -300.0 };
            stepper
                .step(&at_speed(50.0, 1.0, Actuators::YawMomentNm(m)), 20)
                .unwrap();
        }
        run_text(stepper)
    };
    let mut here = Stepper::new(&s).unwrap();
    let expected = drive(&mut here);
    // built here, stepped and reset there, read here
    let there = send(Stepper::new(&s).unwrap());
    let (there, first, second) = std::thread::spawn(move || {
        let mut there = there;
        let first = drive(&mut there);
        there.reset();
        let second = drive(&mut there);
        (there, first, second)
    })
    .join()
    .unwrap();
    assert!(first == expected && second == expected);
    assert_eq!(there.tick(), 1000);
    let batch = send(BatchStepper::new(&[s.clone(), s]).unwrap());
    let batch = std::thread::spawn(move || {
        let mut batch = batch;
        let c = at_speed(50.0, 1.0, Actuators::ForcesN([0.0; 2]));
        batch.step(&[c, c], 20).unwrap();
        batch
    })
    .join()
    .unwrap();
    assert_eq!(batch.car(1).unwrap().tick(), 20);
}
