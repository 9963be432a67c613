//! The semantic checks of a parsed scene: what the RON types cannot say (every number finite, the
//! ranges the simulator supports), each problem named by its dotted field path.

use std::fmt;

use super::finite::check_finite;
use super::load::allowed_suffix;
use super::maneuvers::{
    LAUNCH_ACCEL_MPS2, LAUNCH_SETTLE_S, ManeuverKind, launch_distance_m, min_launch_s,
};
use super::schema::{Scene, Schedule};
use super::tire::FactorRange;
use crate::vehicle::{Grip, MAX_FRICTION_SCALE, MIN_FRICTION_SCALE, SurfaceSpec};

/// The longest measured part a scene may ask for (s): an hour, the longest test drive a run
/// models (the standard maneuvers take seconds, a steady-state circle a few minutes).
pub const MAX_DURATION_S: f64 = 3600.0;
/// The longest launch before t = 0 (s): ten minutes; a maneuver's own launch needs well under a
/// minute ([`super::min_launch_s`]), so more is a typo, and unbounded it would make a run endless.
pub const MAX_LAUNCH_S: f64 = 600.0;
/// The finest physics step (s): 0.1 ms, far below the tire's relaxation time constants
/// (milliseconds at speed: Pacejka, *Tyre and Vehicle Dynamics*, ch. 7).
pub const MIN_STEP_S: f64 = 1e-4;
/// The coarsest physics step (s): 10 ms; above it the wheel-spin dynamics of the explicit
/// integration are unstable.
pub const MAX_STEP_S: f64 = 0.01;
/// The most physics ticks one run may take: the longest launch and measured part at the finest
/// step, (600 + 3600) s / 0.1 ms = 42 million, a few hours of computing. The limits above already
/// imply it; it is checked on its own so that widening one of them cannot make a billion-tick
/// run pass unnoticed.
pub const MAX_TICKS: u64 = 42_000_000;

/// The heaviest vehicle a scene may be (kg): 60 t, above the 44 t a five-axle road train may
/// weigh in the EU (Directive 96/53/EC, Annex I, 2.2); the paper's car is 1200 kg.
pub const MAX_MASS_KG: f64 = 60_000.0;
/// The longest wheelbase (m): 10 m; a rigid vehicle may be 12 m long (96/53/EC, Annex I, 1.1).
pub const MAX_WHEELBASE_M: f64 = 10.0;
/// The widest track (m): 3 m; a vehicle may be 2.55 m wide (96/53/EC, Annex I, 1.2).
pub const MAX_TRACK_M: f64 = 3.0;
/// The largest wheel radius (m): 1 m; a 315/80R22.5 truck tire's is 0.54 m (ETRTO), a large
/// tractor's rear about 0.9 m.
pub const MAX_WHEEL_RADIUS_M: f64 = 1.0;
/// The largest wheel or powertrain inertia (kg m^2): 100; a truck wheel with its tire is about
/// 15 (m r^2 / 2 with 100 kg at 0.54 m), a passenger car's 0.3-1.
pub const MAX_SHAFT_INERTIA_KGM2: f64 = 100.0;
/// The largest body radius of gyration sqrt(I / m) (m): 10; a car's are 0.6-1.3 m (see
/// `VehicleParams::roll_inertia_kgm2`), a 12 m bus's yaw about 3.5 m (a uniform 12 m x 2.5 m
/// slab: sqrt((12^2 + 2.5^2) / 12)).
pub const MAX_GYRATION_RADIUS_M: f64 = 10.0;

/// A semantic problem with one field of a parsed scene (no position: see [`SceneError`](super::SceneError)).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// Dotted path, e.g. `vehicle.suspension.spring_npm`.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// What is allowed.
    pub allowed: String,
}

impl FieldError {
    pub(super) fn new(
        field: impl Into<String>,
        message: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "field {}: {}{}",
            self.field,
            self.message,
            allowed_suffix(&self.allowed)
        )
    }
}

