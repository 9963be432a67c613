//! Bad input to the exported functions: an fmi2Error or fmi2Discard with a logged message that
//! names the variable or argument and what is allowed, never a crash.

mod common;

use common::{DISCARD, ERROR, Fmu, OK, names_of, scene, unpack};
use tvdsim_fmu::FmuKind;

fn vehicle() -> (common::Unpacked, Fmu, f64) {
    let mut s = scene("scenes/everyday/constant_steer_circle.ron");
    s.duration_s = 0.02;
    let t0 = -s.maneuver.launch_s;
    let u = unpack(&FmuKind::Vehicle(Box::new(s)));
    let f = Fmu::new(&u).unwrap();
    (u, f, t0)
}

#[test]
fn a_nan_input_is_an_error_naming_it() {
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.set("steer_deg", f64::NAN), ERROR);
    let m = f.last_log();
    assert!(
        m.contains("steer_deg = NaN") && m.contains("allowed"),
        "{m}"
    );
    // After the error the instance takes a reset and runs again.
    assert_eq!(f.step(t0, 0.01), ERROR);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.step(t0, 0.01), OK, "{}", f.last_log());
}

#[test]
fn an_input_out_of_range_is_an_error_at_the_step() {
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.set("steer_deg", 200.0), OK);
    assert_eq!(f.step(t0, 0.01), ERROR);
    let m = f.last_log();
    assert!(
        m.contains("steer_deg = 200") && m.contains("steer lock"),
        "{m}"
    );
}

#[test]
fn a_zero_negative_or_partial_tick_step_is_an_error() {
    for (h, want) in [
        (0.0, "communicationStepSize = 0"),
        (-0.01, "communicationStepSize = -0.01"),
        (f64::NAN, "communicationStepSize = NaN"),
        (0.0075, "not a whole number of physics ticks"),
    ] {
        let (_u, f, t0) = vehicle();
        assert_eq!(f.start(t0), OK);
        assert_eq!(f.step(t0, h), ERROR, "h = {h}");
        let m = f.last_log();
        assert!(m.contains(want) && m.contains("allowed"), "{h}: {m}");
    }
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.step(t0 + 1.0, 0.01), ERROR);
    assert!(
        f.last_log().contains("currentCommunicationPoint"),
        "{}",
        f.last_log()
    );
}

#[test]
fn a_parameter_out_of_range_is_an_error_and_keeps_the_old_value() {
    let (_u, f, _) = vehicle();
    let before = f.get("mass_kg");
    assert_eq!(f.set("mass_kg", -5.0), ERROR);
    let m = f.last_log();
    assert!(
        m.contains("mass_kg = -5 is out of range") && m.contains("vehicle.mass_kg"),
        "{m}"
    );
    assert_eq!(f.get("mass_kg"), before);
    let (_u, f, _) = vehicle();
    assert_eq!(f.set_int("drive_mode", 7), ERROR);
    assert!(
        f.last_log().contains("drive_mode = 7 (allowed: 0 to 1"),
        "{}",
        f.last_log()
    );
}

#[test]
fn a_parameter_after_the_start_and_an_output_cannot_be_set() {
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.set("mass_kg", 1500.0), ERROR);
    assert!(f.last_log().contains("is a parameter"), "{}", f.last_log());
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    assert_eq!(f.set("speed_kmh", 3.0), ERROR);
    assert!(
        f.last_log().contains("speed_kmh is an output"),
        "{}",
        f.last_log()
    );
    let (_u, f, _) = vehicle();
    let vr = 100_000u32;
    let mut v = 0.0;
    // SAFETY: one value reference, one value.
    let s = unsafe { tvdsim_fmu::ffi::fmi2GetReal(f.c, &vr, 1, &mut v) };
    assert_eq!(s, ERROR);
    assert!(
        f.last_log()
            .contains("value reference 100000 (allowed: 0 to"),
        "{}",
        f.last_log()
    );
}

