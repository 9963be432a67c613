//! The car as drawn: a saloon body (a procedural low-poly mesh from the car's dimensions, see
//! `body`), four wheels with rims and a spin mark that steer, spin and follow the suspension, an
//! indicator per actuator (grey open, orange slipping, red stuck), and tire-force arrows (toggle
//! with F).

use bevy::prelude::*;

mod body;

use super::{WindowSet, palette};
use crate::driveline::SlipState;
use crate::vehicle::{Car, iso_to_bevy};

#[derive(Component)]
struct WheelVisual(usize);

/// The drawn body: its pose is interpolated between the last two physics ticks, so motion is
/// fluid at any frame rate; wheels and the chase camera follow it.
#[derive(Component)]
pub struct CarVisualRoot;

/// The body pose after the previous and the latest physics tick.
#[derive(Resource, Default)]
struct TickPoses {
    previous: Option<Transform>,
    latest: Option<Transform>,
}

#[derive(Component)]
struct ActuatorLamp(usize);

/// Whether tire-force arrows are drawn.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShowForces(pub bool);

/// The car's meshes, their per-frame pose, the actuator lamps and the force arrows.
pub fn plugin(app: &mut App) {
    app.insert_resource(ShowForces(true))
        .init_resource::<TickPoses>()
        .add_systems(FixedPostUpdate, remember_pose)
        .add_systems(
            Update,
            (dress_car, interpolate_body, place_wheels)
                .chain()
                .in_set(WindowSet::Pose),
        )
        .add_systems(Update, (color_lamps, draw_forces).in_set(WindowSet::Views));
}

/// Everything drawn for one car.
type CarVisuals = Or<(With<WheelVisual>, With<CarVisualRoot>)>;

/// Adds meshes to a newly spawned chassis.
fn dress_car(
    mut commands: Commands,
    cars: Query<&Car, Added<Car>>,
    old_visuals: Query<Entity, CarVisuals>,
    mut poses: ResMut<TickPoses>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    for car in &cars {
        // a restart spawns a new car: the old car's visuals go with it
        for w in &old_visuals {
            commands.entity(w).despawn();
        }
        *poses = TickPoses::default();
        let dims = body::BodyDims::of(&car.params);
        let body = meshes.add(body::body_mesh(&dims));
        // white: the body's colors are its vertices' (paint, glass, underside)
        let paint = materials.add(StandardMaterial {
            base_color: Color::WHITE,
            perceptual_roughness: 0.5,
            ..default()
        });
        commands
            .spawn((CarVisualRoot, Transform::default(), Visibility::default()))
            .with_children(|c| {
                c.spawn((Mesh3d(body), MeshMaterial3d(paint)));
                let lamp = meshes.add(Cuboid::from_length(0.22));
                // on the boot deck, where the chase camera looks: actuator 1 (B1/C1, W1's
                // side, the left) on the left
                for a in 0..car.driveline.actuators.len() {
                    c.spawn((
                        ActuatorLamp(a),
                        Mesh3d(lamp.clone()),
                        MeshMaterial3d(materials.add(palette::slip_state(SlipState::Open).bevy())),
                        Transform::from_translation(
                            dims.lamp_anchor() + Vec3::new(0.0, 0.11, (a as f32 - 0.5) * 0.45),
                        ),
                    ));
                }
            });
        let wheel = WheelParts::new(
            car.params.wheel_radius_m as f32,
            car.tire
                .coefficients
                .width_m
                .unwrap_or(DEFAULT_TIRE_WIDTH_M) as f32,
            &mut meshes,
            &mut materials,
        );
        for k in 0..4 {
            // corners fl, fr, rl, rr: the right wheels' outer face is toward +z (the wheel's
            // local +y before the axle turn), the left wheels' toward -z
            let outward = if k % 2 == 1 { 1.0 } else { -1.0 };
            commands
                .spawn((WheelVisual(k), Transform::default(), Visibility::default()))
                .with_children(|w| wheel.spawn(w, outward));
        }
    }
}

/// Tire width drawn when the tire file gives none (m): a 205-section passenger tire, the size of
/// the built-in MF 5.2 set (Pacejka's 205/60R15).
pub(super) const DEFAULT_TIRE_WIDTH_M: f64 = 0.205;

/// The meshes and materials of one wheel, shared by all four: a dark tire, a light rim disc on
/// its outer face with a hub, and one contrasting spoke that turns with the wheel's spin angle
/// (so spin shows at any speed the eye can follow, and a locked or spinning wheel stands out).
struct WheelParts {
    tire: Handle<Mesh>,
    rim: Handle<Mesh>,
    hub: Handle<Mesh>,
    spoke: Handle<Mesh>,
    rubber: Handle<StandardMaterial>,
    steel: Handle<StandardMaterial>,
    mark: Handle<StandardMaterial>,
    half_width: f32,
    radius: f32,
}

