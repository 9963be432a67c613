//! Where the wheels and suspension hardpoints sit on the body, from the vehicle parameters.
//!
//! Body frame (ISO 8855): x forward, y left, z up, origin at the centre of gravity.

use super::axle::Axle;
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
    /// Static vertical load on this corner's tire at rest (N; the unsprung weight included).
    pub static_load_n: f64,
    /// Strut length at rest (m, hardpoint to wheel centre).
    pub static_length_m: f64,
    /// True for a front (steered) corner, false for a rear (driven) one.
    pub is_front: bool,
    /// +1 for the left side, -1 for the right side.
    pub side: f64,
}

/// Corner layout: front axle `a` ahead of the CG, rear axle `b` behind it; each hardpoint is placed
/// so that at the static load the spring length and the loaded tire radius put the CG at
/// `cg_height_m` with the body level, at the axle's own track, spring and tire stiffness
/// ([`VehicleParams::track_of`] and the like). The spring carries the corner's load less its unsprung
/// weight; the tire carries all of it (`tire_vertical_stiffness_npm`).
pub fn corners(p: &VehicleParams) -> [Corner; 4] {
    let a = p.cg_to_front_axle_m;
    let b = p.wheelbase_m - a;
    let weight = p.mass_kg * GRAVITY_MPS2;
    let front_axle_load = weight * b / p.wheelbase_m;
    let rear_axle_load = weight * a / p.wheelbase_m;
    let corner = |is_front: bool, side: f64| {
        let load = 0.5
            * if is_front {
                front_axle_load
            } else {
                rear_axle_load
            };
        let which = Axle::of(is_front);
        let axle = p.axle(which);
        let half_track = p.track_of(which) / 2.0;
        let suspension = p.suspension_of(which);
        let spring_load = load - axle.unsprung_mass_kg * GRAVITY_MPS2;
        let static_length = suspension.free_length_m - spring_load / suspension.spring_npm;
        let loaded_radius = p.wheel_radius_m - load / p.tire_vertical_stiffness_of(which);
        let z = loaded_radius + static_length - p.cg_height_m;
        let x = if is_front { a } else { -b };
        Corner {
            hardpoint_m: [x, side * half_track, z],
            static_load_n: load,
            static_length_m: static_length,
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

#[cfg(test)]
mod tests {
    use super::super::suspension::{CornerInput, solve_corner};
    use super::*;

    /// At rest each corner's spring, unsprung weight and loaded tire balance exactly where the
    /// hardpoint was placed: the body stays at its design height and the loads carry the weight.
    #[test]
    fn the_static_state_balances_at_the_design_height() {
        let p = VehicleParams::default();
        let cs = corners(&p);
        let total: f64 = cs.iter().map(|c| c.static_load_n).sum();
        assert!((total - p.mass_kg * GRAVITY_MPS2).abs() < 1e-6);
        for c in cs {
            let axle = if c.is_front { &p.front } else { &p.rear };
            // the hardpoint's height above the ground with the CG at its design height
            let d = p.cg_height_m + c.hardpoint_m[2];
            let s = solve_corner(
                &p.suspension,
                &CornerInput {
                    ray_to_ground_m: Some(d),
                    cos_tilt: 1.0,
                    old_length_m: c.static_length_m,
                    other_compression_m: p.suspension.free_length_m - c.static_length_m,
                    anti_roll_bar_npm: axle.anti_roll_bar_npm,
                    tire_stiffness_npm: p.tire_vertical_stiffness_npm,
                    unloaded_radius_m: p.wheel_radius_m,
                    direct_load_n: axle.unsprung_mass_kg * GRAVITY_MPS2,
                    dt_s: 0.005,
                },
            );
            assert!(
                (s.tire_load_n - c.static_load_n).abs() < 1e-6,
                "{s:?} {c:?}"
            );
            assert!((s.length_m - c.static_length_m).abs() < 1e-9);
            // the loaded radius is the free one less the tire's deflection
            let loaded = d - s.length_m;
            let deflection = c.static_load_n / p.tire_vertical_stiffness_npm;
            assert!((loaded - (p.wheel_radius_m - deflection)).abs() < 1e-9);
            assert!(deflection > 0.01 && deflection < 0.025, "{deflection}");
        }
    }

    /// The documented ride frequencies (1.0-1.5 Hz for a saloon) hold for the default springs
    /// with the tire in series, at each axle's sprung corner mass.
    #[test]
    fn ride_frequencies_lie_in_the_saloon_range() {
        let p = VehicleParams::default();
        let ks = p.suspension.spring_npm;
        let kz = p.tire_vertical_stiffness_npm;
        let ride = ks * kz / (ks + kz);
        for c in corners(&p) {
            let axle = if c.is_front { &p.front } else { &p.rear };
            let sprung_kg = c.static_load_n / GRAVITY_MPS2 - axle.unsprung_mass_kg;
            let hz = (ride / sprung_kg).sqrt() / std::f64::consts::TAU;
            assert!((1.0..1.5).contains(&hz), "{hz} Hz");
        }
    }
}
