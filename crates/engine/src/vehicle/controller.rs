//! The paper's proportional speed controller: drive torque at the propshaft proportional to the
//! speed error, limited to the powertrain's torque in both directions.

use super::params::VehicleParams;

pub fn drive_torque_nm(p: &VehicleParams, target_mps: f64, speed_mps: f64) -> f64 {
    (p.speed_gain_nm_per_mps * (target_mps - speed_mps))
        .clamp(-p.max_drive_torque_nm, p.max_drive_torque_nm)
}
