//! The body shell's collider, handed to rapier only while it can touch the pad.
//!
//! The shell (the cuboid [`super::spawn_car`] gives the body) carries the car only when the body
//! itself comes down on the pad: a car on its roof or its side. In driving its lowest corner
//! stays well clear (0.20 m at the design height), yet rapier works it every tick: the broad
//! phase updates its leaf, finds it overlapping every other car of a batch (all start at the
//! origin) and rejects each pair after a map lookup, and the narrow phase computes the shell-pad
//! manifold, empty. At 16 cars a batch that was 3.5 k instructions per car-tick (callgrind), a
//! tenth of a tick, and the broad phase's share grows with the number of cars.
//!
//! So [`gate_body_shells`] disables the collider (`ColliderDisabled`) while every corner of the
//! box is higher above the pad than rapier's contact prediction distance plus
//! [`SHELL_GATE_MARGIN_M`], counted after two ticks of its fastest possible approach, and
//! enables it again before it comes closer. That leaves the physics as it was, bit for bit:
//! - rapier makes a contact only between shapes closer than its prediction distance (2 cm at
//!   its defaults, `IntegrationParameters::prediction_distance`), so a shell further up adds no
//!   contact point and no constraint, enabled or not;
//! - the shell has no mass of its own (density 0), so the body's mass properties rapier
//!   recomputes when a collider is enabled or disabled are the body's own either way;
//! - the decision reads the pose rapier wrote back at the end of the last tick, which is the
//!   pose this tick's collision detection starts from, and it errs on the side of enabling.
//!
//! The test `the_gated_body_shell_gives_the_always_on_shells_run_bit_for_bit` drops a car on its
//! roof and compares every tick with a run that keeps the shell on ([`KeepBodyShellsOn`]).
//! The gate knows the pad only: when any other collider is in the world (none is today; a scene
//! that adds obstacles would), it keeps every shell on.

use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

use super::car::Car;
use super::spawn::{BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, TestPad};

/// Marks the body shell's collider entity (a child of the car's body).
#[derive(Component)]
pub struct BodyShell;

/// Present, [`gate_body_shells`] keeps every shell's collider on: the reference its runs are
/// compared with, and a way to rule the gate out when a result looks wrong.
#[derive(Resource)]
pub struct KeepBodyShellsOn;

/// How much further than rapier's prediction distance a shell corner must be from the pad for
/// the shell to be off (m): 3 cm, a margin for the f32 pose's rounding (micrometres) many times
/// over and small beside the 0.20 m a car at its design height has, so that pitch and roll in
/// driving (a 3-degree pitch lowers a box corner by 12 cm) leave the shell off.
pub const SHELL_GATE_MARGIN_M: f32 = 0.03;

/// Ticks of approach the gate looks ahead: the decision holds for this tick and, with the margin,
/// for the next.
const LOOKAHEAD_TICKS: f32 = 2.0;

/// The pad alone among the world's colliders, but for the cars' shells: what the gate's
/// clearance is measured against.
#[derive(SystemParam)]
pub struct PadOnly<'w, 's> {
    pads: Query<'w, 's, &'static GlobalTransform, (With<TestPad>, With<Collider>)>,
    /// Any collider that is neither the pad nor a shell.
    others: Query<'w, 's, (), OtherColliders>,
}

/// A collider that is neither the pad nor a body shell.
type OtherColliders = (With<Collider>, Without<TestPad>, Without<BodyShell>);

impl PadOnly<'_, '_> {
    /// The pad's plane (a point on it, its unit normal), when it is the only collider besides
    /// the shells.
    fn plane(&self) -> Option<(Vec3, Vec3)> {
        let pad = self.pads.single().ok().filter(|_| self.others.is_empty())?;
        let (_, rotation, translation) = pad.to_scale_rotation_translation();
        Some((translation, rotation * Vec3::Y))
    }
}

