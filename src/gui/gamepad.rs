//! Gamepad driving, on bevy's gamepad components (pure Rust, always built); real devices reach
//! them through gilrs only in builds with the `gamepad` feature (it needs libudev-dev on Linux).
//!
//! Mapping (standard layout): left stick X steers (full deflection = the steer limit; with hold on
//! the angle stays when the stick centres), right / left trigger drive / brake in throttle mode,
//! d-pad up / down change the target speed by 5 km/h, South (A) and East (B) switch actuator 1 and
//! 2, West (X) changes the camera, North (Y) shows the force arrows, Start pauses, Select resets.

use bevy::input::gamepad::{Gamepad, GamepadAxis, GamepadButton};
use bevy::prelude::*;

use super::WindowSet;
use super::camera::CameraMode;
use super::input::{
    MAX_STEER_DEG, Manual, ViewAction, reset, set_actuators, step_target_speed, take_over,
};
use super::vehicle_visual::ShowForces;
use crate::sim::CommandSource;
use crate::sim::{CarTemplate, Restart, SimSettings};
use crate::vehicle::DriveCommand;

/// Stick and trigger travel ignored around rest.
const DEADZONE: f32 = 0.08;

/// The button-to-action table, for the on-screen help.
pub const BUTTONS: &[(&str, &str)] = &[
    ("left stick", "steer"),
    ("RT / LT", "drive / brake (throttle mode)"),
    ("d-pad up / down", "target speed +/- 5 km/h"),
    ("A / B", "actuator 1 / 2 on / off"),
    ("X", "camera"),
    ("Y", "tire force arrows"),
    ("Start", "pause / resume"),
    ("Select", "reset"),
];

/// Gamepad driving and reset, in the window that drives (not while a replay plays). The pad
/// writes the command only once the driver has it; the first driving input takes it over.
pub fn driving_plugin(app: &mut App) {
    app.add_systems(
        Update,
        (
            take_over_on_pad.run_if(resource_equals(CommandSource::Timeline)),
            gamepad_driving.run_if(resource_equals(CommandSource::Driver)),
            gamepad_reset,
        )
            .chain()
            .in_set(WindowSet::Input),
    );
}

/// The pad's view buttons (camera, force arrows, pause): in every window.
pub fn view_plugin(app: &mut App) {
    app.add_systems(Update, gamepad_view.in_set(WindowSet::Input));
}

fn beyond_deadzone(v: f32) -> Option<f64> {
    (v.abs() > DEADZONE).then_some(f64::from(v))
}

/// The stick's X deflection (-1 full left .. 1 full right), if it is out of its deadzone.
fn stick(pad: &Gamepad) -> Option<f64> {
    pad.get(GamepadAxis::LeftStickX).and_then(beyond_deadzone)
}

/// The pedals (right trigger drives, left brakes), if either is pressed beyond its deadzone.
fn pedals(pad: &Gamepad) -> Option<f64> {
    let drive = pad.get(GamepadButton::RightTrigger2).unwrap_or(0.0);
    let brake = pad.get(GamepadButton::LeftTrigger2).unwrap_or(0.0);
    beyond_deadzone(drive.max(brake)).map(|_| f64::from(drive - brake))
}

fn take_over_on_pad(
    pads: Query<&Gamepad>,
    mut source: ResMut<CommandSource>,
    command: Res<DriveCommand>,
    mut manual: ResMut<Manual>,
) {
    let buttons = [
        GamepadButton::DPadUp,
        GamepadButton::DPadDown,
        GamepadButton::South,
        GamepadButton::East,
    ];
    for pad in &pads {
        if stick(pad).is_some()
            || pedals(pad).is_some()
            || pad.get_just_pressed().any(|b| buttons.contains(b))
        {
            take_over(&mut source, &command, &mut manual);
        }
    }
}

fn gamepad_reset(
    pads: Query<&Gamepad>,
    settings: Res<SimSettings>,
    template: Res<CarTemplate>,
    mut restarts: MessageWriter<Restart>,
) {
    if pads
        .iter()
        .any(|pad| pad.just_pressed(GamepadButton::Select))
    {
        restarts.write(reset(&settings, &template));
    }
}

fn gamepad_driving(
    pads: Query<&Gamepad>,
    mut command: ResMut<DriveCommand>,
    mut manual: ResMut<Manual>,
) {
    for pad in &pads {
        let (steer, pedals) = (stick(pad), pedals(pad));
        // stick left (negative x) steers left (positive steer)
        match steer {
            Some(x) => command.steer_deg = -x * MAX_STEER_DEG,
            None if !manual.hold_steer => command.steer_deg = 0.0,
            None => {}
        }
        match pedals {
            Some(p) => command.throttle = Some(p.clamp(-1.0, 1.0)),
            None if command.throttle.is_some() => command.throttle = Some(0.0),
            None => {}
        }
        if pad.just_pressed(GamepadButton::DPadUp) {
            command.throttle = None;
            step_target_speed(&mut command, 1.0);
        }
        if pad.just_pressed(GamepadButton::DPadDown) {
            command.throttle = None;
            step_target_speed(&mut command, -1.0);
        }
        for (a, b) in [GamepadButton::South, GamepadButton::East]
            .into_iter()
            .enumerate()
        {
            if pad.just_pressed(b) {
                manual.actuator_on[a] = !manual.actuator_on[a];
            }
        }
        set_actuators(&mut command, &manual);
    }
}

