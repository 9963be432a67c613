//! Closed-loop yaw-rate control through the fitted torque-vectoring driveline (plain Rust, no Bevy
//! types), run by the vehicle systems every tick while the command's `yaw_control` flag is on:
//!
//! 1. Reference ([`reference`]): the driver's steer through a first-order lag (time constant
//!    `reference_time_constant_s`), mapped to the linear single-track model's steady yaw rate
//!    `r_ref = v delta / (L + K_us v^2)` for the target gradient K_us, clipped at
//!    `grip_fraction mu g / v` with mu = the tire's nominal friction (its |mu_y| at the static
//!    corner loads, mean of the four) times the mean `surface_mu_scale` of the wheels in contact.
//!    Shaping the steer rather than r_ref keeps the feedforward consistent with the reference.
//! 2. Desired yaw moment ([`feedback`]): feedforward `C_eq [(L + K v^2) r_ref / v - delta]` from
//!    the car's own single-track model (zero when the target is the model's own gradient) plus PI
//!    on e = r_ref - r, both gains scheduled on speed through the model's inverse steady gain
//!    `C_eq (L + K v^2) / v` (and scaled with v below `full_gain_speed_mps`, for the tires'
//!    relaxation lag), with conditional integration against windup.
//! 3. Allocation ([`allocator`]): the moment to the one actuator whose torque transfer gives it,
//!    clipped at `max_actuator_force_n`. SA and OD have no actuator: [`ControlStatus::NoActuator`]
//!    and nothing is commanded.
//!
//! An outside controller's yaw-moment request (the command's `yaw_moment_nm`, while the flag is
//! off) skips steps 1 and 2: [`YawController::allocate_request`] allocates it as step 3 does the
//! demand.

mod allocator;
mod feedback;
mod reference;
mod spec;
#[cfg(test)]
mod tests;

pub use allocator::{Allocation, Authority, PEAK_SLIP_RATIO, allocate};
pub use feedback::{SingleTrack, YawRatePi};
pub use reference::{
    first_order_step, grip_bound_radps, reference_yaw_rate_radps, steady_yaw_rate_radps,
    understeer_gradient_deg_per_g, understeer_gradient_rad_per_mps2,
};
pub use spec::{ControlMode, ControlSpec, ControlSpecError};

use super::axle::Axle;
use super::geometry::Corner;
use super::params::VehicleParams;
use crate::driveline::Driveline;
use crate::tire::{MfCoefficients, combined_forces, cornering_stiffness_n_per_rad};

/// What the controller did in the last tick.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum ControlStatus {
    /// The command's flag is off: the command's own actuator forces apply.
    #[default]
    Off,
    /// The driveline has no actuator (SA, OD): nothing to command, nothing is pretended.
    NoActuator,
    /// Below `min_speed_mps`, or no wheel on the ground: nothing commanded, integrator reset.
    Inactive,
    /// The demand is met within the force limit.
    Tracking,
    /// The force limit cut the demand.
    Saturated,
}

impl ControlStatus {
    /// A short label for displays.
    pub fn label(self) -> &'static str {
        match self {
            ControlStatus::Off => "off",
            ControlStatus::NoActuator => "no actuator",
            ControlStatus::Inactive => "inactive",
            ControlStatus::Tracking => "tracking",
            ControlStatus::Saturated => "saturated",
        }
    }
}

/// The measurements of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// Forward speed of the body (m/s).
    pub speed_mps: f64,
    /// Mean front road-wheel steer angle (rad, positive = left).
    pub steer_rad: f64,
    /// Yaw rate (rad/s, positive = left).
    pub yaw_rate_radps: f64,
    /// Mean friction scale of the wheels in contact; `None` when no wheel is.
    pub surface_mu_scale: Option<f64>,
    /// Mean loaded radius of the rear wheels (m).
    pub rear_radius_m: f64,
    /// The sign of each actuator's relative speed now (+1, -1; 0 when it is stuck or there is
    /// none): which way its torque acts ([`Authority::in_state`]).
    pub actuator_slip_sign: [f64; 2],
    /// Longitudinal slip ratio of the rear wheels W1 and W2 at the last tick.
    pub rear_slip_ratio: [f64; 2],
    /// The road's friction scale under W1 and W2.
    pub rear_mu_scale: [f64; 2],
    /// The tick (s).
    pub dt_s: f64,
}