impl std::error::Error for FieldError {}

/// A field's dotted path below `root` and a reference to its value, both from the one field
/// expression: `field!(s.vehicle.mass_kg)` is `("vehicle.mass_kg", &s.vehicle.mass_kg)`, so the name
/// in an error cannot drift from the field it is about.
macro_rules! field {
    ($root:ident . $first:ident $(. $rest:ident)*) => {
        (
            concat!(stringify!($first) $(, ".", stringify!($rest))*),
            &$root.$first $(.$rest)*,
        )
    };
}

/// Checks what the RON types cannot: every number finite, and the ranges the simulator supports.
/// Returns the first problem found.
pub fn validate_scene(s: &Scene) -> Result<(), FieldError> {
    check_finite(s)?;

    for (name, &x) in [
        field!(s.vehicle.mass_kg),
        field!(s.vehicle.wheelbase_m),
        field!(s.vehicle.track_m),
        field!(s.vehicle.wheel_radius_m),
        field!(s.vehicle.wheel_inertia_kgm2),
        field!(s.vehicle.powertrain_inertia_kgm2),
        field!(s.vehicle.final_drive_ratio),
        field!(s.vehicle.air_density_kgpm3),
        field!(s.vehicle.frontal_area_m2),
        field!(s.vehicle.cg_height_m),
        field!(s.vehicle.roll_inertia_kgm2),
        field!(s.vehicle.pitch_inertia_kgm2),
        field!(s.vehicle.yaw_inertia_kgm2),
        field!(s.vehicle.speed_gain_nm_per_mps),
        field!(s.vehicle.max_drive_torque_nm),
    ] {
        positive(name, x)?;
    }
    // The upper limits: a road vehicle's size, not a car's (so a study may go well past the
    // paper's car), and short of where the numbers stop meaning a vehicle.
    for ((name, &x), max, unit, why) in [
        (
            field!(s.vehicle.mass_kg),
            MAX_MASS_KG,
            "kg",
            "a loaded 44 t road train and more",
        ),
        (
            field!(s.vehicle.wheelbase_m),
            MAX_WHEELBASE_M,
            "m",
            "a rigid vehicle is at most 12 m long",
        ),
        (
            field!(s.vehicle.track_m),
            MAX_TRACK_M,
            "m",
            "a road vehicle is at most 2.55 m wide",
        ),
        (
            field!(s.vehicle.wheel_radius_m),
            MAX_WHEEL_RADIUS_M,
            "m",
            "a truck tire's is about 0.55 m",
        ),
        (
            field!(s.vehicle.wheel_inertia_kgm2),
            MAX_SHAFT_INERTIA_KGM2,
            "kg m^2",
            "a truck wheel's is about 15 kg m^2",
        ),
        (
            field!(s.vehicle.powertrain_inertia_kgm2),
            MAX_SHAFT_INERTIA_KGM2,
            "kg m^2",
            "a truck engine's is a few kg m^2",
        ),
    ] {
        range(
            name,
            x,
            x <= max,
            format!("0 < value <= {max} {unit} ({why}: EU Directive 96/53/EC limits)"),
        )?;
    }
    for (name, &x) in [
        field!(s.vehicle.roll_inertia_kgm2),
        field!(s.vehicle.pitch_inertia_kgm2),
        field!(s.vehicle.yaw_inertia_kgm2),
    ] {
        let k = (x / s.vehicle.mass_kg).sqrt();
        range(
            name,
            x,
            k <= MAX_GYRATION_RADIUS_M,
            format!(
                "0 < value <= mass_kg x {MAX_GYRATION_RADIUS_M}^2 = {:.0} kg m^2: a radius of \
                 gyration sqrt(I / m) of at most {MAX_GYRATION_RADIUS_M} m (here {k:.1} m; a \
                 car's are 0.6-1.3 m, a 12 m bus's yaw about 3.5 m)",
                s.vehicle.mass_kg * MAX_GYRATION_RADIUS_M * MAX_GYRATION_RADIUS_M
            ),
        )?;
    }
    for (name, &x) in [
        field!(s.vehicle.rolling_resistance),
        field!(s.vehicle.drag_coefficient),
    ] {
        non_negative(name, x)?;
    }
    let v = &s.vehicle;
    let (name, &x) = field!(s.vehicle.cg_to_front_axle_m);
    range(
        name,
        x,
        x > 0.0 && x < v.wheelbase_m,
        format!("0 < cg_to_front_axle_m < wheelbase_m = {}", v.wheelbase_m),
    )?;
    for (name, &x) in [
        field!(s.vehicle.suspension.spring_npm),
        field!(s.vehicle.suspension.damper_nspm),
        field!(s.vehicle.suspension.free_length_m),
        field!(s.vehicle.suspension.travel_m),
        field!(s.vehicle.tire_vertical_stiffness_npm),
    ] {
        positive(name, x)?;
    }
    let (name, &x) = field!(s.vehicle.suspension.travel_m);
    let free = v.suspension.free_length_m;
    range(
        name,
        x,
        x < free,
        format!("0 < travel_m < free_length_m = {free} m (the strut cannot pass its mount)"),
    )?;
    for (axle, a) in [("front", &v.front), ("rear", &v.rear)] {
        let at = |f: &str| format!("vehicle.{axle}.{f}");
        range(
            &at("anti_roll_bar_npm"),
            a.anti_roll_bar_npm,
            a.anti_roll_bar_npm >= 0.0,
            "a bar rate >= 0 N/m (0: no bar)",
        )?;
        range(
            &at("roll_centre_height_m"),
            a.roll_centre_height_m,
            (-0.2..=v.cg_height_m).contains(&a.roll_centre_height_m),
            format!(
                "-0.2 m <= roll_centre_height_m <= cg_height_m = {} m (a roll centre above the CG \
                 would roll the body into the turn)",
                v.cg_height_m
            ),
        )?;
        range(
            &at("roll_camber"),
            a.roll_camber,
            (-0.5..=1.5).contains(&a.roll_camber),
            "-0.5 <= roll_camber <= 1.5 (1: the wheel leans with the body, 0: it stays upright)",
        )?;
        range(
            &at("static_camber_deg"),
            a.static_camber_deg,
            (-10.0..=10.0).contains(&a.static_camber_deg),
            "-10 <= static_camber_deg <= 10 degrees",
        )?;
        let corner_kg = v.mass_kg / 4.0;
        range(
            &at("unsprung_mass_kg"),
            a.unsprung_mass_kg,
            a.unsprung_mass_kg >= 0.0 && a.unsprung_mass_kg < 0.5 * corner_kg,
            format!(
                "0 <= unsprung_mass_kg < half a corner's share of mass_kg ({:.0} kg)",
                0.5 * corner_kg
            ),
        )?;
    }

    if let (name, &Some(x)) = field!(s.tire.cornering_stiffness_scale) {
        range(
            name,
            x,
            x > 0.0,
            "a factor > 0 on the tire's LKY (the old form of tire.scaling.lky), or None",
        )?;
    }
    let (scaling, _) = field!(s.tire.scaling);
    for (field, key, value, rule) in s.tire.scaling.entries() {
        let Some(x) = value else { continue };
        let (ok, allowed) = match rule {
            FactorRange::Positive => (x > 0.0, "> 0"),
            FactorRange::NonNegative => (x >= 0.0, ">= 0 (0 switches the term off)"),
        };
        range(
            &format!("{scaling}.{field}"),
            x,
            ok,
            format!("a factor {allowed} multiplying the tire's own {key}, or None (1)"),
        )?;
    }

    let (name, d) = field!(s.driveline);
    d.validate().map_err(|e| {
        FieldError::new(
            format!("{name}.{}", e.field),
            format!("{} is out of range", e.value),
            e.allowed,
        )
    })?;

    let (name, c) = field!(s.control);
    c.validate().map_err(|e| {
        FieldError::new(
            format!("{name}.{}", e.field),
            format!("{} is out of range", e.value),
            e.allowed,
        )
    })?;

    surface(field!(s.surface))?;

    let (name, &x) = field!(s.duration_s);
    range(
        name,
        x,
        x > 0.0 && x <= MAX_DURATION_S,
        format!(
            "0 < duration_s <= {MAX_DURATION_S} s (an hour: the longest test drive a run models)"
        ),
    )?;
    let (name, &x) = field!(s.step_s);
    range(
        name,
        x,
        (MIN_STEP_S..=MAX_STEP_S).contains(&x),
        format!(
            "{MIN_STEP_S} <= step_s <= {MAX_STEP_S} s (finer adds nothing to the tire's \
             relaxation dynamics; coarser is unstable for the wheel spin)"
        ),
    )?;
    let (name, &x) = field!(s.maneuver.launch_s);
    range(
        name,
        x,
        (0.0..=MAX_LAUNCH_S).contains(&x),
        format!(
            "0 <= launch_s <= {MAX_LAUNCH_S} s (ten minutes; the slowest launch a maneuver \
             needs is well under a minute)"
        ),
    )?;
    let ticks = (s.maneuver.launch_s + s.duration_s) / s.step_s;
    range(
        "step_s",
        s.step_s,
        ticks <= MAX_TICKS as f64,
        format!(
            "(launch_s + duration_s) / step_s <= {MAX_TICKS} ticks (here {ticks:.0}): an hour \
             and its launch at the finest step; more would run for hours and hold a CSV of \
             gigabytes"
        ),
    )?;
    if let (name, &Some(turn)) = field!(s.stop_after_turn_deg) {
        range(
            name,
            turn,
            turn > 0.0,
            "a heading change > 0 degrees, or None",
        )?;
    }

    schedule(field!(s.maneuver.target_speed_kmh), 0.0, 250.0, "km/h")?;
    schedule(field!(s.maneuver.steer_deg), -45.0, 45.0, "degrees")?;
    schedule(field!(s.maneuver.actuator1_n), 0.0, 50_000.0, "N")?;
    schedule(field!(s.maneuver.actuator2_n), 0.0, 50_000.0, "N")?;
    let (name, &x) = field!(s.vehicle.steering_ratio);
    range(
        name,
        x,
        (5.0..=30.0).contains(&x),
        "5 <= steering_ratio <= 30 (passenger cars: about 12 to 20)",
    )?;
    maneuver_kind(s)?;

    let (name, &x) = field!(s.output.sample_every_s);
    range(
        name,
        x,
        x >= s.step_s,
        format!("sample_every_s >= step_s = {} s", s.step_s),
    )?;
    let (name, times) = field!(s.output.y_at_s);
    for (k, &t) in times.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                name,
                format!("element [{k}] = {t} is out of range"),
                "times >= 0 s",
            ));
        }
    }
    if let (name, &Some(t)) = field!(s.output.steady_from_s) {
        range(name, t, t >= 0.0, "a time >= 0 s, or None")?;
    }

    let (name, y_at) = field!(s.expect.y_at);
    for (k, &(t, lo, hi)) in y_at.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                name,
                format!("element [{k}] has time {t} s, out of range"),
                "(t_s, min_m, max_m) with t_s >= 0",
            ));
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(FieldError::new(
                name,
                format!("element [{k}] has min {lo} > max {hi}"),
                "(t_s, min_m, max_m) with min_m <= max_m",
            ));
        }
    }
    let (name, metrics) = field!(s.expect.metrics);
    for (k, (metric, lo, hi)) in metrics.iter().enumerate() {
        if metric.trim().is_empty() {
            return Err(FieldError::new(
                name,
                format!("element [{k}] has an empty metric name"),
                "(\"metric_name\", min, max), a name of the summary's metrics object",
            ));
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(FieldError::new(
                name,
                format!("element [{k}] ({metric}) has min {lo} > max {hi}"),
                "(\"metric_name\", min, max) with min <= max",
            ));
        }
    }
    min_max(field!(s.expect.radius_m))?;
    min_max(field!(s.expect.final_speed_kmh))?;
    if let (name, &Some(a)) = field!(s.expect.max_lateral_accel_mps2) {
        range(name, a, a >= 0.0, "a limit >= 0 m/s^2, or None")?;
    }
    Ok(())
}