fn gamepad_view(
    pads: Query<&Gamepad>,
    mut camera: ResMut<CameraMode>,
    mut forces: ResMut<ShowForces>,
    mut time: ResMut<Time<Virtual>>,
) {
    for pad in &pads {
        for (button, action) in [
            (GamepadButton::West, ViewAction::NextCamera),
            (GamepadButton::North, ViewAction::ToggleForces),
            (GamepadButton::Start, ViewAction::TogglePause),
        ] {
            if pad.just_pressed(button) {
                action.apply(&mut camera, &mut forces, &mut time);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::input::InputPlugin;
    use bevy::input::gamepad::{
        GamepadConnection, GamepadConnectionEvent, RawGamepadAxisChangedEvent,
        RawGamepadButtonChangedEvent, RawGamepadEvent,
    };

    use crate::scene::Scene;
    use crate::sim::RunCause;
    use crate::sim::build_car;

    /// An app with bevy's input plugin, this mapping and one connected pad.
    fn app_with_a_pad() -> (App, Entity) {
        let scene = Scene::default();
        let car = build_car(&scene).unwrap();
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, InputPlugin))
            .add_message::<Restart>()
            .init_resource::<Manual>()
            .init_resource::<CommandSource>()
            .init_resource::<DriveCommand>()
            .insert_resource(CameraMode::Chase)
            .insert_resource(ShowForces(false))
            .insert_resource(SimSettings::new(scene))
            .insert_resource(CarTemplate(car))
            .add_plugins((driving_plugin, view_plugin));
        let pad = app.world_mut().spawn_empty().id();
        // as bevy_gilrs reports a device
        app.world_mut().write_message(GamepadConnectionEvent::new(
            pad,
            GamepadConnection::Connected {
                name: "test pad".into(),
                vendor_id: None,
                product_id: None,
            },
        ));
        app.update();
        (app, pad)
    }

    fn axis(app: &mut App, pad: Entity, axis: GamepadAxis, v: f32) {
        app.world_mut()
            .write_message(RawGamepadEvent::Axis(RawGamepadAxisChangedEvent::new(
                pad, axis, v,
            )));
    }

    fn button(app: &mut App, pad: Entity, b: GamepadButton, v: f32) {
        app.world_mut()
            .write_message(RawGamepadEvent::Button(RawGamepadButtonChangedEvent::new(
                pad, b, v,
            )));
    }

    #[test]
    fn the_stick_steers_the_triggers_drive_and_the_buttons_switch_actuators() {
        let (mut app, pad) = app_with_a_pad();
        assert_eq!(
            *app.world().resource::<CommandSource>(),
            CommandSource::Timeline
        );
        axis(&mut app, pad, GamepadAxis::LeftStickX, -0.5);
        button(&mut app, pad, GamepadButton::RightTrigger2, 0.75);
        button(&mut app, pad, GamepadButton::South, 1.0);
        app.update();
        let world = app.world();
        assert_eq!(*world.resource::<CommandSource>(), CommandSource::Driver);
        let c = *world.resource::<DriveCommand>();
        assert!((c.steer_deg - 15.0).abs() < 1e-6, "half left stick: {c:?}");
        assert!((c.throttle.unwrap() - 0.75).abs() < 1e-6, "{c:?}");
        assert_eq!(c.actuator_n, [7200.0, 0.0]);
        // the trigger released: throttle mode stays, at zero; the stick centred: hold keeps 15 deg
        axis(&mut app, pad, GamepadAxis::LeftStickX, 0.0);
        button(&mut app, pad, GamepadButton::RightTrigger2, 0.0);
        button(&mut app, pad, GamepadButton::South, 0.0);
        button(&mut app, pad, GamepadButton::East, 1.0);
        app.update();
        let c = *app.world().resource::<DriveCommand>();
        assert_eq!(c.throttle, Some(0.0));
        assert!((c.steer_deg - 15.0).abs() < 1e-6, "{c:?}");
        assert_eq!(c.actuator_n, [7200.0, 7200.0]);
        // d-pad up: back to the speed controller, 5 km/h more
        button(&mut app, pad, GamepadButton::DPadUp, 1.0);
        app.update();
        let c = *app.world().resource::<DriveCommand>();
        assert_eq!((c.throttle, c.target_speed_kmh), (None, 5.0));
    }

    #[test]
    fn select_resets_and_start_pauses() {
        let (mut app, pad) = app_with_a_pad();
        button(&mut app, pad, GamepadButton::Select, 1.0);
        button(&mut app, pad, GamepadButton::Start, 1.0);
        app.update();
        let world = app.world_mut();
        assert!(world.resource::<Time<Virtual>>().is_paused());
        let restarts = world.resource::<Messages<Restart>>();
        let mut cursor = restarts.get_cursor();
        let causes: Vec<_> = cursor.read(restarts).map(|r| r.cause).collect();
        assert_eq!(causes, [RunCause::Reset]);
    }
}
