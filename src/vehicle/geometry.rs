//! Where the wheels and suspension hardpoints sit on the body, from the vehicle parameters.
//!
//! Body frame (ISO 8855): x forward, y left, z up, origin at the centre of gravity.

use super::params::VehicleParams;

/// Standard gravity used for the static loads (m/s^2).
pub const GRAVITY_MPS2: f64 = 9.81;

/// The four corners, in the order front-left, front-right, rear-left (W1), rear-right (W2).
pub const CORNER_NAMES: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// One wheel corner of the body: where its suspension is mounted and what it carries at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Suspension hardpoint in the body frame (m): the spring's top, directly above the wheel centre.
    pub hardpoint_m: [f64; 3],
    /// Static vertical load on this corner at rest (N).
    pub static_load_n: f64,
    /// True for a front (steered) corner, false for a rear (driven) one.
    pub is_front: bool,
    /// +1 for the left side, -1 for the right side.
    pub side: f64,
}

/// Corner layout: front axle `a` ahead of the CG, rear axle `b` behind it; each hardpoint is placed
/// so that at the static load the spring length puts the CG at `cg_height_m` with the body level.
pub fn corners(p: &VehicleParams) -> [Corner; 4] {
    let a = p.cg_to_front_axle_m;
    let b = p.wheelbase_m - a;
    let weight = p.mass_kg * GRAVITY_MPS2;
    let front_axle_load = weight * b / p.wheelbase_m;
    let rear_axle_load = weight * a / p.wheelbase_m;
    let half_track = p.track_m / 2.0;
    let corner = |is_front: bool, side: f64| {
        let load = 0.5
            * if is_front {
                front_axle_load
            } else {
                rear_axle_load
            };
        let static_length = p.suspension.free_length_m - load / p.suspension.spring_npm;
        let z = p.wheel_radius_m + static_length - p.cg_height_m;
        let x = if is_front { a } else { -b };
        Corner {
            hardpoint_m: [x, side * half_track, z],
            static_load_n: load,
            is_front,
            side,
        }
    };
    [
        corner(true, 1.0),
        corner(true, -1.0),
        corner(false, 1.0),
        corner(false, -1.0),
    ]
}
