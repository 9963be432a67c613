//! The car's facts the fast path and the environments need (its single-track model, actuators,
//! envelope, body), taken once from the scene and the car as built.

use tvdsim_engine::scene::Scene;
use tvdsim_engine::vehicle::{Axle, BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, Car, YawController};

/// The car's facts the fast path and the environments need, from the scene and the car as built.
#[derive(Debug, Clone)]
pub struct Facts {
    /// Physics step (s).
    pub dt_s: f64,
    /// Wheelbase (m).
    pub wheelbase_m: f64,
    /// CG to rear axle (m).
    pub cg_to_rear_m: f64,
    /// Steering-wheel to road-wheel ratio.
    pub steering_ratio: f64,
    /// The single-track model's own understeer gradient (rad/(m/s^2)).
    pub model_gradient_rad_per_mps2: f64,
    /// The reference's target gradient (rad/(m/s^2)).
    pub target_gradient_rad_per_mps2: f64,
    /// The tire's nominal friction coefficient.
    pub nominal_mu: f64,
    /// The reference's share of the grip bound.
    pub grip_fraction: f64,
    /// The reference's steer shaping (s).
    pub reference_time_constant_s: f64,
    /// Largest press-on force per actuator (N).
    pub max_actuator_force_n: f64,
    /// The largest yaw moment the actuators make, turning left and right (N m, both >= 0).
    pub envelope_nm: [f64; 2],
    /// Actuators of the driveline (0 or 2).
    pub actuators: usize,
    /// Their names.
    pub actuator_names: Vec<String>,
    /// The car's outline around the CG: front, rear, half width (m).
    pub outline_m: [f64; 3],
}

impl Facts {
    /// The facts of car `car` of scene `scene`.
    pub fn of(scene: &Scene, car: &Car) -> Self {
        let yc: &YawController = &car.yaw_control;
        let p = &car.params;
        // The envelope driving straight at the rear wheels' static loaded radius (the allocator
        // uses the radius of the moment; this is the scale an action of 1 asks for).
        let rear_radius_m = car.corners[2..]
            .iter()
            .map(|c| p.wheel_radius_m - c.static_load_n / p.tire_vertical_stiffness_of(Axle::Rear))
            .sum::<f64>()
            / 2.0;
        let max_force = yc.spec.max_actuator_force_n;
        let envelope_nm = match yc.authority {
            Some(a) => {
                let m = [0, 1].map(|i| a.moment_per_n(i, yc.track_m, rear_radius_m));
                [
                    m.iter().map(|x| x.max(0.0)).fold(0.0, f64::max) * max_force,
                    m.iter().map(|x| (-x).max(0.0)).fold(0.0, f64::max) * max_force,
                ]
            }
            None => [0.0, 0.0],
        };
        // The wider axle over its tires.
        let width = [(Axle::Front, &car.tire), (Axle::Rear, &car.rear_tire)]
            .map(|(axle, tire)| p.track_of(axle) + tire.coefficients.width_m.unwrap_or(0.21))
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        Self {
            dt_s: scene.step_s,
            wheelbase_m: p.wheelbase_m,
            cg_to_rear_m: p.wheelbase_m - p.cg_to_front_axle_m,
            steering_ratio: p.steering_ratio,
            model_gradient_rad_per_mps2: yc.model.understeer_gradient_rad_per_mps2(),
            target_gradient_rad_per_mps2: yc.target_gradient_rad_per_mps2(),
            nominal_mu: yc.nominal_mu,
            grip_fraction: yc.spec.grip_fraction,
            reference_time_constant_s: yc.spec.reference_time_constant_s,
            max_actuator_force_n: max_force,
            envelope_nm,
            actuators: car.driveline.actuators.len(),
            actuator_names: car
                .driveline
                .actuators
                .iter()
                .map(|a| a.name.clone())
                .collect(),
            // The lane change's outline for the cone test (sim's ManeuverTrace): the body shell
            // or the wheels, whichever reaches further.
            outline_m: [
                f64::from(BODY_HALF_EXTENTS.x + BODY_CENTRE_FROM_CG.x)
                    .max(p.cg_to_front_axle_m + p.wheel_radius_m),
                f64::from(BODY_HALF_EXTENTS.x - BODY_CENTRE_FROM_CG.x)
                    .max(p.wheelbase_m - p.cg_to_front_axle_m + p.wheel_radius_m),
                f64::from(BODY_HALF_EXTENTS.z).max(0.5 * width),
            ],
        }
    }
}
