//! The test pad: asphalt with a 10 m grid and 50 m distance lines, skid-pad circles of known radii,
//! cones, a sky colour and a sun with shadows.

use bevy::prelude::*;

use super::WindowSet;
use super::history::WindowHistory;
use super::quality::Quality;
use crate::vehicle::Car;

/// Skid-pad circles, centred 60 m to the left of the start line (m).
pub const SKIDPAD_CENTRE: Vec3 = Vec3::new(0.0, 0.0, -60.0);
/// Radii of the skid-pad circles (m).
pub const SKIDPAD_RADII_M: [f32; 3] = [20.0, 37.8, 56.4];
/// The pad mesh is this big; the physics pad (a half-space) never ends.
const PAD_SIZE_M: f32 = 8000.0;
const GRID_M: f32 = 10.0;
const GRID_REACH_M: f32 = 200.0;

/// The pad, its markings, the sky and the sun.
pub fn plugin(app: &mut App) {
    app.insert_resource(ClearColor(Color::srgb(0.53, 0.72, 0.92)))
        .insert_resource(GlobalAmbientLight {
            color: Color::WHITE,
            brightness: 400.0,
            ..default()
        })
        .add_systems(Startup, spawn_pad)
        .add_systems(
            Update,
            (shadows_follow_quality, draw_markings).in_set(WindowSet::Views),
        );
}

fn spawn_pad(
    quality: Res<Quality>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn((
        PadMesh,
        Mesh3d(meshes.add(Plane3d::default().mesh().size(PAD_SIZE_M, PAD_SIZE_M))),
        MeshMaterial3d(materials.add(pad_material(quality.knobs().lit_pad))),
        Transform::from_xyz(0.0, -0.002, 0.0),
    ));
    commands.spawn((
        DirectionalLight {
            illuminance: 12_000.0,
            shadow_maps_enabled: quality.knobs().shadows,
            ..default()
        },
        Transform::from_xyz(30.0, 80.0, 40.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    let cone = meshes.add(Cone::new(0.15, 0.45));
    let orange = materials.add(Color::srgb(1.0, 0.45, 0.0));
    for k in 0..40 {
        for side in [-1.0, 1.0] {
            commands.spawn((
                Mesh3d(cone.clone()),
                MeshMaterial3d(orange.clone()),
                Transform::from_xyz(10.0 * k as f32, 0.225, side * 3.0),
            ));
        }
    }
}

/// The sun casts shadows and the pad is lit only at the qualities that draw them (their cost on
/// llvmpipe is in the README's frame-time breakdown: the lit pad is most of a frame).
fn shadows_follow_quality(
    quality: Res<Quality>,
    mut lights: Query<&mut DirectionalLight>,
    pads: Query<&MeshMaterial3d<StandardMaterial>, With<PadMesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    if !quality.is_changed() {
        return;
    }
    let knobs = quality.knobs();
    for mut l in &mut lights {
        l.shadow_maps_enabled = knobs.shadows;
    }
    for m in &pads {
        if let Some(mut m) = materials.get_mut(&m.0) {
            *m = pad_material(knobs.lit_pad);
        }
    }
}

/// The asphalt: lit by the sun and the sky (PBR), or unlit in the colour the lit pad shows at
/// High quality (measured from a screenshot: about (119, 119, 125) of 255), so the pad looks the
/// same at every quality.
fn pad_material(lit: bool) -> StandardMaterial {
    if lit {
        StandardMaterial {
            base_color: Color::srgb(0.22, 0.22, 0.24),
            perceptual_roughness: 0.95,
            ..default()
        }
    } else {
        StandardMaterial {
            base_color: Color::srgb_u8(119, 119, 125),
            unlit: true,
            ..default()
        }
    }
}

/// The pad's plane, whose shading follows the quality.
#[derive(Component)]
struct PadMesh;

/// Grid and distance lines around the car (drawn each frame, so the pad has no visible end) and
/// the skid-pad circles.
fn draw_markings(
    mut gizmos: Gizmos,
    cars: Query<&Transform, With<Car>>,
    history: Res<WindowHistory>,
) {
    let centre = cars.single().map_or(Vec3::ZERO, |t| t.translation);
    let snap = |v: f32| (v / GRID_M).round() * GRID_M;
    let (cx, cz) = (snap(centre.x), snap(centre.z));
    let steps = (GRID_REACH_M / GRID_M) as i32;
    for k in -steps..=steps {
        let off = k as f32 * GRID_M;
        let strong = |v: f32| (v / 50.0).round() * 50.0 == v;
        let colour = |v: f32| {
            if strong(v) {
                Color::srgba(1.0, 1.0, 1.0, 0.55)
            } else {
                Color::srgba(1.0, 1.0, 1.0, 0.15)
            }
        };
        let x = cx + off;
        gizmos.line(
            Vec3::new(x, 0.01, cz - GRID_REACH_M),
            Vec3::new(x, 0.01, cz + GRID_REACH_M),
            colour(x),
        );
        let z = cz + off;
        gizmos.line(
            Vec3::new(cx - GRID_REACH_M, 0.01, z),
            Vec3::new(cx + GRID_REACH_M, 0.01, z),
            colour(z),
        );
    }
    for r in SKIDPAD_RADII_M {
        gizmos
            .circle(
                Isometry3d::new(
                    SKIDPAD_CENTRE + Vec3::Y * 0.02,
                    Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                ),
                r,
                Color::srgb(1.0, 0.85, 0.1),
            )
            .resolution(128);
    }
    // the trail of the trajectory, on the pad (telemetry is in ISO axes: y left = Bevy -z)
    let trail = history
        .samples()
        .iter()
        .rev()
        .step_by(5)
        .take(4000)
        .map(|s| Vec3::new(s.x_m as f32, 0.03, -s.y_m as f32));
    gizmos.linestrip(trail, Color::srgb(0.1, 0.9, 1.0));
}