/// Enables or disables each car's body shell collider for this tick's physics step (the module's
/// doc says when and why). Runs before rapier's sync, whose command flush applies it.
pub fn gate_body_shells(
    time: Res<Time<Fixed>>,
    mut commands: Commands,
    keep_on: Option<Res<KeepBodyShellsOn>>,
    contexts: Query<&RapierContextSimulation>,
    pad: PadOnly,
    bodies: Query<(&Transform, &Velocity), With<Car>>,
    shells: Query<(Entity, &ChildOf, Has<ColliderDisabled>), With<BodyShell>>,
) {
    let dt_s = time.delta_secs();
    // The pad's plane and how near a shell may come; no pad, or other colliders: every shell on.
    let plane = match (keep_on, contexts.single(), pad.plane()) {
        (None, Ok(context), Some((point, normal))) if dt_s > 0.0 => {
            let reach_m =
                context.integration_parameters.prediction_distance() + SHELL_GATE_MARGIN_M;
            Some((point, normal, reach_m))
        }
        _ => None,
    };
    for (shell, parent, disabled) in &shells {
        let off = plane.is_some_and(|(point, normal, reach_m)| {
            bodies.get(parent.parent()).is_ok_and(|(tf, vel)| {
                lowest_corner_clearance_m(tf, vel, point, normal, dt_s * LOOKAHEAD_TICKS) > reach_m
            })
        });
        match (off, disabled) {
            (true, false) => {
                commands.entity(shell).insert(ColliderDisabled);
            }
            (false, true) => {
                commands.entity(shell).remove::<ColliderDisabled>();
            }
            _ => {}
        }
    }
}

/// The height (m) above the plane through `point` with unit `normal` of the shell's lowest
/// corner, less how far any corner could approach it in `ahead_s`: the box's support point
/// against the normal (its centre's height less the half extents projected on the normal), less
/// `ahead_s` times a bound of a corner's approach speed (the centre of mass's speed towards the
/// plane plus the angular speed times the farthest corner's distance from it).
fn lowest_corner_clearance_m(
    body: &Transform,
    vel: &Velocity,
    point: Vec3,
    normal: Vec3,
    ahead_s: f32,
) -> f32 {
    let rot = body.rotation;
    let centre = body.translation + rot * BODY_CENTRE_FROM_CG;
    let half_depth = (0..3)
        .map(|axis| (normal.dot(rot * Vec3::AXES[axis]) * BODY_HALF_EXTENTS[axis]).abs())
        .sum::<f32>();
    let lowest = normal.dot(centre - point) - half_depth;
    let farthest_corner_m = BODY_CENTRE_FROM_CG.length() + BODY_HALF_EXTENTS.length();
    let approach_mps =
        (-normal.dot(vel.linear)).max(0.0) + vel.angular.length() * farthest_corner_m;
    lowest - ahead_s * approach_mps
}

#[cfg(test)]
mod tests {
    use std::f32::consts::PI;

    use super::*;

    fn clearance(tf: Transform, vel: Velocity, ahead_s: f32) -> f32 {
        lowest_corner_clearance_m(&tf, &vel, Vec3::ZERO, Vec3::Y, ahead_s)
    }

    #[test]
    fn the_clearance_is_the_lowest_box_corners_height_less_its_approach() {
        // Upright at the design height: the box's bottom is 0.55 + 0.2 - 0.55 = 0.20 m up.
        let upright = Transform::from_xyz(3.0, 0.55, -1.0);
        let c = clearance(upright, Velocity::zero(), 0.01);
        assert!((c - 0.20).abs() < 1e-6, "{c}");
        // On its roof: the shell's centre is 0.2 m below the CG, its roof 0.55 m below that.
        let roof = Transform::from_xyz(0.0, 1.0, 0.0).with_rotation(Quat::from_rotation_x(PI));
        let c = clearance(roof, Velocity::zero(), 0.01);
        assert!((c - 0.25).abs() < 1e-6, "{c}");
        // Pitched nose down by 3 degrees: the front bottom corners, 2.1 m ahead of the CG and
        // 0.35 m below it, come down by 2.1 sin 3 and up by 0.35 (1 - cos 3) m.
        let a = 3f32.to_radians();
        let pitched = upright.with_rotation(Quat::from_rotation_z(-a));
        let expected = 0.20 - 2.1 * a.sin() + 0.35 * (1.0 - a.cos());
        let c = clearance(pitched, Velocity::zero(), 0.01);
        assert!((c - expected).abs() < 1e-5, "{c} against {expected}");
        // A body falling at 4 m/s, looked at 10 ms ahead, is 4 cm closer; rising, no closer.
        let falling = Velocity::linear(Vec3::new(5.0, -4.0, 0.0));
        let c = clearance(upright, falling, 0.01);
        assert!((c - 0.16).abs() < 1e-6, "{c}");
        let rising = Velocity::linear(Vec3::new(0.0, 4.0, 0.0));
        assert!((clearance(upright, rising, 0.01) - 0.20).abs() < 1e-6);
        // Spinning at 1 rad/s: its farthest corner's distance times 10 ms closer.
        let spin = Velocity::angular(Vec3::new(0.0, 1.0, 0.0));
        let r = BODY_CENTRE_FROM_CG.length() + BODY_HALF_EXTENTS.length();
        let c = clearance(upright, spin, 0.01);
        assert!((c - (0.20 - 0.01 * r)).abs() < 1e-6, "{c}");
    }
}
