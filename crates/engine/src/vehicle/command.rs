//! The car's input for one physics tick: a [`DriveCommand`] (target speed, throttle or drive
//! torque; steer; actuator forces, a yaw-moment request or the yaw controller). The simulation writes it from exactly one source each tick (the scene's
//! timeline, a driver or a replay); the vehicle systems and the recorder read it.

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

/// What the driver asks of the car this tick.
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DriveCommand {
    /// Speed the speed controller holds (km/h), unless `throttle` is given.
    pub target_speed_kmh: f64,
    /// Mean front-wheel steer angle (degrees, positive = left).
    pub steer_deg: f64,
    /// Press-on force of actuator 1 and 2 (N).
    pub actuator_n: [f64; 2],
    /// Direct throttle, a fraction -1..1 of the drive-torque limit, in place of the speed
    /// controller (the window's throttle mode); `None` = hold `target_speed_kmh`.
    #[serde(default)]
    pub throttle: Option<f64>,
    /// Whether the yaw-rate controller drives the actuators this tick (overriding `actuator_n`
    /// and `yaw_moment_nm`): the timeline sets it from the scene's `control.mode`, the window's
    /// toggle from the user.
    #[serde(default)]
    pub yaw_control: bool,
    /// A yaw moment to make (N m, positive turning left), in place of `actuator_n`: the yaw
    /// controller's allocator (`vehicle::allocate`) turns it into the actuators' press-on forces,
    /// each at most the scene's `control.max_actuator_force_n`, as it does the controller's own
    /// demand (an outside controller's request: `sim::Stepper`). Ignored while `yaw_control` is
    /// on; `None` = the forces of `actuator_n`.
    #[serde(default)]
    pub yaw_moment_nm: Option<f64>,
    /// Direct drive torque at the propshaft (N m, within the drive-torque limit
    /// `max_drive_torque_nm` either way), in place of `throttle` and the speed controller;
    /// `None` = the throttle, or else the speed controller.
    #[serde(default)]
    pub drive_torque_nm: Option<f64>,
}

/// A car's own command, on its entity, for an app with many cars (a batch of scenes): the vehicle
/// systems read it in place of the app's [`DriveCommand`] resource, which the single-car app (the
/// window, a replay, `tvdsim run`) writes.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct CarCommand(pub DriveCommand);
