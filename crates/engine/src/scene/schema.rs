//! The scene file schema (`scenes/*.ron`): vehicle, driveline, maneuver, outputs, expectations.
//! Every field has a default, so a scene only writes what differs from the paper's setup.

use serde::{Deserialize, Serialize};

use super::maneuvers::ManeuverKind;
use super::tire::{AxleTire, TireScaling};
use crate::driveline::DrivelineSpec;
use crate::vehicle::{ControlSpec, SurfaceSpec, VehicleParams};

/// One run's whole setup: the car, its driveline and tire, what the driver does, how long, what
/// to report and what to expect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// The scene's name (default: the file's stem), used for output file names.
    pub name: String,
    /// Free text about the scene.
    pub description: String,
    /// The car.
    pub vehicle: VehicleParams,
    /// The rear driveline: its kind and that kind's parameters.
    #[serde(with = "super::driveline")]
    pub driveline: DrivelineSpec,
    /// The tire model.
    pub tire: TireSpec,
    /// The road surface of the pad (default: uniform dry asphalt, the tire's own friction; left
    /// out when written, so scenes and replays without one read and write as before).
    #[serde(skip_serializing_if = "SurfaceSpec::is_default")]
    pub surface: SurfaceSpec,
    /// The commands over time.
    pub maneuver: ManeuverSpec,
    /// Length of the measured part, from t = 0 (the launch before it is extra).
    pub duration_s: f64,
    /// Physics step (s).
    pub step_s: f64,
    /// Stop early once the heading has turned this far from t = 0 (a full circle is 360).
    pub stop_after_turn_deg: Option<f64>,
    /// What the run reports.
    pub output: OutputSpec,
    /// What `tvdsim check` expects of the run.
    pub expect: Expectations,
    /// The closed-loop yaw-rate controller (default: off, so every older scene runs unchanged).
    pub control: ControlSpec,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            name: String::new(),
            description: String::new(),
            vehicle: VehicleParams::default(),
            driveline: DrivelineSpec::default(),
            tire: TireSpec::default(),
            surface: SurfaceSpec::default(),
            maneuver: ManeuverSpec::default(),
            duration_s: 5.0,
            step_s: 0.005,
            stop_after_turn_deg: None,
            output: OutputSpec::default(),
            expect: Expectations::default(),
            control: ControlSpec::default(),
        }
    }
}

/// Which tire: `None` = the built-in MF 5.2 passenger-car set ([`super::builtin_tire`]);
/// otherwise a .tir file, relative to the scene file. The scaling factors multiply the set's own.
///
/// The file and factors given here are both axles'; an axle's own `front: (...)` or
/// `rear: (...)` overrides the file, and factor by factor the scaling, for that axle
/// (`tire: (file: "a.tir", scaling: (lmuy: 0.9), rear: (file: "b.tir", scaling: (lky: 1.1)))`
/// gives the rear b.tir with LMUY x 0.9 and LKY x 1.1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TireSpec {
    /// A .tir file (MF-Tyre property file); relative to the scene file in the file, resolved
    /// against its folder when the scene is loaded.
    pub file: Option<String>,
    /// MF 5.2 scaling factors, each multiplying the tire set's own value (1 when left out).
    pub scaling: TireScaling,
    /// The old form of `scaling: (lky: ...)`, still read (old scenes and replays hold it) and
    /// written back only when present: it multiplies the file's LKY, or for the built-in tire
    /// Pacejka's table LKY instead of [`super::BUILTIN_LKY`] (see [`TireSpec::coefficients`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cornering_stiffness_scale: Option<f64>,
    /// The front axle's own tire where it differs: its file and scaling factors override the
    /// ones above for the front wheels (see [`TireSpec::for_axle`]). Left out when written
    /// empty, so scenes and replays with one tire read and write as before.
    #[serde(skip_serializing_if = "AxleTire::is_empty")]
    pub front: AxleTire,
    /// The rear axle's own tire where it differs, as `front`.
    #[serde(skip_serializing_if = "AxleTire::is_empty")]
    pub rear: AxleTire,
}

/// A piecewise schedule of one command over time t (s, 0 = start of the measured part).
/// Before the first point the value is `initial`; then it holds each point's value (`Step`) or
/// interpolates linearly between points (`Linear`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Schedule {
    /// The value before the first point (and always, without points).
    pub initial: f64,
    /// (t_s, value) pairs with non-decreasing times.
    pub points: Vec<(f64, f64)>,
    /// How the value goes from one point to the next.
    pub interpolation: Interpolation,
}

/// How a [`Schedule`] goes between its points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interpolation {
    /// Each point's value holds until the next point.
    #[default]
    Step,
    /// Straight lines between points; the last value holds after the last point.
    Linear,
}

