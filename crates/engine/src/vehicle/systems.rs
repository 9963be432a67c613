//! The physics-tick systems of the car, in the order the simulation plugin runs them:
//! suspension rays -> tires and driveline (implicitly coupled) -> forces onto the rapier body.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_rapier3d::parry::query::RayIntersection;
use bevy_rapier3d::prelude::*;

use super::aero::drag_force_n;
use super::axle::Axle;
use super::car::{Car, Contact, iso_to_bevy};
use super::command::{CarCommand, DriveCommand};
use super::controller::drive_torque_nm;
use super::geometry::GRAVITY_MPS2;
use super::ground_ray::{cast_at_fixed, fixed_leaves};
use super::surface::{CarSurface, PadSurface, SurfaceSpec};
use super::suspension::{CornerInput, compression_m, jacking_force_n, ray_length_m, solve_corner};
use super::yaw_control::ControlInput;
use crate::driveline::LinearLoad;
use crate::tire::{ContactForces, ContactInput, PreparedContact};

/// Speed below which rolling resistance fades out smoothly (m/s), so a parked wheel sees no
/// discontinuous torque.
const ROLLING_RESISTANCE_FADE_MPS: f64 = 0.1;

fn dvec(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// Velocity of a body point (world).
fn point_velocity(vel: &Velocity, com: DVec3, p: DVec3) -> DVec3 {
    dvec(vel.linear) + dvec(vel.angular).cross(p - com)
}

/// A ray hit this close to its start began inside the ground (rapier reports a solid shape's hit
/// at time 0 for a ray that starts inside it): the hardpoint is under the pad, so no wheel can
/// stand between it and the pad, and the body's own collider carries the car.
const RAY_STARTS_INSIDE_M: f32 = 1e-6;

/// The steepest angle between the suspension ray and the ground normal at which the wheel still
/// stands on its tread (a car tipped further is on its side; the body collider carries it).
const MAX_TILT_COS: f64 = 0.5;

/// Casts each corner's suspension ray down the body's vertical axis against the fixed colliders
/// (the pad, and any a scene adds; the nearest hit, as rapier's query pipeline with
/// `QueryFilter::only_fixed()` gives it, cast straight at those colliders: `ground_ray`) and
/// solves the corner's spring, anti-roll bar and tire in series (`vehicle::suspension`): contact
/// point and normal, strut length, tire load, loaded and rolling radii and the wheel's
/// inclination to the ground.
pub fn suspension_rays(
    time: Res<Time<Fixed>>,
    rapier: ReadRapierContext,
    mut cars: Query<(&mut Car, &Transform)>,
    // this tick's fixed leaves of rapier's query tree, kept so a tick allocates nothing
    mut fixed: Local<Vec<u32>>,
) {
    let dt = time.delta_secs_f64();
    let Ok(context) = rapier.single() else {
        return;
    };
    if dt <= 0.0 {
        return;
    }
    // One query-pipeline scope for every car's rays: a car is dynamic, so `only_fixed` already
    // leaves its own body out, as the filter's `exclude_rigid_body` did.
    context.with_query_pipeline(QueryFilter::only_fixed(), |qp| {
        let qp = &qp.query_pipeline;
        fixed_leaves(qp, &mut fixed);
        for (mut car, tf) in &mut cars {
            car_rays(&mut car, tf, dt, |hp, down, max_len| {
                cast_at_fixed(qp, &fixed, hp, down, max_len, true).map(|(_, hit)| hit)
            });
        }
    });
}

/// One car's [`suspension_rays`]: `cast` gives the fixed ground's hit of the ray from a hardpoint
/// down the body axis (world origin, unit direction, length in m).
fn car_rays(
    car: &mut Car,
    tf: &Transform,
    dt: f64,
    cast: impl Fn(Vec3, Vec3, f32) -> Option<RayIntersection>,
) {
    let p = &car.params;
    let rot = tf.rotation.as_dquat();
    let com = tf.translation.as_dvec3();
    let down = -(rot * DVec3::Y);
    let max_len = ray_length_m(&p.suspension, p.wheel_radius_m);
    let hardpoints = car.corners.map(|c| com + rot * iso_to_bevy(c.hardpoint_m));
    let hits = hardpoints.map(|hp| cast(hp.as_vec3(), down.as_vec3(), max_len as f32));
    let roll = body_roll_rad(rot, hits.iter().flatten().map(|h| dvec(h.normal)));
    let old_compression = car
        .wheels
        .each_ref()
        .map(|w| compression_m(&p.suspension, w.spring_length_m));
    for (k, ((wheel, hp), hit)) in car.wheels.iter_mut().zip(hardpoints).zip(hits).enumerate() {
        let corner = &car.corners[k];
        let which = Axle::of(corner.is_front);
        let axle = p.axle(which);
        let ground = hit
            .map(|h| (h, dvec(h.normal).normalize_or(DVec3::Y)))
            .filter(|(h, n)| {
                h.time_of_impact > RAY_STARTS_INSIDE_M && n.dot(-down) >= MAX_TILT_COS
            });
        let cos_tilt = ground.map_or(1.0, |(_, n)| n.dot(-down));
        let direct_load_n = axle.unsprung_mass_kg * GRAVITY_MPS2 * cos_tilt
            + jacking_force_n(
                wheel.forces.fy_n,
                corner.side,
                axle.roll_centre_height_m,
                p.track_of(which),
            );
        let state = solve_corner(
            &p.suspension_of(which),
            &CornerInput {
                ray_to_ground_m: ground.map(|(h, _)| f64::from(h.time_of_impact)),
                cos_tilt,
                old_length_m: wheel.spring_length_m,
                other_compression_m: old_compression[k ^ 1],
                anti_roll_bar_npm: axle.anti_roll_bar_npm,
                tire_stiffness_npm: p.tire_vertical_stiffness_of(which),
                unloaded_radius_m: p.wheel_radius_m,
                direct_load_n,
                dt_s: dt,
            },
        );
        wheel.spring_length_m = state.length_m;
        wheel.normal_load_n = state.tire_load_n;
        wheel.loaded_radius_m = p.wheel_radius_m - state.deflection_m;
        wheel.effective_radius_m = p.wheel_radius_m - state.deflection_m / 3.0;
        // In each tire's own frame (ISO inclination, positive with the top leaning to the
        // tire's right; a right-hand tire is mirrored) static negative camber leans both tops
        // inward, i.e. positive; a body rolled to the right (roll > 0) leans the left tire to
        // its right (positive) and the mirrored right tire to its left (negative).
        wheel.camber_rad =
            -axle.static_camber_deg.to_radians() + corner.side * axle.roll_camber * roll;
        wheel.contact = ground.filter(|_| state.tire_load_n > 0.0).map(|(_, n)| {
            // The contact patch lies under the wheel centre, a loaded radius down the normal.
            let centre = hp + down * state.length_m;
            Contact {
                point: centre - n * wheel.loaded_radius_m,
                normal: n,
                spring_length_m: state.length_m,
                compression_rate_mps: state.compression_rate_mps,
                wheel_axes: None,
            }
        });
    }
}

/// The body's roll angle to the ground (rad, ISO: positive when the right side is lower), from
/// its attitude and the ground normal under the wheels (straight up when no wheel touches).
fn body_roll_rad(rot: DQuat, normals: impl Iterator<Item = DVec3>) -> f64 {
    let (sum, count) = normals.fold((DVec3::ZERO, 0), |(s, c), n| (s + n, c + 1));
    let n = if count > 0 {
        (sum / f64::from(count)).normalize_or(DVec3::Y)
    } else {
        DVec3::Y
    };
    let forward = rot * DVec3::X;
    let left_on_ground = n.cross(forward).normalize_or(DVec3::NEG_Z);
    // Bevy's -z is ISO's +y (left).
    let up = rot * DVec3::Y;
    (-up.dot(left_on_ground)).clamp(-1.0, 1.0).asin()
}

/// Wheel heading and left axes in the ground plane at a contact.
fn wheel_axes(rot: DQuat, steer_rad: f64, normal: DVec3) -> (DVec3, DVec3) {
    axes_on_ground(rot * (DQuat::from_rotation_y(steer_rad) * DVec3::X), normal)
}

/// [`wheel_axes`] from the wheel's heading in the world (`heading`) and the ground normal.
fn axes_on_ground(heading: DVec3, normal: DVec3) -> (DVec3, DVec3) {
    let h = (heading - normal * normal.dot(heading)).normalize_or(DVec3::X);
    (h, normal.cross(h))
}

use bevy::math::DQuat;

/// `angle_rad % TAU` (Rust's `%` on floats is C's `fmod`: exact, with the sign of the angle),
/// without the call when the angle is already within a turn, where `fmod` returns the angle
/// itself: a wheel turns far less than a turn a tick, so the call runs once a turn, not every
/// tick (it was 0.2 k instructions per car-tick).
fn within_a_turn_rad(angle_rad: f64) -> f64 {
    if angle_rad.abs() < std::f64::consts::TAU {
        angle_rad
    } else {
        angle_rad % std::f64::consts::TAU
    }
}

/// +1 for the left corners (fl, rl), -1 for the right ones.
fn corner_side(k: usize) -> f64 {
    if k.is_multiple_of(2) { 1.0 } else { -1.0 }
}

/// Maps a tire evaluated in the mirrored (left-tire) frame back to this side.
fn mirror(mut f: ContactForces, side: f64) -> ContactForces {
    f.fy_n *= side;
    f.alpha_rad *= side;
    f
}

/// Speed controller, tire slip and the driveline network in one implicit step: each wheel's tire
/// torque enters the network linearised in its spin speed, then the tire state advances with the
/// new speed.
///
/// A car's own [`CarCommand`] and [`CarSurface`] (a batch of scenes in one app) take the place of
/// the app's [`DriveCommand`] and [`PadSurface`] resources (the single-car app); a car with
/// neither command is not driven this tick.
#[allow(clippy::type_complexity)]
pub fn tires_and_driveline(
    time: Res<Time<Fixed>>,
    app_command: Option<Res<DriveCommand>>,
    app_surface: Option<Res<PadSurface>>,
    mut cars: Query<(
        &mut Car,
        &Transform,
        &Velocity,
        Option<&CarCommand>,
        Option<&CarSurface>,
    )>,
    // the per-shaft loads, kept between ticks so a tick allocates nothing
    mut loads: Local<Vec<LinearLoad>>,
) {
    let dt = time.delta_secs_f64();
    if dt <= 0.0 {
        return;
    }
    for (mut car, tf, vel, own_command, own_surface) in &mut cars {
        let Some(command) = own_command.map(|c| &c.0).or(app_command.as_deref()) else {
            continue;
        };
        let surface = own_surface
            .map(|s| &s.0)
            .or(app_surface.as_deref().map(|s| &s.0));
        tires_and_driveline_step(&mut car, tf, vel, command, surface, dt, &mut loads);
    }
}

/// One car's [`tires_and_driveline`] for one tick of `dt_s` (> 0), outside Bevy's schedule: the
/// per-car arithmetic of the tick (the speed controller, the four tires, the yaw controller and
/// the driveline solve), for benchmarks and batch runners. `tf` and `vel` are the chassis' pose
/// and velocity, `loads` a buffer kept between ticks (its contents are overwritten).
pub fn tires_and_driveline_step(
    car: &mut Car,
    tf: &Transform,
    vel: &Velocity,
    command: &DriveCommand,
    surface: Option<&SurfaceSpec>,
    dt_s: f64,
    loads: &mut Vec<LinearLoad>,
) {
    let dt = dt_s;
    let p = &car.params;
    let rot = tf.rotation.as_dquat();
    let com = tf.translation.as_dvec3();
    let forward_speed = dvec(vel.linear).dot(rot * DVec3::X);
    car.drive_torque_nm = match (command.drive_torque_nm, command.throttle) {
        (Some(t), _) => t.clamp(-p.max_drive_torque_nm, p.max_drive_torque_nm),
        (None, Some(f)) => f.clamp(-1.0, 1.0) * p.max_drive_torque_nm,
        (None, None) => drive_torque_nm(p, command.target_speed_kmh / 3.6, forward_speed),
    };
    let (wheelbase_m, track_m) = (p.wheelbase_m, p.track_of(Axle::Front));
    let toe_deg = [p.front.toe_deg, p.rear.toe_deg];
    let (steer, headings) =
        car.steer_geometry
            .at_with_toe(command.steer_deg, wheelbase_m, track_m, toe_deg);

    let n_shafts = car.driveline.network.shaft_count();
    loads.clear();
    loads.resize(n_shafts, LinearLoad::default());
    loads[car.driveline.drive.0] = LinearLoad::constant(car.drive_torque_nm);
    // Each wheel's contact is prepared once (all that does not depend on its spin) and then
    // predicted at the old spin and committed at the new one.
    let mut prepared: [Option<ContactInput>; 4] = Default::default();
    let mut contacts: [PreparedContact; 4] = Default::default();
    for k in 0..4 {
        let omega = car.wheel_speed_radps(k);
        let wheel = &mut car.wheels[k];
        wheel.steer_rad = steer[k];
        let Some(c) = &mut wheel.contact else {
            continue;
        };
        let (h, l) = axes_on_ground(rot * headings[k], c.normal);
        c.wheel_axes = Some([h, l]);
        let c = *c;
        // The road under the contact patch (ISO world x, y); no surface resource is dry.
        if let Some(surface) = &surface {
            let [x, y, _] = super::car::bevy_to_iso(c.point);
            wheel.surface_mu_scale = surface.friction_scale_at(x, y);
        }
        let v = point_velocity(vel, com, c.point);
        // Right-hand tires are the mirror image of the left-hand ones (MF-Tyre's TYRESIDE):
        // the .tir describes a left tire, so conicity and ply-steer cancel across the axle.
        let input = ContactInput {
            fz_n: wheel.normal_load_n,
            vx_mps: v.dot(h),
            vy_mps: v.dot(l) * corner_side(k),
            omega_radps: omega,
            effective_radius_m: wheel.effective_radius_m,
            camber_rad: wheel.camber_rad,
            friction_scale: wheel.surface_mu_scale,
        };
        // Prepared straight into its slot, part by part: a prepared contact is a few hundred
        // bytes, and moving a returned one there was a memcpy per wheel and tick.
        // Each axle's own tire (`Car::tire_at`, borrowed field by field beside the wheel).
        let tire = if k < 2 { &car.tire } else { &car.rear_tire };
        tire.prepare_into(&wheel.tire_state, &input, dt, &mut contacts[k]);
        prepared[k] = Some(input);
        let contact = &contacts[k];
        // Only the longitudinal force and its slope enter the driveline (the mirror changes
        // neither).
        let (fx_n, dfx_domega) = contact.predict_longitudinal(omega);
        // The tire's forces act a loaded radius below the wheel centre.
        let r = wheel.loaded_radius_m;
        let rr = p.rolling_resistance * wheel.normal_load_n * r;
        let fade = (omega * r / ROLLING_RESISTANCE_FADE_MPS).tanh();
        let rr_slope = -rr * (1.0 - fade * fade) * r / ROLLING_RESISTANCE_FADE_MPS;
        loads[car.wheel_shafts[k].0] = LinearLoad {
            torque_nm: -fx_n * r - rr * fade,
            slope_nm_per_radps: -r * dfx_domega + rr_slope,
        };
    }
    let actuator_n = if command.yaw_control {
        let input = control_input(car, vel, forward_speed, command.steer_deg, dt);
        car.yaw_control.step(&input).unwrap_or(command.actuator_n)
    } else if let Some(moment_nm) = command.yaw_moment_nm {
        let input = control_input(car, vel, forward_speed, command.steer_deg, dt);
        car.yaw_control
            .allocate_request(&input, moment_nm)
            .unwrap_or(command.actuator_n)
    } else {
        car.yaw_control.idle();
        command.actuator_n
    };
    for (a, &force_n) in actuator_n
        .iter()
        .enumerate()
        .take(car.driveline.actuators.len())
    {
        car.driveline.set_actuator_force(a, force_n);
    }
    car.driveline.step(loads, dt);

    for (k, prepared) in prepared.iter().enumerate() {
        let omega = car.wheel_speed_radps(k);
        let wheel = &mut car.wheels[k];
        wheel.spin_angle_rad = within_a_turn_rad(wheel.spin_angle_rad + omega * dt);
        match prepared {
            Some(input) => {
                let f = contacts[k].commit(omega, &mut wheel.tire_state);
                wheel.forces = mirror(f, corner_side(k));
                wheel.vx_mps = input.vx_mps;
                wheel.vy_mps = input.vy_mps * corner_side(k);
            }
            None => {
                wheel.forces = Default::default();
                wheel.tire_state = Default::default();
            }
        }
    }
}

/// What the yaw controller measures this tick: forward speed, the command's mean steer, the
/// yaw rate about the world's vertical (as telemetry reports it), the mean friction scale of the
/// wheels in contact and the rear wheels' mean loaded radius (where their drive torque acts).
/// Relative speed below which an actuator counts as stuck for the controller's allocator (rad/s):
/// well under the friction law's own stick band, so a slipping element is never taken as stuck.
const STUCK_RELATIVE_SPEED_RADPS: f64 = 1e-3;

fn control_input(
    car: &Car,
    vel: &Velocity,
    forward_speed_mps: f64,
    steer_deg: f64,
    dt_s: f64,
) -> ControlInput {
    let (sum, n) = car
        .wheels
        .iter()
        .filter(|w| w.contact.is_some())
        .fold((0.0, 0u32), |(s, n), w| (s + w.surface_mu_scale, n + 1));
    ControlInput {
        speed_mps: forward_speed_mps,
        steer_rad: steer_deg.to_radians(),
        yaw_rate_radps: dvec(vel.angular).dot(DVec3::Y),
        surface_mu_scale: (n > 0).then(|| sum / f64::from(n)),
        rear_radius_m: 0.5 * (car.wheels[2].loaded_radius_m + car.wheels[3].loaded_radius_m),
        actuator_slip_sign: [0, 1].map(|i| {
            car.driveline.actuator(i).map_or(0.0, |f| {
                let v = f.relative_speed(&car.driveline.speeds_radps);
                // Below this the element is stuck or about to be: its torque has no set sign.
                if v.abs() < STUCK_RELATIVE_SPEED_RADPS {
                    0.0
                } else {
                    v.signum()
                }
            })
        }),
        rear_slip_ratio: [car.wheels[2].forces.kappa, car.wheels[3].forces.kappa],
        rear_mu_scale: [
            car.wheels[2].surface_mu_scale,
            car.wheels[3].surface_mu_scale,
        ],
        dt_s,
    }
}

/// Sums suspension, tire and drag forces into the body's external force and torque about its CG.
pub fn apply_body_forces(mut cars: Query<(&mut Car, &Transform, &Velocity, &mut ExternalForce)>) {
    for (mut car, tf, vel, mut ext) in &mut cars {
        let rot = tf.rotation.as_dquat();
        let com = tf.translation.as_dvec3();
        let mut force = DVec3::ZERO;
        let mut torque = DVec3::ZERO;
        let mut add = |f: DVec3, at: DVec3| {
            force += f;
            torque += (at - com).cross(f);
        };
        // Each tire's whole force, its load along the ground normal and its grip in the ground
        // plane, acts on the body at its contact patch: the wheel has no inertia of its own, so
        // the links and the strut pass it on unchanged. The links' share (the jacking in the
        // load) puts the lateral force's line of action through the axle's roll centre.
        for wheel in &car.wheels {
            let Some(c) = wheel.contact else { continue };
            // This tick's tire step worked them out at this attitude (rapier has not moved the
            // body since); a car the tire step skipped has none.
            let [h, l] = c
                .wheel_axes
                .unwrap_or_else(|| wheel_axes(rot, wheel.steer_rad, c.normal).into());
            add(
                c.normal * wheel.normal_load_n + h * wheel.forces.fx_n + l * wheel.forces.fy_n,
                c.point,
            );
        }
        let v = dvec(vel.linear);
        let speed = v.length();
        if speed > 1e-6 {
            add(-v / speed * drag_force_n(&car.params, speed), com);
        }
        let (force, torque) = (force.as_vec3(), torque.as_vec3());
        if force.is_finite() && torque.is_finite() {
            ext.force = force;
            ext.torque = torque;
        } else {
            car.non_finite_force = true;
            *ext = ExternalForce::default();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::within_a_turn_rad;

    #[test]
    fn an_angle_within_a_turn_is_the_remainder_of_a_turn_bit_for_bit() {
        use std::f64::consts::TAU;
        let edges = [
            0.0,
            -0.0,
            TAU,
            -TAU,
            TAU.next_down(),
            -TAU.next_down(),
            TAU.next_up(),
            2.0 * TAU,
            1e300,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        // a wheel's angle over a long run, forward and backward, in small and large steps
        let walk = (0..20_000).map(|i| (f64::from(i) - 10_000.0) * 0.0137 * f64::from(i % 7));
        for x in edges.into_iter().chain(walk) {
            let (ours, fmod) = (within_a_turn_rad(x), x % TAU);
            assert!(
                ours.to_bits() == fmod.to_bits() || (ours.is_nan() && fmod.is_nan()),
                "{x}: {ours} against {fmod}"
            );
        }
    }
}
