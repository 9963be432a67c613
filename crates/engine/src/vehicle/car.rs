//! The per-car state the physics tick works on, as one component on the chassis entity.

use bevy::math::DVec3;
use bevy::prelude::*;

use super::geometry::{Corner, corners};
use super::params::VehicleParams;
use super::steering::SteerGeometry;
use super::yaw_control::{ControlSpec, YawController};
use crate::driveline::ParamError;
use crate::driveline::{Driveline, DrivelineSpec, ShaftId};
use crate::tire::{ContactForces, TireModel, TireState};

/// Where a wheel touches the pad this tick (world frame, Bevy axes).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Contact {
    /// Where the suspension ray hit the pad (m, world).
    pub point: DVec3,
    /// The pad's unit normal there.
    pub normal: DVec3,
    /// Spring length (m).
    pub spring_length_m: f64,
    /// Rate of shortening of the spring (m/s, positive in compression).
    pub compression_rate_mps: f64,
    /// The wheel's heading and left axes in the ground plane (world), as the tire step worked
    /// them out this tick from the body's attitude, the steer angle and `normal`; `None` until
    /// it has. The body forces reuse them: the same three inputs give the same two vectors, and
    /// working them out again was a sine, a cosine and two rotations per wheel and tick.
    pub wheel_axes: Option<[DVec3; 2]>,
}

/// One wheel: suspension contact, steer angle, tire state and the forces of the last tick.
#[derive(Debug, Clone)]
pub struct Wheel {
    /// The suspension's contact this tick; `None` when the wheel is in the air.
    pub contact: Option<Contact>,
    /// Tire normal load (N): strut, unsprung weight and the links' vertical force.
    pub normal_load_n: f64,
    /// Strut length (m, hardpoint to wheel centre): the suspension's state, kept in the air too.
    pub spring_length_m: f64,
    /// Loaded tire radius, wheel centre to ground (m): `R0 - Fz / cz`.
    pub loaded_radius_m: f64,
    /// Effective rolling radius (m) for the slip velocity `Vx - omega Re`: `R0 - Fz / (3 cz)`,
    /// the radial-ply approximation of Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed., sec. 7.2
    /// (the rolling radius moves about a third as far as the loaded one).
    pub effective_radius_m: f64,
    /// Inclination of the wheel to the ground (rad) in the tire's own frame (a right-hand tire is
    /// the mirror of a left-hand one), the ISO / MF-Tyre inclination angle: positive when the
    /// wheel top leans to the tire's right, so the left tire of a car rolled to the right (roll >
    /// 0) leans positive.
    pub camber_rad: f64,
    /// Road-wheel steer angle (rad, positive = left), from the Ackermann pair.
    pub steer_rad: f64,
    /// The tire's transient slip state (carcass deflections).
    pub tire_state: TireState,
    /// The tire forces of the last tick.
    pub forces: ContactForces,
    /// Spin angle for the visuals (rad).
    pub spin_angle_rad: f64,
    /// Wheel-frame contact velocity of the last tick (m/s), for telemetry.
    pub vx_mps: f64,
    /// Lateral contact velocity in the wheel frame of the last tick (m/s, positive left).
    pub vy_mps: f64,
    /// The road's friction scale under the wheel this tick (the factor on the tire's LMUX and
    /// LMUY, see [`super::SurfaceSpec`]): 1.0 on dry asphalt; kept from the last contact while
    /// the wheel is in the air.
    pub surface_mu_scale: f64,
}

impl Default for Wheel {
    fn default() -> Self {
        Self {
            contact: None,
            normal_load_n: 0.0,
            spring_length_m: 0.0,
            loaded_radius_m: 0.0,
            effective_radius_m: 0.0,
            camber_rad: 0.0,
            steer_rad: 0.0,
            tire_state: TireState::default(),
            forces: ContactForces::default(),
            spin_angle_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            // dry asphalt: the tire file's own friction
            surface_mu_scale: 1.0,
        }
    }
}

