//! An actuator's torque command as the press-on force the engine's actuators take.
//!
//! Model: the Coulomb law of a multi-plate brake or clutch, `T = mu_k r_eff n F`
//! (`tvdsim_driveline::FrictionLaw`, the disc-clutch torque formula with the uniform-wear radius),
//! inverted: a torque `T` asked of a sliding actuator is the force `F = T / (mu_k r_eff n)`. A
//! stuck actuator then transmits what holds it, up to its static capacity, as with a force command.

use tvdsim_engine::driveline::FrictionLaw;
use tvdsim_engine::scene::MAX_ACTUATOR_FORCE_N;

use super::ModelError;

/// The press-on force (N) that makes actuator `index` (0 or 1) slide with `torque_nm` under its
/// `law`; `None` (a driveline without that actuator) takes the command as no force. A torque
/// below 0 or above the law's torque at the largest force ([`MAX_ACTUATOR_FORCE_N`]) is refused,
/// naming the input and the range.
pub(crate) fn force_for_torque(
    law: Option<FrictionLaw>,
    index: usize,
    torque_nm: f64,
) -> Result<f64, ModelError> {
    let Some(law) = law else {
        return Ok(0.0);
    };
    let max_nm = law.kinetic_torque_nm(MAX_ACTUATOR_FORCE_N);
    if !(0.0..=max_nm).contains(&torque_nm) {
        return Err(ModelError::error(format!(
            "actuator{}_torque_command_nm = {torque_nm} (allowed: 0 to {max_nm} N.m, the \
             actuator's kinetic torque at the largest press-on force {MAX_ACTUATOR_FORCE_N} N)",
            index + 1
        )));
    }
    Ok(torque_nm / law.kinetic_torque_nm(1.0))
}
