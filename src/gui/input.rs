//! Keyboard driving. The first driving key hands the command over from the scene's timeline to
//! the keyboard (`CommandSource::Driver`), starting from the command in force; the simulation
//! reads it from the same `DriveCommand` resource either way.

use bevy::prelude::*;

use super::WindowSet;
use super::camera::CameraMode;
use super::vehicle_visual::ShowForces;
use crate::sim::CommandSource;
use crate::sim::{CarTemplate, Restart, RunCause, SimSettings};
use crate::vehicle::DriveCommand;

/// Keyboard driving state beyond the command itself.
#[derive(Resource, Debug, Clone, Copy)]
pub struct Manual {
    /// Keep the steer angle when the steering keys are released (otherwise it returns to zero).
    pub hold_steer: bool,
    /// Force applied when an actuator is switched on (N).
    pub actuator_force_n: [f64; 2],
    /// Whether each actuator is switched on.
    pub actuator_on: [bool; 2],
}

impl Default for Manual {
    fn default() -> Self {
        Self {
            hold_steer: true,
            actuator_force_n: [7200.0; 2],
            actuator_on: [false; 2],
        }
    }
}

/// Every key the window knows, for the on-screen help.
pub const KEYS: &[(&str, &str)] = &[
    (
        "Up / Down",
        "target speed +/- 5 km/h (throttle mode: drive / brake while held)",
    ),
    (
        "T",
        "throttle mode on / off (direct drive torque instead of the speed controller)",
    ),
    ("Left / Right", "steer left / right (progressive)"),
    ("H", "hold the steer angle on / off (off: it re-centres)"),
    ("1 / 2", "actuator 1 (B1/C1) / 2 (B2/C2) on / off"),
    ("C", "camera: chase, top-down, orbit (right-drag, wheel)"),
    ("F", "tire force arrows on / off"),
    ("G", "graphics quality: low, medium, high"),
    ("P", "pause / resume"),
    ("N", "one physics step (while paused)"),
    ("R", "reset: the scene from its start"),
    ("V", "record start / stop (saved under recordings/)"),
    ("[ / ]", "time scale down / up (0.1x to 10x)"),
    ("Esc", "close"),
];

/// How fast the steering keys turn the wheels.
const STEER_RATE_DEGPS: f64 = 12.0;
/// The steer limit of the keys and the stick.
pub const MAX_STEER_DEG: f64 = 30.0;
/// What one press of a speed key or the d-pad changes the target by.
const TARGET_STEP_KMH: f64 = 5.0;
/// The highest target the keys and the d-pad set.
const MAX_TARGET_KMH: f64 = 200.0;

/// View, pause, time scale and single step: in every window, playback included.
pub fn plugin(app: &mut App) {
    app.init_resource::<Manual>()
        .add_systems(Update, view_keys.in_set(WindowSet::Input))
        .add_systems(Update, single_step.in_set(WindowSet::Simulate));
}

/// Driving and reset: only when the user drives (not while a replay plays). The keys write the
/// command only once the driver has it; the first driving key takes it over.
pub fn driving_plugin(app: &mut App) {
    app.add_systems(
        Update,
        (
            take_over_on_keys.run_if(resource_equals(CommandSource::Timeline)),
            driving_keys.run_if(resource_equals(CommandSource::Driver)),
            reset_key,
        )
            .chain()
            .in_set(WindowSet::Input),
    );
}

/// The keys that drive (and so take the command over from the scene's timeline).
const DRIVING_KEYS: [KeyCode; 7] = [
    KeyCode::ArrowUp,
    KeyCode::ArrowDown,
    KeyCode::ArrowLeft,
    KeyCode::ArrowRight,
    KeyCode::Digit1,
    KeyCode::Digit2,
    KeyCode::KeyT,
];

