//! The window: the same [`crate::sim::SimPlugin`] as the headless runner, with visuals, cameras,
//! keyboard input and egui panels as plugins on top.

pub mod camera;
pub mod controls;
pub mod file_browser;
pub mod gamepad;
pub mod input;
pub mod lever;
pub mod pad;
pub mod panels;
pub mod playback;
pub mod recording;
pub mod screenshot;
pub mod stepping;
pub mod vehicle_visual;

use std::path::PathBuf;

use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy_egui::EguiPlugin;

use crate::replay::ReplayPlugin;
use crate::scene::Scene;
use crate::sim::{SimPlugin, SimSettings};
use crate::vehicle::Car;

/// How the window session was asked to run.
#[derive(Resource, Debug, Clone, Default)]
pub struct DriveOptions {
    /// Save a PNG of the window at scene time `after_s` and exit.
    pub screenshot: Option<PathBuf>,
    pub after_s: f64,
    /// Record from the start into this file.
    pub record: Option<PathBuf>,
}

/// Everything drawn on top of the simulation.
pub struct GuiPlugin;

impl Plugin for GuiPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(EguiPlugin::default()).add_plugins((
            pad::plugin,
            vehicle_visual::plugin,
            camera::plugin,
            input::plugin,
            gamepad::view_plugin,
            panels::plugin,
            screenshot::plugin,
            stepping::plugin,
        ));
        // A replay plays its recorded commands: no driving, no editing, no recording of it.
        if app.world().contains_resource::<playback::Playback>() {
            app.add_plugins(playback::plugin);
        } else {
            app.add_plugins((
                controls::plugin,
                input::driving_plugin,
                gamepad::driving_plugin,
                recording::plugin,
            ));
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
    playback: Option<playback::Playback>,
) -> AppExit {
    let mut app = App::new();
    let title = match &playback {
        Some(p) => format!("tvdsim - replay {}", p.path.display()),
        None => format!("tvdsim - {}", scene.name),
    };
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title,
            resolution: WindowResolution::new(1600, 900),
            ..default()
        }),
        ..default()
    }))
    .add_plugins(SimPlugin {
        settings: SimSettings::new(scene),
        car,
    })
    .add_plugins(ReplayPlugin)
    .insert_resource(options);
    if let Some(p) = playback {
        app.insert_resource(p);
    }
    app.add_plugins(GuiPlugin);
    app.run()
}
