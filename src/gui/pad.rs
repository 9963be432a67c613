//! The test pad: asphalt with a 10 m grid and 50 m distance lines, skid-pad circles of known radii,
//! cones, a sky color and a sun with shadows.

use bevy::prelude::*;

use super::WindowSet;
use super::flat_material::FlatMaterial;
use super::history::WindowHistory;
use crate::vehicle::Car;
use crate::window_options::Quality;

/// Skid-pad circles, centred 60 m to the left of the start line (m).
pub const SKIDPAD_CENTRE: Vec3 = Vec3::new(0.0, 0.0, -60.0);
/// Radii of the skid-pad circles (m).
pub const SKIDPAD_RADII_M: [f32; 3] = [20.0, 37.8, 56.4];
/// The pad mesh is this big; the physics pad (a half-space) never ends.
const PAD_SIZE_M: f32 = 8000.0;
const GRID_M: f32 = 10.0;
/// The grid's lines fade out with distance from the car between these two distances (m): far
/// lines, a pixel wide and at a grazing angle, broke into aliased dashes (worst at Low's half
/// render scale), and nothing beyond the fade is drawn.
const GRID_FADE_START_M: f32 = 30.0;
const GRID_REACH_M: f32 = 150.0;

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

/// The pad's two materials: lit (PBR) and flat, swapped when the quality changes.
#[derive(Resource)]
struct PadMaterials {
    lit: Handle<StandardMaterial>,
    flat: Handle<FlatMaterial>,
}

fn spawn_pad(
    quality: Res<Quality>,
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    mut flats: ResMut<Assets<FlatMaterial>>,
) {
    let pad = PadMaterials {
        lit: materials.add(lit_pad_material()),
        flat: flats.add(FlatMaterial {
            color: UNLIT_PAD.into(),
        }),
    };
    let mut e = commands.spawn((
        PadMesh,
        Mesh3d(meshes.add(Plane3d::default().mesh().size(PAD_SIZE_M, PAD_SIZE_M))),
        Transform::from_xyz(0.0, -0.002, 0.0),
    ));
    if quality.knobs().lit_pad {
        e.insert(MeshMaterial3d(pad.lit.clone()));
    } else {
        e.insert(MeshMaterial3d(pad.flat.clone()));
    }
    commands.insert_resource(pad);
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
    mut commands: Commands,
    mut lights: Query<&mut DirectionalLight>,
    pads: Query<Entity, With<PadMesh>>,
    materials: Option<Res<PadMaterials>>,
) {
    if !quality.is_changed() {
        return;
    }
    let knobs = quality.knobs();
    for mut l in &mut lights {
        l.shadow_maps_enabled = knobs.shadows;
    }
    let Some(materials) = materials else { return };
    for e in &pads {
        let mut e = commands.entity(e);
        if knobs.lit_pad {
            e.remove::<MeshMaterial3d<FlatMaterial>>()
                .insert(MeshMaterial3d(materials.lit.clone()));
        } else {
            e.remove::<MeshMaterial3d<StandardMaterial>>()
                .insert(MeshMaterial3d(materials.flat.clone()));
        }
    }
}

/// A grid line's opacity at `distance_m` from the car: its own (`base`) up to
/// [`GRID_FADE_START_M`], falling linearly to nothing at [`GRID_REACH_M`].
fn grid_alpha(base: f32, distance_m: f32) -> f32 {
    let fade = 1.0 - (distance_m - GRID_FADE_START_M) / (GRID_REACH_M - GRID_FADE_START_M);
    base * fade.clamp(0.0, 1.0)
}

/// The asphalt lit by the sun and the sky (PBR), at Medium and High.
fn lit_pad_material() -> StandardMaterial {
    StandardMaterial {
        base_color: Color::srgb(0.22, 0.22, 0.24),
        perceptual_roughness: 0.95,
        ..default()
    }
}

