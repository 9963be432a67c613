//! Cameras: chase (behind the car), top-down (like the paper's trajectory plots) and free orbit
//! (drag with the right mouse button, wheel to zoom). C cycles them; the panel has buttons too.

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;

use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};

use super::WindowSet;
use super::vehicle_visual::CarVisualRoot;
use crate::window_options::Quality;

/// Which camera the window looks through.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub enum CameraMode {
    /// Behind and above the car, looking where it heads.
    Chase,
    /// High above the car, north up, like the paper's trajectory plots.
    TopDown,
    /// Around the car at a yaw and pitch (rad) and a distance (m) the mouse sets.
    Orbit { yaw: f32, pitch: f32, distance: f32 },
}

impl CameraMode {
    /// Its name on the HUD's buttons.
    pub fn label(self) -> &'static str {
        match self {
            CameraMode::Chase => "chase",
            CameraMode::TopDown => "top-down",
            CameraMode::Orbit { .. } => "orbit",
        }
    }

    /// The camera the C key goes to next.
    pub fn next(self) -> Self {
        match self {
            CameraMode::Chase => CameraMode::TopDown,
            CameraMode::TopDown => Self::orbit(),
            CameraMode::Orbit { .. } => CameraMode::Chase,
        }
    }

    /// The orbit camera's starting view.
    pub fn orbit() -> Self {
        CameraMode::Orbit {
            yaw: 0.8,
            pitch: 0.45,
            distance: 14.0,
        }
    }
}

/// The camera, its modes and its mouse controls.
pub fn plugin(app: &mut App) {
    app.insert_resource(CameraMode::Chase)
        .add_systems(Startup, spawn_camera.after(super::view::setup_view))
        .add_systems(Update, apply_quality.in_set(WindowSet::Views))
        .add_systems(
            Update,
            (orbit_controls, follow_car)
                .chain()
                .in_set(WindowSet::Camera),
        );
}

/// The 3-D camera renders into the view's texture (see [`super::view`]); its MSAA and
/// tonemapping follow the quality.
fn spawn_camera(mut commands: Commands, view: Res<super::view::View3d>, quality: Res<Quality>) {
    let knobs = quality.knobs();
    commands.spawn((
        Camera3d::default(),
        Camera {
            order: -1,
            ..default()
        },
        super::view::target(&view),
        msaa(knobs.msaa_samples),
        tonemapping(knobs.tonemapping),
        Transform::from_xyz(-10.0, 4.0, 0.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

fn msaa(samples: u32) -> Msaa {
    match samples {
        0 | 1 => Msaa::Off,
        2 => Msaa::Sample2,
        4 => Msaa::Sample4,
        _ => Msaa::Sample8,
    }
}

fn tonemapping(on: bool) -> (Tonemapping, DebandDither) {
    if on {
        (Tonemapping::default(), DebandDither::Enabled)
    } else {
        (Tonemapping::None, DebandDither::Disabled)
    }
}

/// A quality change reaches the 3-D camera.
fn apply_quality(
    quality: Res<Quality>,
    mut cams: Query<(&mut Msaa, &mut Tonemapping, &mut DebandDither), With<Camera3d>>,
) {
    if !quality.is_changed() {
        return;
    }
    let knobs = quality.knobs();
    for (mut m, mut t, mut d) in &mut cams {
        *m = msaa(knobs.msaa_samples);
        (*t, *d) = tonemapping(knobs.tonemapping);
    }
}

fn orbit_controls(
    mut mode: ResMut<CameraMode>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
) {
    if let CameraMode::Orbit {
        yaw,
        pitch,
        distance,
    } = &mut *mode
    {
        if buttons.pressed(MouseButton::Right) {
            *yaw -= motion.delta.x * 0.005;
            *pitch = (*pitch + motion.delta.y * 0.005).clamp(0.05, 1.5);
        }
        *distance = (*distance * (1.0 - scroll.delta.y * 0.1)).clamp(3.0, 400.0);
    }
}

/// Moves the camera after the car; smoothed so motion stays fluid between physics ticks.
fn follow_car(
    time: Res<Time>,
    mode: Res<CameraMode>,
    options: Res<super::DriveOptions>,
    cars: Query<&Transform, (With<CarVisualRoot>, Without<Camera3d>)>,
    mut cams: Query<&mut Transform, With<Camera3d>>,
) {
    let (Ok(car), Ok(mut cam)) = (cars.single(), cams.single_mut()) else {
        return;
    };
    let target = car.translation;
    let forward = (car.rotation * Vec3::X).with_y(0.0).normalize_or(Vec3::X);
    let (eye, up) = match *mode {
        CameraMode::Chase => (target - forward * 9.0 + Vec3::Y * 3.5, Vec3::Y),
        CameraMode::TopDown => (target + Vec3::Y * 120.0, Vec3::NEG_Z),
        CameraMode::Orbit {
            yaw,
            pitch,
            distance,
        } => (
            target
                + distance
                    * Vec3::new(
                        yaw.cos() * pitch.cos(),
                        pitch.sin(),
                        yaw.sin() * pitch.cos(),
                    ),
            Vec3::Y,
        ),
    };
    // A screenshot run frames the car exactly (no smoothing lag), so pictures are comparable.
    let k = if options.screenshot.is_some() {
        1.0
    } else {
        1.0 - (-8.0 * time.delta_secs()).exp()
    };
    cam.translation = cam.translation.lerp(eye, k);
    cam.look_at(target, up);
}
