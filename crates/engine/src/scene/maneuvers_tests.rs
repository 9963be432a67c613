//! The maneuver kinds in scene files: they parse with their standards' defaults, and a bad
//! field is an error at its file:line:col with what is allowed.

use super::maneuvers::{ManeuverKind, SineWithDwell, SteadyCircle, SteerDirection};
use super::tests::{assert_at, err, parse};

#[test]
fn a_kind_with_only_some_fields_takes_the_standards_defaults_for_the_rest() {
    let s = parse("(maneuver: (kind: SteadyCircle((radius_m: 60.0, direction: Right))))").unwrap();
    assert_eq!(
        s.maneuver.kind,
        ManeuverKind::SteadyCircle(SteadyCircle {
            radius_m: 60.0,
            direction: SteerDirection::Right,
            ..SteadyCircle::default()
        })
    );
    let s = parse("(maneuver: (launch_s: 17, kind: SineWithDwell(())), duration_s: 6.0)").unwrap();
    assert_eq!(
        s.maneuver.kind,
        ManeuverKind::SineWithDwell(SineWithDwell::default())
    );
    // No kind: the schedules, as every scene before the kinds existed.
    assert_eq!(parse("()").unwrap().maneuver.kind, ManeuverKind::Schedules);
}

#[test]
fn bad_maneuver_fields_are_errors_at_their_position() {
    // A radius below the range: at the field's name, with the range.
    let e = err("(maneuver: (\n  kind: SteadyCircle((\n    radius_m: 5.0))))");
    assert_at(&e, 3, 5, "maneuver.kind.radius_m");
    assert!(e.allowed.contains("10 <= value <= 500 m"), "{e}");
    // A steer rate outside ISO 7401's 200..500 deg/s.
    let text = "(maneuver: (kind: StepSteer((steer_rate_degps: 50.0))))";
    let e = err(text);
    assert_at(
        &e,
        1,
        col(text, "steer_rate"),
        "maneuver.kind.steer_rate_degps",
    );
    assert!(e.allowed.contains("ISO 7401"), "{e}");
    // An amplitude past 45 degrees at the road wheels at the scene's own steering ratio.
    let text = "(vehicle: (steering_ratio: 10.0), maneuver: (kind: SineWithDwell((amplitude_deg: \
                500.0))), duration_s: 6.0)";
    let e = err(text);
    assert_at(&e, 1, col(text, "amplitude"), "maneuver.kind.amplitude_deg");
    assert!(e.allowed.contains("450 degrees"), "{e}");
    // A sine with dwell that would end before 1.75 s past its completion of steer.
    let e = err("(maneuver: (kind: SineWithDwell(())),\nduration_s: 4.0)");
    assert_at(&e, 2, 1, "duration_s");
    assert!(e.allowed.contains("duration_s >= 4.679"), "{e}");
    // An unknown kind lists the kinds.
    let text = "(maneuver: (kind: Slalom(())))";
    let e = err(text);
    assert_at(&e, 1, col(text, "Slalom"), "maneuver.kind");
    assert!(e.allowed.contains("DoubleLaneChange"), "{e}");
    assert!(e.message.contains("unknown maneuver kind `Slalom`"), "{e}");
    // An unknown field of a kind lists the kind's fields.
    let e = err("(maneuver: (kind: DoubleLaneChange((speed_kmh: 50.0))))");
    assert_eq!(e.field, "maneuver.kind.speed_kmh");
    assert!(e.allowed.contains("entry_speed_kmh"), "{e}");
    // A steering ratio outside passenger cars' range.
    let text = "(vehicle: (steering_ratio: 2.0))";
    let e = err(text);
    assert_at(&e, 1, col(text, "steering_ratio"), "vehicle.steering_ratio");
}

/// The 1-based column of `what` in a one-line scene.
fn col(text: &str, what: &str) -> usize {
    text.find(what).expect("in the text") + 1
}

#[test]
fn a_kind_whose_launch_is_too_short_to_reach_its_speed_is_refused_with_the_launch_it_needs() {
    // 80 km/h at 1.5 m/s^2 takes 14.8 s, plus 2 s at speed: the default 6 s launch would have
    // the car still accelerating at t = 0.
    let e = parse("(maneuver: (kind: StepSteer(())))").unwrap_err();
    assert_eq!(e.field, "maneuver.launch_s");
    assert!(e.allowed.contains("launch_s >= 16.8 s"), "{e:?}");
    assert!(parse("(maneuver: (launch_s: 16.9, kind: StepSteer(())))").is_ok());
    // A lane change whose approach is shorter than the launch's run is refused too.
    let e = parse(
        "(maneuver: (launch_s: 30, kind: DoubleLaneChange((entry_speed_kmh: 100, approach_m: 300))))",
    )
    .unwrap_err();
    assert_eq!(e.field, "maneuver.kind.approach_m", "{e:?}");
}