#[test]
fn a_step_past_the_end_of_the_run_is_a_discard() {
    let (_u, f, t0) = vehicle();
    assert_eq!(f.start(t0), OK);
    // The scene's launch and its 0.02 s: the run ends 10 ms into the step of 30 ms from 6.0 s.
    let mut t = t0;
    while t < 0.0 - 1e-9 {
        assert_eq!(f.step(t, 0.01), OK, "{}", f.last_log());
        t += 0.01;
    }
    assert_eq!(f.step(t, 0.01), OK);
    assert_eq!(f.step(t + 0.01, 0.03), DISCARD);
    assert!(f.last_log().contains("the run ended"), "{}", f.last_log());
    assert_eq!(f.step(t + 0.02, 0.01), DISCARD);
    assert!(f.last_log().contains("reset it"), "{}", f.last_log());
}

#[test]
fn a_missing_resource_or_another_fmus_guid_refuses_to_instantiate() {
    let (u, f, _) = vehicle();
    drop(f);
    let names = names_of(&u);
    std::fs::remove_file(u.dir.path().join("resources/scene.ron")).unwrap();
    let log = Fmu::with(u.dir.path(), &u.guid, 1, &names).err().unwrap();
    assert!(
        log.iter()
            .any(|(s, m)| *s == ERROR && m.contains("scene.ron") && m.contains("cannot read")),
        "{log:?}"
    );
    let empty = tempfile::tempdir().unwrap();
    let log = Fmu::with(empty.path(), &u.guid, 1, &names).err().unwrap();
    assert!(log[0].1.contains("tvdsim.txt"), "{log:?}");
    let (u, _f, _) = vehicle();
    let log = Fmu::with(u.dir.path(), "{0}", 1, &names).err().unwrap();
    assert!(
        log[0].1.contains("fmuGUID {0} is not this FMU's"),
        "{log:?}"
    );
    let log = Fmu::with(u.dir.path(), &u.guid, 0, &names).err().unwrap();
    assert!(log[0].1.contains("fmuType = 0"), "{log:?}");
}

#[test]
fn the_driveline_refuses_a_negative_actuator_force_and_a_bad_step() {
    let spec = tvdsim_fmu::read_driveline("Rav-TVD").unwrap();
    let u = unpack(&FmuKind::Driveline(spec));
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.set("step_s", 0.0), ERROR);
    assert!(
        f.last_log().contains("step_s = 0 (allowed"),
        "{}",
        f.last_log()
    );
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.set("i_sl", 3.0), ERROR);
    assert!(
        f.last_log().contains("i_sl = 3 is out of range"),
        "{}",
        f.last_log()
    );
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.start(0.0), OK);
    assert_eq!(f.set("actuator1_force_n", -1.0), OK);
    assert_eq!(f.step(0.0, 0.005), ERROR);
    assert!(
        f.last_log()
            .contains("actuator1_force_n = -1 (allowed: >= 0"),
        "{}",
        f.last_log()
    );
    let f = Fmu::new(&u).unwrap();
    assert_eq!(f.start(0.0), OK);
    assert_eq!(f.set("w1_speed_radps", f64::INFINITY), ERROR);
    assert_eq!(f.step(0.0, -1.0), ERROR);
}

#[test]
fn a_driveline_argument_that_does_not_read_names_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rav.ron");
    std::fs::write(&file, "(kind: Rav-TVD, config: 13)").unwrap();
    let e = tvdsim_fmu::read_driveline(file.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("rav.ron:1:") && e.contains("config"), "{e}");
    let e = tvdsim_fmu::read_driveline("XYZ").unwrap_err().to_string();
    assert!(
        e.contains("--driveline XYZ") && e.contains("Rav-TVD"),
        "{e}"
    );
    std::fs::write(
        &file,
        "// a Rav-TVD, configuration 3\n(kind: Rav-TVD, config: 3)",
    )
    .unwrap();
    let spec = tvdsim_fmu::read_driveline(file.to_str().unwrap()).unwrap();
    let tvdsim_engine::driveline::DrivelineSpec::RavTvd(p) = spec else {
        panic!("{spec:?}");
    };
    assert_eq!(p.config, 3);
}
