//! The one place drive inputs reach the physics: a per-tick [`DriveCommand`], written by exactly one
//! source each tick (the scene timeline, the keyboard and UI, or a replay) and read by the vehicle
//! systems and the recorder alike.

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use crate::scene::schema::Maneuver;

#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DriveCommand {
    pub target_speed_kmh: f64,
    /// Mean front-wheel steer angle (degrees, positive = left).
    pub steer_deg: f64,
    /// Press-on force of actuator 1 and 2 (N).
    pub actuator_n: [f64; 2],
    /// Direct throttle, a fraction -1..1 of the drive-torque limit, in place of the speed
    /// controller (the window's throttle mode); `None` = hold `target_speed_kmh`.
    #[serde(default)]
    pub throttle: Option<f64>,
}

/// Who writes the command this tick.
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum CommandSource {
    /// The scene's maneuver timeline.
    #[default]
    Timeline,
    /// A driver outside the simulation plugin (the window's keyboard, gamepad and UI, or a test's
    /// own code) writes `DriveCommand`.
    Driver,
    /// A replay's recorded commands are fed back, and nothing else may write the command.
    Replay,
}

impl DriveCommand {
    /// The maneuver's command at time `t_s` (0 = start of the measured part).
    pub fn from_maneuver(m: &Maneuver, t_s: f64) -> Self {
        Self {
            target_speed_kmh: m.target_speed_kmh.value_at(t_s),
            steer_deg: m.steer_deg.value_at(t_s),
            actuator_n: [m.actuator1_n.value_at(t_s), m.actuator2_n.value_at(t_s)],
            throttle: None,
        }
    }
}
