//! What an export is made of: plain data (no simulation types), so any run, live or re-simulated
//! from a replay, exports the same way.

use super::plots::{ActuatorState, BodyState, CommandState, WheelState, YawControlState};

/// The four corners' names, in the order of [`Tick::wheels`] (front-left, front-right, rear-left,
/// rear-right); they name the wheel topics and frames.
pub const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The car's shape, for the 3-D scene and the wheel frames. Chassis frame: ISO 8855 body axes (x
/// forward, y left, z up), origin at the centre of gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarShape {
    /// Each wheel's centre in the chassis frame at rest (m), [`CORNERS`] order.
    pub wheel_centres_m: [[f64; 3]; 4],
    /// Unloaded wheel radius (m): the drawn wheel's.
    pub wheel_radius_m: f64,
    /// Drawn tire width (m; display only).
    pub wheel_width_m: f64,
    /// The drawn body box's centre in the chassis frame (m).
    pub body_centre_m: [f64; 3],
    /// The drawn body box's half extents along x, y, z (m).
    pub body_half_extents_m: [f64; 3],
    /// CG height above the ground at rest (m): the chassis frame's height above the world's
    /// ground plane (the samples carry no heave, so the body is drawn at its design height).
    pub cg_height_m: f64,
}

/// One sample of the run: the plot topics' messages, and what places the frames.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// The body (its `t_s`, `x_m`, `y_m`, `heading_deg` and `roll_deg` place the chassis frame).
    pub body: BodyState,
    /// The command.
    pub command: CommandState,
    /// The four wheels, [`CORNERS`] order.
    pub wheels: [WheelState; 4],
    /// Each wheel's road-wheel steer angle (degrees, positive = left; 0 at the rear).
    pub wheel_steer_deg: [f64; 4],
    /// Actuator 1 and 2.
    pub actuators: [ActuatorState; 2],
    /// Every shaft's speed (rad/s), in [`McapRun::shaft_names`]' order.
    pub shafts_radps: Vec<f64>,
    /// The yaw controller.
    pub yaw_control: YawControlState,
}

/// A whole run to export.
#[derive(Debug, Clone, Copy)]
pub struct McapRun<'a> {
    /// The scene's name (the metadata's).
    pub scene_name: &'a str,
    /// The scene as RON text, as it ran (the metadata record `scene`).
    pub scene_ron: &'a str,
    /// The run's summary as JSON text (the metadata record `summary`).
    pub summary_json: &'a str,
    /// Scene time at the run's start, when the car stood at rest (s; `-launch_s`): log time 0.
    pub start_time_s: f64,
    /// The car's shape.
    pub car: CarShape,
    /// The driveline's shaft names (`/shaft/<name>` topics).
    pub shaft_names: &'a [String],
    /// The two actuators' names (`/actuator/<name>` topics).
    pub actuator_names: &'a [String; 2],
    /// The samples, in time order.
    pub ticks: &'a [Tick],
    /// Every file the run read besides the scene (the metadata record `files`).
    pub files: &'a [FileRecord],
}

/// One file a run read (its tire file), as the metadata names it: the same role, path and
/// SHA-256 a replay of the run embeds it with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileRecord {
    /// The scene field that names the file (`tire.file`).
    pub role: String,
    /// The path the scene holds.
    pub path: String,
    /// The SHA-256 of the file's bytes, 64 hexadecimal digits.
    pub sha256: String,
    /// The file's length in bytes.
    pub bytes: u64,
}
