//! The plot topics: every CSV quantity as a protobuf message, one message type per kind of thing
//! (body, command, wheel, actuator, shaft, yaw controller), so Foxglove's Plot panel can plot any
//! field (`/wheel/rl.fx_n`, `/actuator/B1.slip_power_w`, ...). Field names and units are the
//! CSV's (`export::csv`), so a column and its topic field read the same.
//!
//! The schemas are derived by `foxglove::Encode` (a proto3 `FileDescriptorSet` per message, built
//! at run time from the Rust types: no `protoc` at build time).

use foxglove::Encode;

/// The body's state after a tick (the CSV's first columns).
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct BodyState {
    /// Scene time (s, 0 = start of the measured part; negative during the launch).
    pub t_s: f64,
    /// CG position, forward of the start (m).
    pub x_m: f64,
    /// CG position, left of the start (m).
    pub y_m: f64,
    /// Unwrapped heading (degrees, positive = turned left).
    pub heading_deg: f64,
    /// Speed of the CG (km/h).
    pub speed_kmh: f64,
    /// Yaw rate (degrees/s, positive turning left).
    pub yaw_rate_degps: f64,
    /// Acceleration along the body's left axis (m/s^2).
    pub lateral_accel_mps2: f64,
    /// Body sideslip angle at the CG (degrees).
    pub sideslip_deg: f64,
    /// Roll angle (degrees, positive = left side up).
    pub roll_deg: f64,
    /// Body up-axis vertical component (1 upright, < 0 upside down).
    pub up_z: f64,
    /// Drive torque at the propshaft (N m).
    pub drive_torque_nm: f64,
}

/// The tick's command.
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct CommandState {
    /// Speed the speed controller holds (km/h).
    pub target_speed_kmh: f64,
    /// Mean front-wheel (road-wheel) steer angle (degrees, positive = left).
    pub steer_deg: f64,
    /// Press-on force commanded for actuator 1 (N).
    pub actuator_1_n: f64,
    /// Press-on force commanded for actuator 2 (N).
    pub actuator_2_n: f64,
    /// Direct throttle, a fraction -1..1 of the drive-torque limit (0 when the speed controller
    /// drives; see `throttle_on`).
    pub throttle: f64,
    /// Whether `throttle` replaces the speed controller this tick.
    pub throttle_on: bool,
    /// Whether the yaw-rate controller drives the actuators this tick.
    pub yaw_control: bool,
}

/// One wheel after a tick, tire quantities in the wheel frame (ISO).
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct WheelState {
    /// Spin speed (rad/s, positive rolling forward).
    pub omega_radps: f64,
    /// Longitudinal slip (dimensionless).
    pub kappa: f64,
    /// Slip angle (degrees).
    pub alpha_deg: f64,
    /// Longitudinal tire force (N, positive drives).
    pub fx_n: f64,
    /// Lateral tire force (N, positive pushes left).
    pub fy_n: f64,
    /// Normal load (N).
    pub fz_n: f64,
    /// Inclination to the ground (degrees, as fed to the Magic Formula).
    pub camber_deg: f64,
    /// Loaded radius, wheel centre to ground (m).
    pub loaded_radius_m: f64,
    /// The road's friction scale under the wheel (1 on dry asphalt).
    pub mu_scale: f64,
}

/// A friction element's state (the driveline's `SlipState`, in its order).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Encode)]
pub enum ActuatorMode {
    /// No press-on force.
    #[default]
    Open,
    /// Sliding with positive relative speed ("slip+").
    SlipForward,
    /// Relative speed held at zero.
    Stuck,
    /// Sliding with negative relative speed ("slip-").
    SlipBackward,
}

/// One actuator (brake or clutch) after a tick.
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct ActuatorState {
    /// Press-on force commanded (N).
    pub force_n: f64,
    /// Friction torque it carried (N m).
    pub torque_nm: f64,
    /// Open, stuck or slipping (plots as its number: 0 open, 1 slip+, 2 stuck, 3 slip-).
    pub state: ActuatorMode,
    /// Slip power (W, >= 0).
    pub slip_power_w: f64,
}

/// One driveline shaft's speed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct ShaftState {
    /// Speed (rad/s).
    pub speed_radps: f64,
}

/// The yaw controller's reference and demand (zero when it is off).
#[derive(Debug, Clone, Copy, Default, PartialEq, Encode)]
pub struct YawControlState {
    /// Reference yaw rate (degrees/s, positive turning left).
    pub yaw_rate_ref_degps: f64,
    /// Desired yaw moment (N m, positive turning left).
    pub yaw_moment_demand_nm: f64,
}

/// A name as a topic segment: ASCII letters, digits, `-` and `_` kept, anything else `_` (a
/// shaft or actuator name never adds a level or an odd character to a topic).
pub(super) fn topic_segment(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "_".to_string() } else { s }
}