impl Schedule {
    /// The value `v` at all times.
    pub fn constant(v: f64) -> Self {
        Self {
            initial: v,
            ..Self::default()
        }
    }

    /// Multiplies every value of the schedule by `factor` (its times stay).
    pub fn scale(&mut self, factor: f64) {
        self.initial *= factor;
        for p in &mut self.points {
            p.1 *= factor;
        }
    }

    /// The value at time `t_s` (s, 0 = start of the measured part).
    pub fn value_at(&self, t_s: f64) -> f64 {
        let Some(first) = self.points.first() else {
            return self.initial;
        };
        if t_s < first.0 {
            return self.initial;
        }
        let k = self.points.partition_point(|p| p.0 <= t_s) - 1;
        let (t0, v0) = self.points[k];
        match (self.interpolation, self.points.get(k + 1)) {
            (Interpolation::Linear, Some(&(t1, v1))) if t1 > t0 => {
                v0 + (v1 - v0) * (t_s - t0) / (t1 - t0)
            }
            _ => v0,
        }
    }
}

/// The scene's `maneuver` section, what the driver does: the car starts at rest at t = -launch_s
/// (paper: -6 s), then follows the schedules or the standard maneuver its `kind` names. (The
/// comparison's list of standard maneuvers is another type, `maneuvers::Maneuver`.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ManeuverSpec {
    /// Time from rest to t = 0 (s), in which the speed controller brings the car up to speed.
    pub launch_s: f64,
    /// Speed the P controller holds (km/h; paper: 60 km/h).
    pub target_speed_kmh: Schedule,
    /// Front-wheel steering angle (degrees, positive = left), the mean of the Ackermann pair.
    pub steer_deg: Schedule,
    /// Press-on force of actuator 1 (B1 / C1) and 2 (B2 / C2), N.
    pub actuator1_n: Schedule,
    /// Press-on force of actuator 2 (B2 / C2), N.
    pub actuator2_n: Schedule,
    /// Which maneuver: the schedules above (the default), or a standard maneuver that generates
    /// its own speed and steer (see [`ManeuverKind`]). Left out when writing the default, so older
    /// scenes and replays write as before.
    #[serde(default, skip_serializing_if = "ManeuverKind::is_schedules")]
    pub kind: ManeuverKind,
}

impl Default for ManeuverSpec {
    fn default() -> Self {
        Self {
            launch_s: 6.0,
            target_speed_kmh: Schedule::constant(60.0),
            steer_deg: Schedule::constant(0.0),
            actuator1_n: Schedule::constant(0.0),
            actuator2_n: Schedule::constant(0.0),
            kind: ManeuverKind::Schedules,
        }
    }
}

/// What a run reports beyond its summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OutputSpec {
    /// Times (s) at which the summary reports the lateral displacement y.
    pub y_at_s: Vec<f64>,
    /// CSV sample interval (s).
    pub sample_every_s: f64,
    /// The steady part used for the radius, from this time on (default: the last half of the run).
    pub steady_from_s: Option<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            y_at_s: vec![5.0],
            sample_every_s: 0.01,
            steady_from_s: None,
        }
    }
}

/// Optional checks, run by `tvdsim check`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Expectations {
    /// (t_s, min_m, max_m): lateral displacement y at t within [min, max].
    pub y_at: Vec<(f64, f64, f64)>,
    /// Circle-fit radius within [min, max] m.
    pub radius_m: Option<(f64, f64)>,
    /// How the run must end.
    pub outcome: Option<Outcome>,
    /// Peak |lateral acceleration| at most this (m/s^2).
    pub max_lateral_accel_mps2: Option<f64>,
    /// Final speed within [min, max] km/h.
    pub final_speed_kmh: Option<(f64, f64)>,
    /// (name, min, max): a maneuver metric of the run's summary (its `metrics` object, e.g.
    /// `("yaw_ratio_1_00s", 0.0, 0.35)`) within [min, max], so a standard's pass mark can be a CI
    /// expectation. Left out of the written scene when empty, so scenes and replays without it
    /// read and write as before.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub metrics: Vec<(String, f64, f64)>,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// The steady part turned too little to fit a circle (`analysis::STRAIGHT_TURN_DEG`).
    Straight,
    /// A steady circle (a radius was fitted).
    Circle,
    /// The sideslip passed `sim::SPIN_SIDESLIP_DEG` at speed.
    Spin,
    /// The body turned upside down.
    Rollover,
    /// The state went non-finite.
    Diverged,
}

impl Outcome {
    /// The name a scene writes (the serde name).
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Straight => "straight",
            Outcome::Circle => "circle",
            Outcome::Spin => "spin",
            Outcome::Rollover => "rollover",
            Outcome::Diverged => "diverged",
        }
    }
}