/// The pad's surface: free friction scales in range, every region a non-empty rectangle.
fn surface((field, s): (&str, &SurfaceSpec)) -> Result<(), FieldError> {
    let grip = |name: String, g: Grip| match g {
        Grip::Scale(x) => range(
            &name,
            x,
            (MIN_FRICTION_SCALE..=MAX_FRICTION_SCALE).contains(&x),
            format!(
                "Dry, Wet, Snow, Ice or Scale(s) with {MIN_FRICTION_SCALE} <= s <= \
                 {MAX_FRICTION_SCALE} (the friction relative to dry asphalt)"
            ),
        ),
        _ => Ok(()),
    };
    grip(format!("{field}.{}", field!(s.base).0), s.base)?;
    let regions = field!(s.regions).0;
    for (k, r) in s.regions.iter().enumerate() {
        let at = |f: &str| format!("{field}.{regions}[{k}].{f}");
        for (name, (lo, hi)) in [field!(r.x_m), field!(r.y_m)] {
            if lo >= hi || lo.is_nan() || hi.is_nan() {
                return Err(FieldError::new(
                    at(name),
                    format!("({lo}, {hi}) is an empty extent: min must be below max"),
                    "(min_m, max_m) with min_m < max_m (ISO world frame: x forward from the \
                     start, y left)",
                ));
            }
        }
        grip(at(field!(r.grip).0), r.grip)?;
    }
    Ok(())
}

