//! Spawning the test pad and the car's rapier body.

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

use super::body_shell::BodyShell;
use super::car::Car;

/// The pad: an infinite plane (rapier half-space), so even the paper's 1.6 km brake-only circles
/// never leave it. Tire forces come from the Magic Formula, so the pad's own friction only acts on
/// the body collider (a car on its roof slides on it).
#[derive(Component)]
pub struct TestPad;

/// Spawns the test pad (a fixed ground half-space through the origin, normal +y) and returns it.
pub fn spawn_pad(commands: &mut Commands) -> Entity {
    commands
        .spawn((
            TestPad,
            RigidBody::Fixed,
            Collider::halfspace(Vec3::Y).expect("unit normal"),
            Friction::coefficient(0.6),
            CollisionGroups::new(PAD_GROUP, Group::ALL),
            Transform::IDENTITY,
        ))
        .id()
}

/// The pad's rapier collision group: every car's body collides with it.
pub const PAD_GROUP: Group = Group::GROUP_1;
/// The cars' collision group: a car's body collides with the pad only (its filter), so cars on
/// the same pad pass through each other.
pub const CAR_GROUP: Group = Group::GROUP_2;

/// Half extents of the body shell box (m, Bevy body axes: half length, half height, half width).
pub const BODY_HALF_EXTENTS: Vec3 = Vec3::new(2.25, 0.55, 0.85);
/// Offset of the body shell's centre from the CG (m, Bevy body axes: x forward, y up, z right).
pub const BODY_CENTRE_FROM_CG: Vec3 = Vec3::new(-0.15, 0.2, 0.0);

/// Spawns the car at rest at the origin, its CG at the design height, facing +x.
pub fn spawn_car(commands: &mut Commands, car: Car) -> Entity {
    let p = &car.params;
    let mass = MassProperties {
        local_center_of_mass: Vec3::ZERO,
        mass: p.mass_kg as f32,
        // Bevy body axes: x roll, y yaw, z pitch.
        principal_inertia: Vec3::new(
            p.roll_inertia_kgm2 as f32,
            p.yaw_inertia_kgm2 as f32,
            p.pitch_inertia_kgm2 as f32,
        ),
        principal_inertia_local_frame: Quat::IDENTITY,
    };
    let start = Transform::from_xyz(0.0, p.cg_height_m as f32, 0.0);
    commands
        .spawn((
            car,
            RigidBody::Dynamic,
            start,
            Velocity::zero(),
            ExternalForce::default(),
            AdditionalMassProperties::MassProperties(mass),
            Sleeping::disabled(),
            Ccd::disabled(),
            Damping {
                linear_damping: 0.0,
                angular_damping: 0.0,
            },
        ))
        .with_children(|body| {
            body.spawn((
                BodyShell,
                Collider::cuboid(
                    BODY_HALF_EXTENTS.x,
                    BODY_HALF_EXTENTS.y,
                    BODY_HALF_EXTENTS.z,
                ),
                // No mass of its own (the body's is all in `AdditionalMassProperties`), and its
                // centre of mass put at the body's: rapier adds a collider's mass properties to
                // the body's unless they are exactly zero, centre of mass included, and the sum
                // of two goes through an eigen-decomposition of the inertia whose rounding tilts
                // the principal axes (a straight run drifted 8e-9 m sideways, left and right
                // turns differed in the sixth digit). At the body's centre they are zero, so
                // the body's mass properties are its own, exactly, with the shell on or off
                // (`body_shell`).
                ColliderMassProperties::MassProperties(MassProperties {
                    local_center_of_mass: -BODY_CENTRE_FROM_CG,
                    mass: 0.0,
                    principal_inertia: Vec3::ZERO,
                    principal_inertia_local_frame: Quat::IDENTITY,
                }),
                // Cars meet only the pad, never each other: many scenes can run as many cars on
                // one pad (a batch), each as if alone.
                CollisionGroups::new(CAR_GROUP, PAD_GROUP),
                Friction::coefficient(0.6),
                Restitution::coefficient(0.1),
                Transform::from_translation(BODY_CENTRE_FROM_CG),
            ));
        })
        .id()
}
