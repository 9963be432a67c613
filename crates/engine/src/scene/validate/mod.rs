//! The semantic checks of a parsed scene: what the RON types cannot say (every number finite, the
//! ranges the simulator supports), each problem named by its dotted field path.
//!
//! Split by the part of the scene: [`validate_scene`] here walks the vehicle, tire, driveline,
//! control, run length, output and expectations in order; `surface` checks the pad's surface,
//! `maneuver` the maneuver kind's fields; `limits` holds the limits of the supported ranges and
//! `checks` the range checks every part uses.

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

// The submodules below use `field!`: a macro is in scope only after its definition.
mod checks;
mod limits;
mod maneuver;
mod surface;

pub use limits::{MAX_DURATION_S, MAX_LAUNCH_S, MAX_STEP_S, MAX_TICKS, MIN_STEP_S};

use std::fmt;

use super::finite::check_finite;
use super::load::allowed_suffix;
use super::schema::Scene;
use super::tire::FactorRange;
use checks::{min_max, non_negative, positive, range, schedule};
use limits::{
    MAX_GYRATION_RADIUS_M, MAX_MASS_KG, MAX_SHAFT_INERTIA_KGM2, MAX_TRACK_M, MAX_WHEEL_RADIUS_M,
    MAX_WHEELBASE_M,
};
use maneuver::maneuver_kind;
use surface::surface;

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
