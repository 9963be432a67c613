//! The semantic checks of a parsed scene: what the RON types cannot say (every number finite, the
//! ranges the simulator supports), each problem named by its dotted field path.

use std::fmt;

use super::finite::check_finite;
use super::load::allowed_suffix;
use super::schema::{Scene, Schedule};

/// A semantic problem with one field of a parsed scene (no position: see [`SceneError`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    /// Dotted path, e.g. `vehicle.suspension.spring_npm`.
    pub field: String,
    pub message: String,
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

    let v = &s.vehicle;
    for (name, x) in [
        ("mass_kg", v.mass_kg),
        ("wheelbase_m", v.wheelbase_m),
        ("track_m", v.track_m),
        ("wheel_radius_m", v.wheel_radius_m),
        ("wheel_inertia_kgm2", v.wheel_inertia_kgm2),
        ("powertrain_inertia_kgm2", v.powertrain_inertia_kgm2),
        ("final_drive_ratio", v.final_drive_ratio),
        ("air_density_kgpm3", v.air_density_kgpm3),
        ("frontal_area_m2", v.frontal_area_m2),
        ("cg_height_m", v.cg_height_m),
        ("roll_inertia_kgm2", v.roll_inertia_kgm2),
        ("pitch_inertia_kgm2", v.pitch_inertia_kgm2),
        ("yaw_inertia_kgm2", v.yaw_inertia_kgm2),
        ("speed_gain_nm_per_mps", v.speed_gain_nm_per_mps),
        ("max_drive_torque_nm", v.max_drive_torque_nm),
    ] {
        positive(&format!("vehicle.{name}"), x)?;
    }
    positive(
        "tire.cornering_stiffness_scale",
        s.tire.cornering_stiffness_scale,
    )?;
    for (name, x) in [
        ("rolling_resistance", v.rolling_resistance),
        ("drag_coefficient", v.drag_coefficient),
    ] {
        non_negative(&format!("vehicle.{name}"), x)?;
    }
    range(
        "vehicle.cg_to_front_axle_m",
        v.cg_to_front_axle_m,
        v.cg_to_front_axle_m > 0.0 && v.cg_to_front_axle_m < v.wheelbase_m,
        format!("0 < cg_to_front_axle_m < wheelbase_m = {}", v.wheelbase_m),
    )?;
    let sp = &v.suspension;
    for (name, x) in [
        ("spring_npm", sp.spring_npm),
        ("damper_nspm", sp.damper_nspm),
        ("free_length_m", sp.free_length_m),
        ("travel_m", sp.travel_m),
    ] {
        positive(&format!("vehicle.suspension.{name}"), x)?;
    }

    s.driveline.validate().map_err(|e| {
        FieldError::new(
            format!("driveline.{}", e.field),
            format!("{} is out of range", e.value),
            e.allowed,
        )
    })?;

    range(
        "duration_s",
        s.duration_s,
        s.duration_s > 0.0 && s.duration_s <= 3600.0,
        "0 < duration_s <= 3600 s",
    )?;
    range(
        "step_s",
        s.step_s,
        (1e-4..=0.01).contains(&s.step_s),
        "0.0001 <= step_s <= 0.01 s",
    )?;
    if let Some(turn) = s.stop_after_turn_deg {
        range(
            "stop_after_turn_deg",
            turn,
            turn > 0.0,
            "a heading change > 0 degrees, or None",
        )?;
    }

    let m = &s.maneuver;
    range(
        "maneuver.launch_s",
        m.launch_s,
        m.launch_s >= 0.0,
        "launch_s >= 0 s",
    )?;
    schedule("target_speed_kmh", &m.target_speed_kmh, 0.0, 250.0, "km/h")?;
    schedule("steer_deg", &m.steer_deg, -45.0, 45.0, "degrees")?;
    schedule("actuator1_n", &m.actuator1_n, 0.0, 50_000.0, "N")?;
    schedule("actuator2_n", &m.actuator2_n, 0.0, 50_000.0, "N")?;

    let o = &s.output;
    range(
        "output.sample_every_s",
        o.sample_every_s,
        o.sample_every_s >= s.step_s,
        format!("sample_every_s >= step_s = {} s", s.step_s),
    )?;
    for (k, &t) in o.y_at_s.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                "output.y_at_s",
                format!("element [{k}] = {t} is out of range"),
                "times >= 0 s",
            ));
        }
    }
    if let Some(t) = o.steady_from_s {
        range(
            "output.steady_from_s",
            t,
            t >= 0.0,
            "a time >= 0 s, or None",
        )?;
    }

    let e = &s.expect;
    for (k, &(t, lo, hi)) in e.y_at.iter().enumerate() {
        if t.is_nan() || t < 0.0 {
            return Err(FieldError::new(
                "expect.y_at",
                format!("element [{k}] has time {t} s, out of range"),
                "(t_s, min_m, max_m) with t_s >= 0",
            ));
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(FieldError::new(
                "expect.y_at",
                format!("element [{k}] has min {lo} > max {hi}"),
                "(t_s, min_m, max_m) with min_m <= max_m",
            ));
        }
    }
    min_max("expect.radius_m", e.radius_m)?;
    min_max("expect.final_speed_kmh", e.final_speed_kmh)?;
    if let Some(a) = e.max_lateral_accel_mps2 {
        range(
            "expect.max_lateral_accel_mps2",
            a,
            a >= 0.0,
            "a limit >= 0 m/s^2, or None",
        )?;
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

fn min_max(field: &str, v: Option<(f64, f64)>) -> Result<(), FieldError> {
    match v {
        Some((lo, hi)) if lo.is_nan() || hi.is_nan() || lo > hi => Err(FieldError::new(
            field,
            format!("min {lo} > max {hi}"),
            "(min, max) with min <= max, or None",
        )),
        _ => Ok(()),
    }
}

fn schedule(name: &str, s: &Schedule, lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
    let allowed = format!("values in [{lo}, {hi}] {unit}");
    let field = format!("maneuver.{name}");
    range(
        &format!("{field}.initial"),
        s.initial,
        (lo..=hi).contains(&s.initial),
        allowed.as_str(),
    )?;
    let points = format!("{field}.points");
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
