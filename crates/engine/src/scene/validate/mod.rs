//! The semantic checks of a parsed scene: what the RON types cannot say (every number finite, the
//! ranges the simulator supports), each problem named by its dotted field path.
//!
//! Each model checks its own parameters and names the field below itself (`VehicleParams`,
//! `TireSpec`, `DrivelineSpec`, `ControlSpec` and `SurfaceSpec`, each with its `validate`);
//! [`validate_scene`] here composes them, putting each field below the model's place in the scene
//! (the loader then adds its line and column), and checks the rest in order: the run length, the
//! maneuver, the output and the expectations, and what spans more than one part (a run's ticks, a
//! steering-wheel angle at the vehicle's steering ratio). `maneuver` checks the maneuver kind's
//! fields; `limits` holds the limits of the run's supported ranges and `checks` the range checks
//! the scene's own parts use.

mod checks;
mod limits;
mod maneuver;

pub use limits::{
    MAX_ACTUATOR_FORCE_N, MAX_DURATION_S, MAX_LAUNCH_S, MAX_STEER_DEG, MAX_STEP_S,
    MAX_TARGET_SPEED_KMH, MAX_TICKS, MIN_STEP_S,
};

use std::fmt;

use super::finite::check_finite;
use super::load::allowed_suffix;
use super::schema::Scene;
use crate::driveline::ParamError;
use checks::{min_max, range, schedule};
use maneuver::maneuver_kind;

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

/// A model's own [`ParamError`] as the scene's [`FieldError`]: the model's field path put below
/// `part` (the model's place in the scene, e.g. `vehicle`), its value "out of range" unless the
/// model says what else is wrong with it, and what is allowed.
fn in_scene(part: &str) -> impl Fn(ParamError) -> FieldError + '_ {
    move |e| {
        let message = match e.problem {
            Some(problem) => format!("{} {problem}", e.value),
            None => format!("{} is out of range", e.value),
        };
        FieldError::new(format!("{part}.{}", e.field), message, e.allowed)
    }
}

/// Checks what the RON types cannot: every number finite, and the ranges the simulator supports.
/// Returns the first problem found.
pub fn validate_scene(s: &Scene) -> Result<(), FieldError> {
    check_finite(s)?;

    // Each model's own parameters, below its place in the scene.
    let (name, vehicle) = field!(s.vehicle);
    vehicle.validate().map_err(in_scene(name))?;
    let (name, tire) = field!(s.tire);
    tire.validate().map_err(in_scene(name))?;
    let (name, driveline) = field!(s.driveline);
    driveline.validate().map_err(in_scene(name))?;
    let (name, control) = field!(s.control);
    control
        .validate()
        .map_err(|e| ParamError::new(e.field, e.value, e.allowed))
        .map_err(in_scene(name))?;
    let (name, surface) = field!(s.surface);
    surface.validate().map_err(in_scene(name))?;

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

    schedule(
        field!(s.maneuver.target_speed_kmh),
        0.0,
        MAX_TARGET_SPEED_KMH,
        "km/h",
    )?;
    schedule(
        field!(s.maneuver.steer_deg),
        -MAX_STEER_DEG,
        MAX_STEER_DEG,
        "degrees",
    )?;
    schedule(
        field!(s.maneuver.actuator1_n),
        0.0,
        MAX_ACTUATOR_FORCE_N,
        "N",
    )?;
    schedule(
        field!(s.maneuver.actuator2_n),
        0.0,
        MAX_ACTUATOR_FORCE_N,
        "N",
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