/// The controller's state between ticks and its last outputs (for telemetry).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ControlState {
    /// Whether the last tick ran the controller (to start the next one bumplessly).
    pub was_on: bool,
    /// The shaped steer (rad).
    pub shaped_steer_rad: f64,
    /// The reference yaw rate of the last tick (rad/s; 0 when off).
    pub yaw_rate_ref_radps: f64,
    /// The desired yaw moment of the last tick (N m, positive = left; 0 when off).
    pub moment_demand_nm: f64,
    /// Its feedforward part (N m).
    pub feedforward_nm: f64,
    /// The PI state.
    pub pi: YawRatePi,
    /// The forces commanded (N).
    pub forces_n: [f64; 2],
    /// What it did.
    pub status: ControlStatus,
}

/// The yaw-rate controller of one car: its setup, the car's model and the driveline's authority,
/// and its state.
#[derive(Debug, Clone, PartialEq)]
pub struct YawController {
    /// The scene's setup.
    pub spec: ControlSpec,
    /// The car's linear single-track model.
    pub model: SingleTrack,
    /// The tire's nominal friction coefficient (mean |mu_y| at the static corner loads).
    pub nominal_mu: f64,
    /// The rear (driven) axle's track (m), for the allocator.
    pub track_m: f64,
    /// The fitted driveline's authority; `None` for SA and OD.
    pub authority: Option<Authority>,
    /// The state.
    pub state: ControlState,
}

impl YawController {
    /// The controller of a car: its single-track model from the vehicle parameters and each
    /// axle's tire's (front, rear) cornering stiffness at the static corner loads (both tires of
    /// an axle), the tires' nominal friction, the driveline's authority at the rear track.
    pub fn for_car(
        spec: &ControlSpec,
        params: &VehicleParams,
        [front_tire, rear_tire]: [&MfCoefficients; 2],
        corners: &[Corner; 4],
        driveline: &Driveline,
    ) -> Self {
        let tire_of = |c: &Corner| if c.is_front { front_tire } else { rear_tire };
        let axle_stiffness = |front: bool| -> f64 {
            corners
                .iter()
                .filter(|c| c.is_front == front)
                .map(|c| cornering_stiffness_n_per_rad(tire_of(c), c.static_load_n).abs())
                .sum()
        };
        let nominal_mu = corners
            .iter()
            .map(|c| {
                combined_forces(tire_of(c), c.static_load_n, 0.0, 0.0, 0.0)
                    .mu_y
                    .abs()
            })
            .sum::<f64>()
            / 4.0;
        Self {
            spec: spec.clone(),
            model: SingleTrack {
                mass_kg: params.mass_kg,
                cg_to_front_m: params.cg_to_front_axle_m,
                cg_to_rear_m: params.wheelbase_m - params.cg_to_front_axle_m,
                front_cornering_stiffness_n_per_rad: axle_stiffness(true),
                rear_cornering_stiffness_n_per_rad: axle_stiffness(false),
            },
            nominal_mu,
            track_m: params.track_of(Axle::Rear),
            authority: Authority::of(driveline),
            state: ControlState::default(),
        }
    }

    /// The target understeer gradient (rad/(m/s^2)): the scene's, or when it left it `None` and
    /// nothing resolved it, the stand-in: the car's own single-track model's gradient.
    pub fn target_gradient_rad_per_mps2(&self) -> f64 {
        match self.spec.understeer_gradient_deg_per_g {
            Some(k) => understeer_gradient_rad_per_mps2(k),
            None => self.model.understeer_gradient_rad_per_mps2(),
        }
    }

    /// The tick with the controller off: its outputs read 0, its state resets.
    pub fn idle(&mut self) {
        self.state = ControlState::default();
    }

