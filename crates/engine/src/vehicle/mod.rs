//! The car on the test pad: chassis (rapier rigid body), ray-cast suspension, Magic Formula tires,
//! steering, aerodynamics, speed controller, and the driveline network turning the rear wheels.
//!
//! The pure models (no Bevy) are the parameters (each checking its own ranges), geometry,
//! steering, suspension, aero and speed controller; [`Car`] holds the per-car state as a
//! component, [`DriveCommand`] is its input for a tick, and the physics-tick systems
//! ([`suspension_rays`], [`tires_and_driveline`], [`apply_body_forces`], [`gate_body_shells`]) are
//! what the simulation plugin schedules, in that order.

mod aero;
mod axle;
mod body_shell;
mod car;
mod command;
mod controller;
mod driver;
mod geometry;
mod ground_ray;
mod params;
mod spawn;
mod steering;
mod surface;
mod suspension;
mod systems;
mod validate;
mod yaw_control;

pub use axle::{Axle, AxleParams};
pub use body_shell::{BodyShell, KeepBodyShellsOn, PadOnly, SHELL_GATE_MARGIN_M, gate_body_shells};
pub use car::{Car, Contact, Wheel, bevy_to_iso, iso_to_bevy};
pub use command::{CarCommand, DriveCommand};
pub use driver::{PathPoint, PurePursuit, TargetPath};
pub use geometry::{CORNER_NAMES, Corner, GRAVITY_MPS2, corners};
pub use params::{SuspensionParams, VehicleParams};
pub use spawn::{
    BODY_CENTRE_FROM_CG, BODY_HALF_EXTENTS, CAR_GROUP, PAD_GROUP, TestPad, spawn_car, spawn_pad,
};
pub use steering::{SteerGeometry, ackermann_angles_rad};
pub use surface::{
    CarSurface, FAR_M, Grip, MAX_FRICTION_SCALE, MIN_FRICTION_SCALE, PadSurface, SurfaceRegion,
    SurfaceSpec,
};
pub use systems::{
    apply_body_forces, suspension_rays, tires_and_driveline, tires_and_driveline_step,
};
pub(crate) use validate::range;
pub use validate::{
    MAX_GYRATION_RADIUS_M, MAX_MASS_KG, MAX_SHAFT_INERTIA_KGM2, MAX_TRACK_M, MAX_WHEEL_RADIUS_M,
    MAX_WHEELBASE_M,
};
pub use yaw_control::{
    Allocation, Authority, ControlInput, ControlMode, ControlSpec, ControlSpecError, ControlState,
    ControlStatus, PEAK_SLIP_RATIO, SingleTrack, YawController, YawRatePi, allocate,
    first_order_step, grip_bound_radps, reference_yaw_rate_radps, steady_yaw_rate_radps,
    understeer_gradient_deg_per_g, understeer_gradient_rad_per_mps2,
};
