//! The reference yaw rate: the linear single-track (bicycle) model's steady-state yaw rate at the
//! driver's steer, for a target understeer gradient, first-order shaped and bounded by the grip.

use crate::vehicle::GRAVITY_MPS2;

/// One g in m/s^2, converting an understeer gradient in deg/g to rad/(m/s^2).
const G_MPS2: f64 = GRAVITY_MPS2;

/// An understeer gradient in deg/g as rad/(m/s^2): `K [rad/(m/s^2)] = K [deg/g] (pi / 180) / g`.
pub fn understeer_gradient_rad_per_mps2(k_deg_per_g: f64) -> f64 {
    k_deg_per_g.to_radians() / G_MPS2
}

/// An understeer gradient in rad/(m/s^2) as deg/g (the inverse of
/// [`understeer_gradient_rad_per_mps2`]).
pub fn understeer_gradient_deg_per_g(k_rad_per_mps2: f64) -> f64 {
    (k_rad_per_mps2 * G_MPS2).to_degrees()
}

/// Steady-state yaw rate of the linear single-track model (rad/s):
///
/// ```text
///     r = v delta / (L + K_us v^2)
/// ```
///
/// with v the forward speed (m/s), delta the front road-wheel steer angle (rad), L the wheelbase
/// (m) and K_us the understeer gradient in rad/(m/s^2). It follows from the steady-state
/// cornering equation `delta = L / R + K_us a_y` with `a_y = v r` and `R = v / r` (Gillespie,
/// *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 6, "yaw velocity gain"; Rajamani, *Vehicle
/// Dynamics and Control*, 2nd ed., Springer 2012, ch. 8, the ESC target yaw rate). A
/// non-positive denominator (an oversteering K beyond its critical speed) gives 0: the model has
/// no steady state there.
pub fn steady_yaw_rate_radps(speed_mps: f64, steer_rad: f64, wheelbase_m: f64, k: f64) -> f64 {
    let den = wheelbase_m + k * speed_mps * speed_mps;
    if den > 0.0 {
        speed_mps * steer_rad / den
    } else {
        0.0
    }
}

/// The largest steady yaw rate the road allows (rad/s): a steady turn at yaw rate r and speed v
/// has the lateral acceleration v r, which the tires can hold up to mu g, so
/// `|r| <= fraction mu g / v` (Rajamani, ch. 8, the bound on the ESC target yaw rate).
/// Infinite below 1 cm/s (no bound at a standstill).
pub fn grip_bound_radps(mu: f64, fraction: f64, speed_mps: f64) -> f64 {
    if speed_mps.abs() < 0.01 {
        f64::INFINITY
    } else {
        fraction * mu.max(0.0) * G_MPS2 / speed_mps.abs()
    }
}

/// One step of the first-order lag `tau x' = u - x`, integrated exactly over `dt_s` for `u` held
/// through the step: `x + (1 - exp(-dt / tau)) (u - x)`; `tau = 0` passes `u` through.
pub fn first_order_step(x: f64, u: f64, tau_s: f64, dt_s: f64) -> f64 {
    if tau_s <= 0.0 {
        u
    } else {
        x + (1.0 - (-dt_s / tau_s).exp()) * (u - x)
    }
}

/// The reference of one tick: from the shaped steer, the steady yaw rate of the target gradient,
/// clipped to the grip bound.
pub fn reference_yaw_rate_radps(
    speed_mps: f64,
    shaped_steer_rad: f64,
    wheelbase_m: f64,
    target_k: f64,
    grip_bound_radps: f64,
) -> f64 {
    steady_yaw_rate_radps(speed_mps, shaped_steer_rad, wheelbase_m, target_k)
        .clamp(-grip_bound_radps, grip_bound_radps)
}
