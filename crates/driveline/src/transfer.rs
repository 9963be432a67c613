//! Quasi-static torque transfer of a TVD actuator, derived from the kinematics by virtual work.
//!
//! Neglecting member inertias, the ideal gears conserve power for every admissible motion. Describe
//! the two degrees of freedom of a TVD by the input speed w_in and the half speed difference
//! `delta = (w_1 - w_2) / 2`; then `w_1 = w_in + delta`, `w_2 = w_in - delta` (differential) and the
//! actuator's relative speed is `v = v0 w_in + k delta`. An actuator torque T_a >= 0 opposing v
//! (sign s of v when driving straight), with output torques T_1, T_2 delivered to the wheels:
//!
//! ```text
//!     T_in w_in - s T_a (v0 w_in + k delta) = T_1 (w_in + delta) + T_2 (w_in - delta)
//! ```
//!
//! for all w_in and delta, so `T_1 - T_2 = -s k T_a`: the actuator moves `-s k` N m of wheel torque
//! difference per N m of its own torque, and `T_1 + T_2 = T_in - s v0 T_a` (the slip loss).
//! For a Ravigneaux brake on the lever, `k = (x_B - x_IN) / (x_W1 - x_IN)` and s = +1.

use nalgebra::{DMatrix, DVector};

use super::layouts::Driveline;
use super::solve::{LinearLoad, StepReport};

/// Torque moved to W1 (T_W1 - T_W2) per N m of a Ravigneaux brake's torque, from lever positions.
pub fn lever_brake_transfer(x_in: f64, x_w1: f64, x_b: f64) -> f64 {
    -(x_b - x_in) / (x_w1 - x_in)
}

/// Speeds of all shafts with the input at `w_in_radps` and the wheels at `w_in +/- delta`, from the
/// network's ideal constraints (least squares on G w = 0 plus the two prescriptions).
pub fn admissible_speeds(driveline: &Driveline, w_in_radps: f64, delta_radps: f64) -> Vec<f64> {
    let net = &driveline.network;
    let g = net.constraint_matrix();
    let n = net.shaft_count();
    let m = g.nrows();
    let mut a = DMatrix::<f64>::zeros(m + 2, n);
    a.view_mut((0, 0), (m, n)).copy_from(&g);
    let mut b = DVector::<f64>::zeros(m + 2);
    a[(m, driveline.input.0)] = 1.0;
    b[m] = w_in_radps;
    a[(m + 1, driveline.wheels[0].0)] = 1.0;
    a[(m + 1, driveline.wheels[1].0)] = -1.0;
    b[m + 1] = 2.0 * delta_radps;
    let x = a
        .svd(true, true)
        .solve(&b, 1e-12)
        .expect("SVD solve of a small dense system");
    x.iter().copied().collect()
}

/// The sign of actuator `index`'s relative speed driving straight forward (+1 or -1): the
/// direction its friction torque acts in, and so the sign [`actuator_transfer`] is derived for.
/// When the car's own state slips the element the other way (a wheel spinning up on ice can
/// overtake the clutch's overdrive), the torque and the transfer flip with it.
pub fn straight_slip_sign(driveline: &Driveline, index: usize) -> f64 {
    let f = &driveline.network.friction[driveline.actuators[index].friction];
    if f.relative_speed(&admissible_speeds(driveline, 1.0, 0.0)) >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// Torque moved to W1 (T_W1 - T_W2) per N m of actuator `index`'s torque, driving straight forward,
/// derived from the network (works for every driveline built here).
pub fn actuator_transfer(driveline: &Driveline, index: usize) -> f64 {
    let f = &driveline.network.friction[driveline.actuators[index].friction];
    let straight = admissible_speeds(driveline, 1.0, 0.0);
    let turning = admissible_speeds(driveline, 1.0, 1.0);
    let v0 = f.relative_speed(&straight);
    let k = f.relative_speed(&turning) - v0;
    let s = if v0 >= 0.0 { 1.0 } else { -1.0 };
    -s * k
}

/// Steps `d` with 300 N m at its input and both wheels held at 40 rad/s (driving straight) by
/// stiff loads for 2 s of 1 ms steps, until the state is quasi-static; the last step's report.
/// The pattern of every quasi-static check of a driveline's torque transfer, here and in the
/// engine's yaw-moment allocator tests: the dynamic solver's answer to compare with [`actuator_transfer`].
pub fn step_with_wheels_held(d: &mut Driveline) -> StepReport {
    let mut loads = vec![LinearLoad::default(); d.network.shaft_count()];
    for _ in 0..2000 {
        loads.fill(LinearLoad::default());
        loads[d.input.0] = LinearLoad::constant(300.0);
        for wh in d.wheels {
            let w = d.speeds_radps[wh.0];
            loads[wh.0] = LinearLoad {
                torque_nm: -1e5 * (w - 40.0),
                slope_nm_per_radps: -1e5,
            };
        }
        d.step(&loads, 1e-3);
    }
    d.last_step.clone()
}