fn take_over_on_keys(
    keys: Res<ButtonInput<KeyCode>>,
    mut source: ResMut<CommandSource>,
    command: Res<DriveCommand>,
    mut manual: ResMut<Manual>,
) {
    if keys.any_just_pressed(DRIVING_KEYS) {
        take_over(&mut source, &command, &mut manual);
    }
}

fn driving_keys(
    keys: Res<ButtonInput<KeyCode>>,
    time: Res<Time<Real>>,
    mut command: ResMut<DriveCommand>,
    mut manual: ResMut<Manual>,
) {
    if keys.just_pressed(KeyCode::KeyH) {
        manual.hold_steer = !manual.hold_steer;
    }
    if keys.just_pressed(KeyCode::KeyT) {
        command.throttle = match command.throttle {
            Some(_) => None,
            None => Some(0.0),
        };
    }
    if command.throttle.is_some() {
        let up = f64::from(u8::from(keys.pressed(KeyCode::ArrowUp)));
        let down = f64::from(u8::from(keys.pressed(KeyCode::ArrowDown)));
        command.throttle = Some(up - down);
    } else {
        if keys.just_pressed(KeyCode::ArrowUp) {
            step_target_speed(&mut command, 1.0);
        }
        if keys.just_pressed(KeyCode::ArrowDown) {
            step_target_speed(&mut command, -1.0);
        }
    }
    let dt = time.delta_secs_f64();
    let mut steering = false;
    if keys.pressed(KeyCode::ArrowLeft) {
        command.steer_deg += STEER_RATE_DEGPS * dt;
        steering = true;
    }
    if keys.pressed(KeyCode::ArrowRight) {
        command.steer_deg -= STEER_RATE_DEGPS * dt;
        steering = true;
    }
    if !steering && !manual.hold_steer {
        let back = STEER_RATE_DEGPS * 2.0 * dt;
        command.steer_deg -= command.steer_deg.clamp(-back, back);
    }
    command.steer_deg = command.steer_deg.clamp(-MAX_STEER_DEG, MAX_STEER_DEG);
    for (a, key) in [KeyCode::Digit1, KeyCode::Digit2].into_iter().enumerate() {
        if keys.just_pressed(key) {
            manual.actuator_on[a] = !manual.actuator_on[a];
        }
    }
    set_actuators(&mut command, &manual);
}

/// The first driving input hands the command over from the scene's timeline, starting from the
/// command in force (so a running maneuver's actuator states carry over).
pub fn take_over(source: &mut CommandSource, command: &DriveCommand, manual: &mut Manual) {
    if *source == CommandSource::Timeline {
        *source = CommandSource::Driver;
        manual.actuator_on = command.actuator_n.map(|f| f > 0.0);
    }
}

/// One step of the speed target up (`+1.0`) or down (`-1.0`), within 0-200 km/h.
pub fn step_target_speed(command: &mut DriveCommand, direction: f64) {
    command.target_speed_kmh =
        (command.target_speed_kmh + direction * TARGET_STEP_KMH).clamp(0.0, MAX_TARGET_KMH);
}

/// Each actuator's press-on force: its slider's force while it is on, zero while it is off.
pub fn set_actuators(command: &mut DriveCommand, manual: &Manual) {
    for a in 0..2 {
        command.actuator_n[a] = if manual.actuator_on[a] {
            manual.actuator_force_n[a]
        } else {
            0.0
        };
    }
}

/// What the view keys and the gamepad's view buttons do, whichever device asked.
#[derive(Debug, Clone, Copy)]
pub enum ViewAction {
    /// The next camera (chase, top-down, orbit).
    NextCamera,
    /// Force arrows on or off.
    ToggleForces,
    /// Pause or resume the virtual clock.
    TogglePause,
}

impl ViewAction {
    /// Does it to the camera, the force arrows or the virtual clock.
    pub fn apply(self, camera: &mut CameraMode, forces: &mut ShowForces, time: &mut Time<Virtual>) {
        match self {
            Self::NextCamera => *camera = camera.next(),
            Self::ToggleForces => forces.0 = !forces.0,
            Self::TogglePause if time.is_paused() => time.unpause(),
            Self::TogglePause => time.pause(),
        }
    }
}

