//! The maneuver kind's fields, and what each kind needs of the rest of the scene (its duration,
//! its launch).

use super::super::maneuvers::{
    LAUNCH_ACCEL_MPS2, LAUNCH_SETTLE_S, ManeuverKind, launch_distance_m, min_launch_s,
};
use super::super::schema::Scene;
use super::FieldError;
use super::checks::range;

/// The largest road-wheel angle a kind may ask for (degrees), as for the steer schedules.
const MAX_ROAD_WHEEL_DEG: f64 = super::limits::MAX_STEER_DEG;

/// The maneuver kind's fields: each within the range its doc gives, and what the kind needs of
/// the scene (a sine with dwell must run 1.75 s past its completion of steer).
pub(super) fn maneuver_kind(s: &Scene) -> Result<(), FieldError> {
    let (kind, _) = field!(s.maneuver.kind);
    let at = |(f, &x): (&str, &f64)| (format!("{kind}.{f}"), x);
    let within = |(f, x): (String, f64), lo: f64, hi: f64, unit: &str| {
        range(
            &f,
            x,
            (lo..=hi).contains(&x),
            format!("{lo} <= value <= {hi} {unit}"),
        )
    };
    let above = |(f, x): (String, f64), lo: f64, hi: f64, unit: &str| {
        range(
            &f,
            x,
            x > lo && x <= hi,
            format!("{lo} < value <= {hi} {unit}"),
        )
    };
    let ratio = s.vehicle.steering_ratio;
    let wheel_angle = |(f, x): (String, f64)| {
        range(
            &f,
            x,
            x > 0.0 && x / ratio <= MAX_ROAD_WHEEL_DEG,
            format!(
                "a steering-wheel angle > 0 and <= {} degrees ({MAX_ROAD_WHEEL_DEG} degrees at \
                 the road wheels at steering_ratio = {ratio})",
                MAX_ROAD_WHEEL_DEG * ratio
            ),
        )
    };
    match &s.maneuver.kind {
        ManeuverKind::Schedules => {}
        ManeuverKind::SteadyCircle(k) => {
            within(at(field!(k.radius_m)), 10.0, 500.0, "m")?;
            within(at(field!(k.start_speed_kmh)), 5.0, 150.0, "km/h")?;
            within(at(field!(k.settle_s)), 0.0, 600.0, "s")?;
            above(
                at(field!(k.lateral_accel_rate_mps2_per_s)),
                0.0,
                1.0,
                "m/s^2 per s",
            )?;
            above(at(field!(k.max_path_error_m)), 0.0, 50.0, "m")?;
            above(at(field!(k.max_sideslip_deg)), 0.0, 45.0, "degrees")?;
            within(at(field!(k.look_ahead_s)), 0.1, 3.0, "s")?;
            within(at(field!(k.min_look_ahead_m)), 0.5, 50.0, "m")?;
        }
        ManeuverKind::StepSteer(k) => {
            within(at(field!(k.speed_kmh)), 10.0, 200.0, "km/h")?;
            within(at(field!(k.start_s)), 0.0, 3600.0, "s")?;
            wheel_angle(at(field!(k.amplitude_deg)))?;
            within(
                at(field!(k.steer_rate_degps)),
                200.0,
                500.0,
                "deg/s (ISO 7401)",
            )?;
        }
        ManeuverKind::SlowlyIncreasingSteer(k) => {
            within(at(field!(k.speed_kmh)), 10.0, 200.0, "km/h")?;
            within(at(field!(k.start_s)), 0.0, 3600.0, "s")?;
            above(at(field!(k.steer_rate_degps)), 0.0, 100.0, "deg/s")?;
            wheel_angle(at(field!(k.max_steering_wheel_deg)))?;
        }
        ManeuverKind::SineWithDwell(k) => {
            within(at(field!(k.speed_kmh)), 10.0, 200.0, "km/h")?;
            within(at(field!(k.start_s)), 0.0, 3600.0, "s")?;
            above(at(field!(k.frequency_hz)), 0.0, 5.0, "Hz")?;
            within(at(field!(k.dwell_s)), 0.0, 5.0, "s")?;
            wheel_angle(at(field!(k.amplitude_deg)))?;
            let need = k.completion_of_steer_s() + 1.75;
            let (name, &d) = field!(s.duration_s);
            range(
                name,
                d,
                d >= need - 1e-9,
                format!(
                    "duration_s >= {need:.3} s: a sine with dwell runs 1.75 s past its \
                     completion of steer (FMVSS 126 S7.9), here at {:.3} s",
                    k.completion_of_steer_s()
                ),
            )?;
        }
        ManeuverKind::DoubleLaneChange(k) => {
            within(at(field!(k.entry_speed_kmh)), 10.0, 200.0, "km/h")?;
            within(at(field!(k.approach_m)), 20.0, 5000.0, "m")?;
            // The launch must end before the entry gate, with a second at speed to settle on
            // the path.
            let v = k.entry_speed_kmh / 3.6;
            let need = launch_distance_m(k.entry_speed_kmh, s.maneuver.launch_s.max(0.0)) + v;
            let (f, x) = at(field!(k.approach_m));
            range(
                &f,
                x,
                x >= need,
                format!(
                    "approach_m >= {need:.0} m: the launch (maneuver.launch_s = {} s) carries the \
                     car {:.0} m before t = 0, and the driver needs a second at {} km/h before \
                     the entry gate",
                    s.maneuver.launch_s,
                    need - v,
                    k.entry_speed_kmh
                ),
            )?;
            within(at(field!(k.path_lead_m)), 0.0, 5.0, "m")?;
            within(at(field!(k.look_ahead_s)), 0.1, 3.0, "s")?;
            within(at(field!(k.min_look_ahead_m)), 0.5, 50.0, "m")?;
        }
    }
    if let Some(entry) = s.maneuver.kind.entry_speed_kmh() {
        // The kind launches at a rate the road carries; t = 0 must find the car at speed.
        let need = min_launch_s(entry);
        let (name, &launch) = field!(s.maneuver.launch_s);
        range(
            name,
            launch,
            launch >= need - 1e-9,
            format!(
                "launch_s >= {need:.1} s: a {} launches from rest at {LAUNCH_ACCEL_MPS2} m/s^2 \
                 (what a rear-driven car carries on a wet road) to {entry} km/h and holds it \
                 {LAUNCH_SETTLE_S} s before t = 0",
                s.maneuver.kind.label()
            ),
        )?;
    }
    Ok(())
}