fn range(field: &str, v: f64, ok: bool, allowed: impl Into<String>) -> Result<(), FieldError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("{v} is out of range"),
            allowed,
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), FieldError> {
    range(field, v, v > 0.0, "a finite number > 0")
}

fn non_negative(field: &str, v: f64) -> Result<(), FieldError> {
    range(field, v, v >= 0.0, "a finite number >= 0")
}

fn min_max((field, v): (&str, &Option<(f64, f64)>)) -> Result<(), FieldError> {
    match *v {
        Some((lo, hi)) if lo.is_nan() || hi.is_nan() || lo > hi => Err(FieldError::new(
            field,
            format!("min {lo} > max {hi}"),
            "(min, max) with min <= max, or None",
        )),
        _ => Ok(()),
    }
}

fn schedule((field, s): (&str, &Schedule), lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
    let allowed = format!("values in [{lo}, {hi}] {unit}");
    let (initial, &x) = field!(s.initial);
    range(
        &format!("{field}.{initial}"),
        x,
        (lo..=hi).contains(&x),
        allowed.as_str(),
    )?;
    let points = format!("{field}.{}", field!(s.points).0);
    for (k, &(t, v)) in s.points.iter().enumerate() {
        if k > 0 && t < s.points[k - 1].0 {
            return Err(FieldError::new(
                points,
                format!(
                    "point [{k}] at t = {t} s comes after t = {} s: times decrease",
                    s.points[k - 1].0
                ),
                "(t_s, value) pairs with non-decreasing times",
            ));
        }
        if !(lo..=hi).contains(&v) {
            return Err(FieldError::new(
                points,
                format!("point [{k}] has value {v}, out of range"),
                allowed,
            ));
        }
    }
    Ok(())
}

/// The largest road-wheel angle a kind may ask for (degrees), as for the steer schedules.
const MAX_ROAD_WHEEL_DEG: f64 = 45.0;

/// The maneuver kind's fields: each within the range its doc gives, and what the kind needs of
/// the scene (a sine with dwell must run 1.75 s past its completion of steer).
fn maneuver_kind(s: &Scene) -> Result<(), FieldError> {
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
