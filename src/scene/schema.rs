//! The scene file schema (`scenes/*.ron`): vehicle, driveline, maneuver, outputs, expectations.
//! Every field has a default, so a scene only writes what differs from the paper's setup.

use serde::{Deserialize, Serialize};

use crate::driveline::DrivelineSpec;
use crate::vehicle::VehicleParams;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    pub description: String,
    pub vehicle: VehicleParams,
    pub driveline: DrivelineSpec,
    pub tire: TireSpec,
    pub maneuver: Maneuver,
    /// Length of the measured part, from t = 0 (the launch before it is extra).
    pub duration_s: f64,
    /// Physics step (s).
    pub step_s: f64,
    /// Stop early once the heading has turned this far from t = 0 (a full circle is 360).
    pub stop_after_turn_deg: Option<f64>,
    pub output: OutputSpec,
    pub expect: Expectations,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            name: String::new(),
            description: String::new(),
            vehicle: VehicleParams::default(),
            driveline: DrivelineSpec::default(),
            tire: TireSpec::default(),
            maneuver: Maneuver::default(),
            duration_s: 5.0,
            step_s: 0.005,
            stop_after_turn_deg: None,
            output: OutputSpec::default(),
            expect: Expectations::default(),
        }
    }
}

/// Which tire: `None` = the built-in MF 5.2 passenger-car set; otherwise a .tir file, relative to
/// the scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TireSpec {
    pub file: Option<String>,
    /// MF-Tyre scaling factor LKY (cornering stiffness), applied on top of the file's value: the
    /// paper gives no tire data, so this is one of the two calibrated parameters (see README).
    pub cornering_stiffness_scale: f64,
}

impl Default for TireSpec {
    fn default() -> Self {
        Self {
            file: None,
            cornering_stiffness_scale: 1.8,
        }
    }
}

/// A piecewise schedule of one command over time t (s, 0 = start of the measured part).
/// Before the first point the value is `initial`; then it holds each point's value (`Step`) or
/// interpolates linearly between points (`Linear`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Schedule {
    pub initial: f64,
    /// (t_s, value) pairs with non-decreasing times.
    pub points: Vec<(f64, f64)>,
    pub interpolation: Interpolation,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interpolation {
    #[default]
    Step,
    Linear,
}

impl Schedule {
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

/// The maneuver: the car starts at rest at t = -launch_s (paper: -6 s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Maneuver {
    pub launch_s: f64,
    pub target_speed_kmh: Schedule,
    /// Front-wheel steering angle (degrees, positive = left), the mean of the Ackermann pair.
    pub steer_deg: Schedule,
    /// Press-on force of actuator 1 (B1 / C1) and 2 (B2 / C2), N.
    pub actuator1_n: Schedule,
    pub actuator2_n: Schedule,
}

impl Default for Maneuver {
    fn default() -> Self {
        Self {
            launch_s: 6.0,
            target_speed_kmh: Schedule::constant(60.0),
            steer_deg: Schedule::constant(0.0),
            actuator1_n: Schedule::constant(0.0),
            actuator2_n: Schedule::constant(0.0),
        }
    }
}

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
    pub outcome: Option<Outcome>,
    /// Peak |lateral acceleration| at most this (m/s^2).
    pub max_lateral_accel_mps2: Option<f64>,
    /// Final speed within [min, max] km/h.
    pub final_speed_kmh: Option<(f64, f64)>,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Straight,
    Circle,
    Spin,
    Rollover,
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