/// The scene in force, from its start, with a fresh car (R, or the gamepad's Select).
pub fn reset(settings: &SimSettings, template: &CarTemplate) -> Restart {
    Restart::new(settings.scene.clone(), template.0.clone(), RunCause::Reset)
}

fn view_keys(
    keys: Res<ButtonInput<KeyCode>>,
    mut camera: ResMut<CameraMode>,
    mut forces: ResMut<ShowForces>,
    mut time: ResMut<Time<Virtual>>,
    mut exit: MessageWriter<AppExit>,
) {
    for (key, action) in [
        (KeyCode::KeyC, ViewAction::NextCamera),
        (KeyCode::KeyF, ViewAction::ToggleForces),
        (KeyCode::KeyP, ViewAction::TogglePause),
    ] {
        if keys.just_pressed(key) {
            action.apply(&mut camera, &mut forces, &mut time);
        }
    }
    if keys.just_pressed(KeyCode::BracketLeft) {
        let s = (time.relative_speed_f64() / 2.0).max(0.1);
        time.set_relative_speed_f64(s);
    }
    if keys.just_pressed(KeyCode::BracketRight) {
        let s = (time.relative_speed_f64() * 2.0).min(10.0);
        time.set_relative_speed_f64(s);
    }
    if keys.just_pressed(KeyCode::Escape) {
        exit.write(AppExit::Success);
    }
}

fn reset_key(
    keys: Res<ButtonInput<KeyCode>>,
    settings: Res<SimSettings>,
    template: Res<CarTemplate>,
    mut restarts: MessageWriter<Restart>,
) {
    if keys.just_pressed(KeyCode::KeyR) {
        restarts.write(reset(&settings, &template));
    }
}

/// While paused, N runs exactly one fixed physics tick.
fn single_step(world: &mut World) {
    let step = world
        .resource::<ButtonInput<KeyCode>>()
        .just_pressed(KeyCode::KeyN);
    if step && world.resource::<Time<Virtual>>().is_paused() {
        world.run_schedule(bevy::app::FixedMain);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use crate::sim::build_car;

    /// The keyboard's driving systems alone, with the command held by `source`.
    fn app_with_keys(source: CommandSource) -> App {
        let scene = Scene::default();
        let car = build_car(&scene).unwrap();
        let mut app = App::new();
        app.add_plugins(MinimalPlugins)
            .add_message::<Restart>()
            .init_resource::<ButtonInput<KeyCode>>()
            .init_resource::<Manual>()
            .insert_resource(source)
            .init_resource::<DriveCommand>()
            .insert_resource(SimSettings::new(scene))
            .insert_resource(CarTemplate(car))
            .add_plugins(driving_plugin);
        app
    }

    fn press(app: &mut App, key: KeyCode) {
        let mut keys = app.world_mut().resource_mut::<ButtonInput<KeyCode>>();
        keys.reset_all();
        keys.press(key);
    }

    #[test]
    fn the_keys_take_the_command_from_the_timeline_but_never_from_a_replay() {
        let mut app = app_with_keys(CommandSource::Replay);
        press(&mut app, KeyCode::ArrowUp);
        app.update();
        assert_eq!(
            *app.world().resource::<CommandSource>(),
            CommandSource::Replay
        );
        assert_eq!(
            *app.world().resource::<DriveCommand>(),
            DriveCommand::default()
        );
        let mut app = app_with_keys(CommandSource::Timeline);
        press(&mut app, KeyCode::ArrowUp);
        app.update();
        assert_eq!(
            *app.world().resource::<CommandSource>(),
            CommandSource::Driver
        );
        assert_eq!(app.world().resource::<DriveCommand>().target_speed_kmh, 5.0);
    }
}
