//! TEMPORARY A/B switches for the frame-cost measurement (issue 14): `TVD_AB=flag,flag`.
//! Removed before the branch is merged.

use bevy::camera::visibility::NoFrustumCulling;
use bevy::light::cluster::ClusterConfig;
use bevy::prelude::*;
use bevy::render::view::NoIndirectDrawing;

/// Whether `TVD_AB` holds this flag.
pub fn on(flag: &str) -> bool {
    std::env::var("TVD_AB")
        .map(|v| v.split(',').any(|f| f == flag))
        .unwrap_or(false)
}

/// `TVD_AB_SCALE`: a render scale overriding the quality's.
pub fn scale() -> Option<f32> {
    std::env::var("TVD_AB_SCALE").ok()?.parse().ok()
}

/// The switches that act on spawned entities.
pub fn plugin(app: &mut App) {
    app.add_systems(PostStartup, apply)
        .add_systems(Last, hide_meshes);
}

fn apply(
    mut commands: Commands,
    mut cams3: Query<(Entity, &mut Camera), With<Camera3d>>,
    mut cams2: Query<&mut Camera, (With<Camera2d>, Without<Camera3d>)>,
) {
    for (e, mut c) in &mut cams3 {
        if on("noview") {
            c.is_active = false;
        }
        if on("single") {
            commands.entity(e).insert(ClusterConfig::Single);
        }
        if on("noindirect") {
            commands.entity(e).insert(NoIndirectDrawing);
        }
    }
    for mut c in &mut cams2 {
        if on("noclear") {
            c.clear_color = ClearColorConfig::None;
        }
    }
}

#[allow(clippy::type_complexity)]
fn hide_meshes(
    mut meshes: Query<(
        &mut Visibility,
        &GlobalTransform,
        Has<NoFrustumCulling>,
        &MeshMaterial3d<StandardMaterial>,
    )>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut done: Local<bool>,
) {
    for (mut v, t, marks, _) in &mut meshes {
        let y = t.translation().y;
        let hide = on("nomeshes")
            || (on("nopadmesh") && (y + 0.002).abs() < 1e-4)
            || (on("nocones") && (y - 0.225).abs() < 1e-4)
            || (on("nomarks") && marks);
        if hide && *v != Visibility::Hidden {
            *v = Visibility::Hidden;
        }
    }
    if on("unlitall") && !*done {
        *done = true;
        for (_, m) in materials.iter_mut() {
            m.unlit = true;
        }
    }
}