/// The car's physics state outside rapier: driveline, wheels, tire model.
#[derive(Component, Debug, Clone)]
pub struct Car {
    /// The vehicle it was built from.
    pub params: VehicleParams,
    /// Hardpoints and axle of each corner (fl, fr, rl, rr).
    pub corners: [Corner; 4],
    /// The front axle's tire model (right-hand tires mirrored); with one tire for the whole
    /// car, every corner's.
    pub tire: TireModel,
    /// The rear axle's tire model (the scene's `tire.rear`, or the same as `tire`).
    pub rear_tire: TireModel,
    /// Rear driveline plus the powertrain shaft and the two free front-wheel shafts.
    pub driveline: Driveline,
    /// Spin shaft of each corner, in corner order (fl, fr, rl = W1, rr = W2).
    pub wheel_shafts: [ShaftId; 4],
    /// The four wheels in corner order.
    pub wheels: [Wheel; 4],
    /// Drive torque at the propshaft commanded this tick (N m).
    pub drive_torque_nm: f64,
    /// Set when a force meant for the rapier body came out non-finite: it is not applied (rapier
    /// would silently freeze the body) and the run is stopped as diverged.
    pub non_finite_force: bool,
    /// The yaw-rate controller: its setup, the car's single-track model, its state. It runs
    /// while the command's `yaw_control` flag is on.
    pub yaw_control: YawController,
    /// The wheels' steer angles and headings for the last steer command, kept while it stays.
    pub steer_geometry: SteerGeometry,
}

impl Car {
    /// The car of a vehicle, a driveline (its wheel shafts get the vehicle's wheel inertia) and a
    /// tire model for all four corners.
    pub fn new(
        params: &VehicleParams,
        driveline: &DrivelineSpec,
        tire: TireModel,
    ) -> Result<Self, ParamError> {
        let rear = tire.clone();
        Self::with_axle_tires(params, driveline, [tire, rear])
    }

    /// The car of a vehicle, a driveline and each axle's tire model (front, rear).
    pub fn with_axle_tires(
        params: &VehicleParams,
        driveline: &DrivelineSpec,
        [tire, rear_tire]: [TireModel; 2],
    ) -> Result<Self, ParamError> {
        let mut params = params.clone();
        // A tire file's own radial stiffness, when it has one, is the tire's: with one tire for
        // both axles in the shared value (as it always was), else in each axle's own.
        let [cz_front, cz_rear] =
            [&tire, &rear_tire].map(|t| t.coefficients.vertical_stiffness_npm);
        if tire.coefficients == rear_tire.coefficients {
            if let Some(cz) = cz_front {
                params.tire_vertical_stiffness_npm = cz;
            }
        } else {
            for (axle, cz) in [(&mut params.front, cz_front), (&mut params.rear, cz_rear)] {
                if cz.is_some() {
                    axle.tire_vertical_stiffness_npm = cz;
                }
            }
        }
        let params = &params;
        let mut driveline = driveline
            .build(params.wheel_inertia_kgm2)?
            .with_powertrain(params.powertrain_inertia_kgm2, params.final_drive_ratio)?;
        let fl = driveline.add_free_shaft("fl", params.wheel_inertia_kgm2)?;
        let fr = driveline.add_free_shaft("fr", params.wheel_inertia_kgm2)?;
        let [w1, w2] = driveline.wheels;
        let corners = corners(params);
        let wheels = corners.map(|c| Wheel {
            spring_length_m: c.static_length_m,
            normal_load_n: c.static_load_n,
            loaded_radius_m: params.wheel_radius_m,
            effective_radius_m: params.wheel_radius_m,
            surface_mu_scale: 1.0,
            ..Wheel::default()
        });
        let yaw_control = YawController::for_car(
            &ControlSpec::default(),
            params,
            [&tire.coefficients, &rear_tire.coefficients],
            &corners,
            &driveline,
        );
        Ok(Self {
            params: params.clone(),
            corners,
            tire,
            rear_tire,
            driveline,
            wheel_shafts: [fl, fr, w1, w2],
            wheels,
            drive_torque_nm: 0.0,
            non_finite_force: false,
            yaw_control,
            steer_geometry: SteerGeometry::default(),
        })
    }

    /// The car with the scene's yaw-controller setup (its state fresh).
    pub fn with_control(mut self, spec: &ControlSpec) -> Self {
        self.yaw_control.spec = spec.clone();
        self.yaw_control.idle();
        self
    }

    /// The tire model of the wheel at `corner` (fl, fr: the front one; rl, rr: the rear one).
    pub fn tire_at(&self, corner: usize) -> &TireModel {
        if corner < 2 {
            &self.tire
        } else {
            &self.rear_tire
        }
    }

    /// Spin speed of the wheel at `corner` (rad/s, corner order fl, fr, rl, rr).
    pub fn wheel_speed_radps(&self, corner: usize) -> f64 {
        self.driveline.speed(self.wheel_shafts[corner])
    }
}

/// Body-frame (ISO: x fwd, y left, z up) vector to Bevy's local axes (x fwd, y up, z right).
pub fn iso_to_bevy(v: [f64; 3]) -> DVec3 {
    DVec3::new(v[0], v[2], -v[1])
}

/// Bevy world vector to ISO world coordinates (x, y left, z up).
pub fn bevy_to_iso(v: DVec3) -> [f64; 3] {
    [v.x, -v.z, v.y]
}
