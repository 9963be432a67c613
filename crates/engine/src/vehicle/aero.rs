//! Aerodynamic drag, `F = 1/2 rho Cd A v^2` opposing the velocity (the paper's drag data).

use super::params::VehicleParams;

/// Drag force magnitude (N) at airspeed `speed_mps`.
pub fn drag_force_n(p: &VehicleParams, speed_mps: f64) -> f64 {
    0.5 * p.air_density_kgpm3 * p.drag_coefficient * p.frontal_area_m2 * speed_mps * speed_mps
}
