//! A cheaper shader for egui: bevy_egui's sRGB conversions per pixel moved to each vertex (see
//! `egui_lean.wgsl` for the maths and what it changes), so a software rasterizer spends less on
//! every pixel the panels, the HUD and the 3-D view's image cover.

use bevy::prelude::*;

/// The WGSL source, with bevy_egui's entry points and bindings.
const SOURCE: &str = include_str!("egui_lean.wgsl");

/// Replaces bevy_egui's shader asset with the lean one (same handle, so its pipeline uses it).
pub fn plugin(app: &mut App) {
    app.add_systems(Startup, replace_shader);
}

fn replace_shader(mut shaders: ResMut<Assets<Shader>>) {
    let _ = shaders.insert(
        bevy_egui::render::EGUI_SHADER_HANDLE.id(),
        Shader::from_wgsl(SOURCE, "tvdsim/gui/egui_lean.wgsl"),
    );
}
