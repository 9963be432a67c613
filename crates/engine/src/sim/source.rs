//! Who writes this tick's [`DriveCommand`]: exactly one source a tick. The scene's maneuver
//! timeline is sim's own; a driver (the window) or a replay writes it from outside, each only while
//! [`CommandSource`] names it, so no two writers ever race for the command.

use bevy::prelude::*;

use super::maneuver::kind_command;
use super::settings::{SimClock, SimSettings};
use super::telemetry::Telemetry;
use crate::scene::ManeuverSpec;
use crate::vehicle::DriveCommand;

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

/// The maneuver's command at time `t_s` (0 = start of the measured part).
pub fn maneuver_command(m: &ManeuverSpec, t_s: f64) -> DriveCommand {
    DriveCommand {
        target_speed_kmh: m.target_speed_kmh.value_at(t_s),
        steer_deg: m.steer_deg.value_at(t_s),
        actuator_n: [m.actuator1_n.value_at(t_s), m.actuator2_n.value_at(t_s)],
        throttle: None,
        yaw_control: false,
        yaw_moment_nm: None,
        drive_torque_nm: None,
    }
}

/// Writes the timeline's command for this tick (runs only while the source is the timeline):
/// the schedules, or the maneuver kind's own command from the car's last sample.
pub(super) fn timeline_command(
    settings: Res<SimSettings>,
    clock: Res<SimClock>,
    mut telemetry: ResMut<Telemetry>,
    mut command: ResMut<DriveCommand>,
) {
    *command = timeline_step(&settings, *clock, &mut telemetry);
}

/// The timeline's command of one run for the tick `clock` is at (the single-car app's resources
/// or a batch car's own slot): the maneuver kind's command from the run's last sample, with the
/// scene's control mode.
pub(super) fn timeline_step(
    settings: &SimSettings,
    clock: SimClock,
    telemetry: &mut Telemetry,
) -> DriveCommand {
    let t = settings.time_at(clock.tick);
    let mut command = kind_command(
        &settings.scene,
        t,
        telemetry.latest.as_ref(),
        &mut telemetry.maneuver,
    );
    // The scene's control mode switches the yaw controller on for the whole run.
    command.yaw_control = settings.scene.control.is_on();
    command
}