impl WheelParts {
    fn new(
        radius: f32,
        width: f32,
        meshes: &mut Assets<Mesh>,
        materials: &mut Assets<StandardMaterial>,
    ) -> Self {
        // 16 sides: round enough at the size the chase camera draws a wheel, a quarter of the
        // default's vertices
        let tire = meshes.add(Cylinder::new(radius, width).mesh().resolution(16));
        let rim = meshes.add(Cylinder::new(radius * 0.68, 0.01).mesh().resolution(16));
        let hub = meshes.add(Cylinder::new(radius * 0.18, 0.03).mesh().resolution(8));
        let spoke = meshes.add(Cuboid::new(radius * 0.12, 0.02, radius * 0.62));
        let matte = |color: Color| StandardMaterial {
            base_color: color,
            perceptual_roughness: 0.8,
            ..default()
        };
        Self {
            tire,
            rim,
            hub,
            spoke,
            rubber: materials.add(matte(Color::srgb(0.09, 0.09, 0.09))),
            steel: materials.add(matte(Color::srgb(0.72, 0.74, 0.78))),
            mark: materials.add(matte(Color::srgb(1.0, 0.78, 0.05))),
            half_width: width / 2.0,
            radius,
        }
    }

    /// The wheel's parts under its pose entity (local y is the axle, `outward` its outer side).
    fn spawn(&self, w: &mut ChildSpawnerCommands, outward: f32) {
        let face =
            |depth: f32| Transform::from_translation(Vec3::Y * outward * (self.half_width + depth));
        w.spawn((
            Mesh3d(self.tire.clone()),
            MeshMaterial3d(self.rubber.clone()),
        ));
        w.spawn((
            Mesh3d(self.rim.clone()),
            MeshMaterial3d(self.steel.clone()),
            face(0.005),
        ));
        w.spawn((
            Mesh3d(self.hub.clone()),
            MeshMaterial3d(self.rubber.clone()),
            face(0.015),
        ));
        // the spin mark: from the hub out to the rim's edge, in the wheel's x-z plane
        w.spawn((
            Mesh3d(self.spoke.clone()),
            MeshMaterial3d(self.mark.clone()),
            Transform::from_translation(
                Vec3::Y * outward * (self.half_width + 0.012) + Vec3::Z * self.radius * 0.36,
            ),
        ));
    }
}

fn remember_pose(cars: Query<&Transform, With<Car>>, mut poses: ResMut<TickPoses>) {
    if let Ok(tf) = cars.single() {
        poses.previous = poses.latest.or(Some(*tf));
        poses.latest = Some(*tf);
    }
}

fn interpolate_body(
    time: Res<Time<Fixed>>,
    poses: Res<TickPoses>,
    mut roots: Query<&mut Transform, With<CarVisualRoot>>,
) {
    let (Some(a), Some(b)) = (poses.previous, poses.latest) else {
        return;
    };
    let alpha = time.overstep_fraction();
    for mut tf in &mut roots {
        tf.translation = a.translation.lerp(b.translation, alpha);
        tf.rotation = a.rotation.slerp(b.rotation, alpha);
    }
}

/// Wheel pose from the car state: hardpoint, spring length, steer and spin, on the drawn body.
fn place_wheels(
    cars: Query<&Car>,
    roots: Query<&Transform, (With<CarVisualRoot>, Without<WheelVisual>)>,
    mut wheels: Query<(&WheelVisual, &mut Transform)>,
) {
    let (Ok(car), Ok(body)) = (cars.single(), roots.single()) else {
        return;
    };
    for (w, mut tf) in &mut wheels {
        let corner = &car.corners[w.0];
        let wheel = &car.wheels[w.0];
        let length = wheel.spring_length_m;
        let hp = body.transform_point(iso_to_bevy(corner.hardpoint_m).as_vec3());
        let centre = hp - body.rotation * Vec3::Y * length as f32;
        // cylinder axis (Y) along the axle (body Z), then steer about body Y, then spin
        let steer = Quat::from_rotation_y(wheel.steer_rad as f32);
        let spin = Quat::from_rotation_z(-wheel.spin_angle_rad as f32);
        let axle = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        *tf =
            Transform::from_translation(centre).with_rotation(body.rotation * steer * spin * axle);
    }
}

fn color_lamps(
    cars: Query<&Car>,
    lamps: Query<(&ActuatorLamp, &MeshMaterial3d<StandardMaterial>)>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Ok(car) = cars.single() else {
        return;
    };
    for (lamp, mat) in &lamps {
        let state = car
            .driveline
            .actuator(lamp.0)
            .map_or(SlipState::Open, |f| f.state);
        if let Some(mut m) = materials.get_mut(&mat.0) {
            let color = palette::slip_state(state).bevy();
            m.base_color = color;
            m.emissive = color.to_linear() * 0.6;
        }
    }
}

fn draw_forces(mut gizmos: Gizmos, show: Res<ShowForces>, cars: Query<(&Car, &Transform)>) {
    if !show.0 {
        return;
    }
    let Ok((car, body)) = cars.single() else {
        return;
    };
    const N_PER_M: f32 = 2500.0;
    for w in &car.wheels {
        let Some(c) = w.contact else { continue };
        let p = c.point.as_vec3() + Vec3::Y * 0.05;
        let heading = body.rotation * Quat::from_rotation_y(w.steer_rad as f32) * Vec3::X;
        let left = Vec3::Y.cross(heading);
        let f = heading * w.forces.fx_n as f32 + left * w.forces.fy_n as f32;
        gizmos.arrow(p, p + f / N_PER_M, Color::srgb(0.2, 1.0, 0.3));
        gizmos.arrow(
            p,
            p + Vec3::Y * w.normal_load_n as f32 / N_PER_M,
            Color::srgb(0.3, 0.5, 1.0),
        );
    }
}