    /// One tick with the controller on: the actuator forces to command (N), or `None` when the
    /// driveline has none (the status says [`ControlStatus::NoActuator`]).
    pub fn step(&mut self, input: &ControlInput) -> Option<[f64; 2]> {
        let Some(authority) = self.authority else {
            self.state = ControlState {
                status: ControlStatus::NoActuator,
                ..ControlState::default()
            };
            return None;
        };
        let spec = &self.spec;
        let v = input.speed_mps;
        // Start the steer filter where the steer is, so switching on mid-drive does not kick.
        let shaped = if self.state.was_on {
            first_order_step(
                self.state.shaped_steer_rad,
                input.steer_rad,
                spec.reference_time_constant_s,
                input.dt_s,
            )
        } else {
            input.steer_rad
        };
        let Some(mu_scale) = input.surface_mu_scale.filter(|_| v >= spec.min_speed_mps) else {
            self.state = ControlState {
                was_on: true,
                shaped_steer_rad: shaped,
                status: ControlStatus::Inactive,
                ..ControlState::default()
            };
            return Some([0.0; 2]);
        };
        let bound = grip_bound_radps(self.nominal_mu * mu_scale, spec.grip_fraction, v);
        let k_target = self.target_gradient_rad_per_mps2();
        let r_ref = reference_yaw_rate_radps(v, shaped, self.model.wheelbase_m(), k_target, bound);
        // The feedback's gain: the model's inverse steady gain, scaled down below
        // `full_gain_speed_mps` (the tires' relaxation lag, see the spec).
        let gain = self.model.moment_per_yaw_rate(v) * (v / spec.full_gain_speed_mps).min(1.0);
        let feedforward = spec.feedforward_gain * self.model.steady_moment_nm(v, shaped, r_ref);
        let error = r_ref - input.yaw_rate_radps;
        let mut pi = self.state.pi;
        let demand = feedforward + pi.output_nm(spec.kp, gain, error);
        let a = self.allocation(&authority, input, demand);
        pi.integrate(spec.ki_per_s, gain, error, input.dt_s, a.saturated, demand);
        self.state = ControlState {
            was_on: true,
            shaped_steer_rad: shaped,
            yaw_rate_ref_radps: r_ref,
            moment_demand_nm: demand,
            feedforward_nm: feedforward,
            pi,
            forces_n: a.forces_n,
            status: if a.saturated {
                ControlStatus::Saturated
            } else {
                ControlStatus::Tracking
            },
        };
        Some(a.forces_n)
    }

    /// One tick of an outside controller's yaw-moment request (N m, positive turning left; a
    /// command's `yaw_moment_nm`): the allocator turns `demand_nm` into the actuators' forces
    /// exactly as it does the controller's own demand (the driveline's authority in its present
    /// state, each force at most the spec's `max_actuator_force_n`), at any speed. The reference
    /// and the PI do not run: their state resets, as with the controller off, so switching to the
    /// controller later starts it afresh. The state reports the request as the demand and
    /// [`ControlStatus::Tracking`] or [`ControlStatus::Saturated`]; `None` (and
    /// [`ControlStatus::NoActuator`]) when the driveline has no actuator.
    pub fn allocate_request(&mut self, input: &ControlInput, demand_nm: f64) -> Option<[f64; 2]> {
        let Some(authority) = self.authority else {
            self.state = ControlState {
                status: ControlStatus::NoActuator,
                ..ControlState::default()
            };
            return None;
        };
        let a = self.allocation(&authority, input, demand_nm);
        self.state = ControlState {
            moment_demand_nm: demand_nm,
            forces_n: a.forces_n,
            status: if a.saturated {
                ControlStatus::Saturated
            } else {
                ControlStatus::Tracking
            },
            ..ControlState::default()
        };
        Some(a.forces_n)
    }

    /// The allocator's forces for `demand_nm` with the driveline's authority in the state the
    /// tick's measurements give.
    fn allocation(
        &self,
        authority: &Authority,
        input: &ControlInput,
        demand_nm: f64,
    ) -> Allocation {
        allocate(
            &authority.in_state(
                input.actuator_slip_sign,
                input.rear_slip_ratio,
                input.rear_mu_scale,
            ),
            demand_nm,
            self.spec.max_actuator_force_n,
            self.track_m,
            input.rear_radius_m,
        )
    }
}