/// The asphalt at Low, drawn flat in the color the lit pad shows at High quality (measured from a
/// screenshot: about (119, 119, 125) of 255), so the pad looks the same at every quality.
const UNLIT_PAD: Color = Color::srgb_u8(119, 119, 125);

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
    let strong = |v: f32| (v / 50.0).round() * 50.0 == v;
    // opacity at a point: the line's own, faded with the point's distance from the car
    let faded = |base: f32, p: Vec3| {
        let d = Vec2::new(p.x - centre.x, p.z - centre.z).length();
        Color::srgba(1.0, 1.0, 1.0, grid_alpha(base, d))
    };
    for k in -steps..=steps {
        let off = k as f32 * GRID_M;
        for (fixed, along_x) in [(cx + off, false), (cz + off, true)] {
            let base = if strong(fixed) { 0.55 } else { 0.15 };
            let point = |t: f32| {
                if along_x {
                    Vec3::new(cx + t, 0.01, fixed)
                } else {
                    Vec3::new(fixed, 0.01, cz + t)
                }
            };
            // one segment per grid step, so the fade is piecewise linear along the line
            for j in -steps..steps {
                let (a, b) = (point(j as f32 * GRID_M), point((j + 1) as f32 * GRID_M));
                let (ca, cb) = (faded(base, a), faded(base, b));
                if ca.alpha() > 0.0 || cb.alpha() > 0.0 {
                    gizmos.line_gradient(a, b, ca, cb);
                }
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_lines_fade_out_with_distance_from_the_car() {
        let base = 0.55;
        assert_eq!(grid_alpha(base, 0.0), base);
        assert_eq!(grid_alpha(base, GRID_FADE_START_M), base);
        let mid = 0.5 * (GRID_FADE_START_M + GRID_REACH_M);
        assert!((grid_alpha(base, mid) - 0.5 * base).abs() < 1e-6);
        assert_eq!(grid_alpha(base, GRID_REACH_M), 0.0);
        assert_eq!(grid_alpha(base, 1.0e4), 0.0);
        let mut last = base;
        for k in 0..=200 {
            let a = grid_alpha(base, k as f32);
            assert!(a <= last, "not fading at {k} m");
            last = a;
        }
    }

    fn pad_app(quality: Quality) -> App {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default()))
            .init_asset::<Mesh>()
            .init_asset::<StandardMaterial>()
            .init_asset::<FlatMaterial>()
            .insert_resource(quality)
            .add_systems(Startup, spawn_pad)
            .add_systems(Update, shadows_follow_quality);
        app.update();
        app
    }

    /// (flat, lit) materials on the pad.
    fn pad_materials(app: &mut App) -> (Option<LinearRgba>, bool) {
        let world = app.world_mut();
        let mut q = world.query_filtered::<(
            Option<&MeshMaterial3d<FlatMaterial>>,
            Option<&MeshMaterial3d<StandardMaterial>>,
        ), With<PadMesh>>();
        let (flat, lit) = q.single(world).unwrap();
        let flat = flat.map(|m| {
            world
                .resource::<Assets<FlatMaterial>>()
                .get(&m.0)
                .unwrap()
                .color
        });
        (flat, lit.is_some())
    }

    #[test]
    fn the_pad_is_one_flat_color_at_low_lit_above_and_follows_a_live_switch() {
        let mut app = pad_app(Quality::Low);
        assert_eq!(pad_materials(&mut app), (Some(UNLIT_PAD.into()), false));
        for (q, flat) in [
            (Quality::Medium, false),
            (Quality::Low, true),
            (Quality::High, false),
        ] {
            *app.world_mut().resource_mut::<Quality>() = q;
            app.update();
            let (f, lit) = pad_materials(&mut app);
            assert_eq!((f.is_some(), lit), (flat, !flat), "{q:?}");
        }
        assert_eq!(pad_materials(&mut pad_app(Quality::High)), (None, true));
    }
}
