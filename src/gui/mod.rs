//! The window: the same [`crate::sim::SimPlugin`] as the headless runner, with visuals, cameras,
//! keyboard input and egui panels as plugins on top.
//!
//! [`GuiPlugin`] carries the window's mode, drive or replay, so no plugin reads the World while it
//! is built. Each frame's work runs in the ordered `WindowSet`s: input, then the physics run
//! outside the fixed loop, then the car's drawn pose, then the camera that follows it, then the
//! views drawn from both, so a frame never shows the camera a frame behind the car.

mod camera;
mod controls;
mod course;
mod egui_shader;
mod file_browser;
mod flat_material;
mod gamepad;
mod history;
mod input;
mod lever;
mod pad;
mod palette;
mod panels;
mod playback;
mod quality;
mod recording;
mod screenshot;
mod stepping;
mod surface;
mod tire_marks;
mod vehicle_visual;
mod view;
mod window_size;

pub use crate::window_options::{DriveOptions, Quality, QualityRequest, WindowSize};
pub use history::{HISTORY_S, WindowHistory};
pub use playback::Playback;
pub use quality::{QualityKnobs, QualityReason, auto_quality};
pub use window_size::fit_to_monitor;

use bevy::prelude::*;
use bevy_egui::EguiPlugin;

use crate::replay::ReplayPlugin;
use crate::scene::Scene;
use crate::sim::{SimPlugin, SimSettings};
use crate::vehicle::Car;

/// What the window does with the simulation.
#[derive(Debug, Clone)]
pub enum WindowMode {
    /// The user drives: keyboard, gamepad, the control panel and recording.
    Drive,
    /// A replay plays its recorded commands: no driving, no editing, no recording of it.
    Replay(Box<Playback>),
}

/// The window's per-frame work in `Update`, in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum WindowSet {
    /// Keys, gamepad and the record key: what the user asks for this frame.
    Input,
    /// Physics ticks run outside the fixed loop (a seek's run-ahead, the single step).
    Simulate,
    /// The car's drawn pose, interpolated between physics ticks, and its wheels.
    Pose,
    /// The camera, after the pose it follows.
    Camera,
    /// What is drawn from the car and the camera: lamps, arrows, markings, the screenshot.
    Views,
}

/// Everything drawn on top of the simulation, in drive or replay mode.
pub struct GuiPlugin {
    /// How the session was asked to run (screenshot, `--record`).
    pub options: DriveOptions,
    /// Driving or playing a replay.
    pub mode: WindowMode,
}

impl Plugin for GuiPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(self.options.clone())
            .configure_sets(
                Update,
                (
                    WindowSet::Input,
                    WindowSet::Simulate,
                    WindowSet::Pose,
                    WindowSet::Camera,
                    WindowSet::Views,
                )
                    .chain(),
            )
            .add_plugins(EguiPlugin::default())
            .add_plugins((
                quality::QualityPlugin {
                    request: self.options.quality,
                },
                window_size::WindowSizePlugin {
                    size: self.options.size,
                },
                view::plugin,
                history::plugin,
                egui_shader::plugin,
                flat_material::plugin,
            ))
            .add_plugins((
                pad::plugin,
                course::plugin,
                surface::plugin,
                vehicle_visual::plugin,
                camera::plugin,
                input::plugin,
                gamepad::view_plugin,
                panels::plugin,
                screenshot::plugin,
                stepping::plugin,
                tire_marks::plugin,
            ));
        match &self.mode {
            WindowMode::Replay(playback) => {
                app.add_plugins(playback::PlaybackPlugin {
                    playback: (**playback).clone(),
                });
            }
            WindowMode::Drive => {
                app.add_plugins((
                    controls::plugin,
                    input::driving_plugin,
                    gamepad::driving_plugin,
                    recording::RecordingPlugin {
                        target: self.options.record.clone(),
                    },
                ));
            }
        }
    }
}

/// Whether a window can be opened here (an X11 display; this build has no Wayland backend).
pub fn display_available() -> bool {
    std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
}

/// Opens the simulator window on a scene, or on a replay's first segment for playback; returns
/// when the window closes.
pub fn run_window(
    scene: Scene,
    car: Car,
    options: DriveOptions,
    playback: Option<Playback>,
) -> AppExit {
    let mut app = App::new();
    let title = match &playback {
        Some(p) => format!("tvdsim - replay {}", p.path.display()),
        None => format!("tvdsim - {}", scene.name),
    };
    let mode = match playback {
        Some(p) => WindowMode::Replay(Box::new(p)),
        None => WindowMode::Drive,
    };
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title,
            resolution: options.size.initial(),
            ..default()
        }),
        ..default()
    }))
    .add_plugins(SimPlugin {
        settings: SimSettings::new(scene),
        car,
    })
    .add_plugins(ReplayPlugin)
    .add_plugins(GuiPlugin { options, mode });
    app.run()
}
