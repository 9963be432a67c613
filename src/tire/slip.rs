//! Transient slip: the single-contact-point relaxation model with low-speed damping.
//!
//! Model: the single-contact-point transient tyre model of Pacejka, *Tyre and Vehicle Dynamics*,
//! 2nd ed. (section 7.2.2 by our design notes; I could not check the section numbers against the
//! book), in the first-order form MF-Tyre 5.2 / PAC2002 use for their transient mode: the contact
//! point is tied to the rim by a longitudinal and a lateral carcass spring with deflections `u`
//! and `v` ([`TireState`]). With the slip velocities `Vsx = Vx - omega*Re`, `Vsy = Vy`,
//!
//! ```text
//! du/dt + |Vx| / sigma_kappa * u = -Vsx        kappa' = u / sigma_kappa
//! dv/dt + |Vx| / sigma_alpha * v = -Vsy        tan(alpha') = -v / sigma_alpha
//! ```
//!
//! and the Magic Formula is evaluated at the "practical" slips kappa', alpha'. In steady state
//! `u = -sigma_kappa Vsx/|Vx|`, so kappa' equals the kinematic slip `-Vsx/|Vx|`, and alpha'
//! equals `atan(Vsy/|Vx|)`. `u` and `v` point the way the force they produce points (forward,
//! left). The book writes `tan(alpha') = v/sigma_alpha` for its own (adapted SAE) slip angle,
//! which is the negative of the ISO angle used here; the deflection `v` is the same.
//!
//! *Slip-dependent relaxation length.* The equations above are the linear model; with a fixed
//! sigma a tyre that has been sliding (wheelspin, a locked wheel) stores a practical slip far past
//! the peak and needs several relaxation lengths to unwind it: after heavy wheelspin at 5 m/s the
//! unpowered wheel was driven to a kinematic slip of -3 before the force let go. In the
//! nonlinear version of the model the carcass spring `c = K/sigma` (K = Kx or |Ky|) carries the
//! force `F(kappa')`, which turns the equation into
//! `sigma_eff d kappa'/dt + |Vx| kappa' = -Vsx` with `sigma_eff = sigma F'(kappa') / K`: the
//! relaxation length shrinks with the slope of the curve (the measured decrease of relaxation
//! length with slip level). `F'/K` is taken from the pure-slip curve at the old state and floored
//! at [`MIN_SLOPE_RATIO`], since beyond the peak the slope turns negative. In terms of `u` the
//! right-hand side is multiplied by `g = sigma / sigma_eff >= 1`; steady states are unchanged.
//!
//! Relaxation lengths (MF 5.2): `sigma_kappa = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) R0 / Fz0'` and
//! `sigma_alpha = PTY1 sin(2 atan(Fz / (PTY2 Fz0'))) R0`.
//!
//! # Integration
//!
//! One step is backward Euler with `g` frozen at the old state, which is linear in the new state:
//!
//! ```text
//! u1 = (u0 - dt g Vsx) / (1 + dt g |Vx| / sigma_kappa)
//! ```
//!
//! stable for any `dt` and well defined at `Vx = 0`, where the equation degenerates into
//! `du/dt = -g Vsx` (the carcass winds up as the contact patch is moved).
//!
//! # Low speed
//!
//! Below [`LOW_SPEED_THRESHOLD_MPS`] three things fade in, all with the weight
//! `w = (1 + cos(pi |Vx| / V_low)) / 2` (1 at standstill, 0 from `V_low` up):
//!
//! 1. *Damping.* At `Vx = 0` the `|Vx|/sigma` term, the model's only damping, vanishes, and the
//!    carcass spring together with the wheel inertia (or the vehicle mass, sideways) is an
//!    undamped oscillator of 10-20 Hz: a parked car would buzz. As in the book's low-speed
//!    treatment a viscous term is added, but here it acts on the carcass deflection rate,
//!    `u_eff = u + w T_x du/dt`, i.e. a damper `c T_x` parallel to the carcass spring
//!    `c = C_Fkappa / sigma_kappa`. Acting on du/dt (instead of on Vsx) leaves every steady state
//!    untouched. With `c` the carcass stiffness and `m` the mass it works against, the damping
//!    ratio is `T sqrt(c/m) / 2`. `T_x` = [`DAMPING_TIME_X_S`] gives 1.2 for a car wheel
//!    (J = 1.2 kg m^2, Re = 0.3 m, so m = J/Re^2 = 13 kg, c = 116 kN/m for the default tyre);
//!    `T_y` = [`DAMPING_TIME_Y_S`] gives 1.1 for a 400 kg corner mass sideways (c = 85 kN/m),
//!    still 0.9 at 600 kg. Overdamping only slows the settling; underdamping would ring.
//! 2. *Wind-up limit.* At `Vx = 0` nothing bounds `u`: a wheel spinning on the spot would wind the
//!    carcass up by metres, and once the car moves the tyre would keep pushing for seconds while
//!    it unwinds; a wheel locked down to a stop would keep the whole sliding force as stored
//!    deflection and throw the car back. The real contact patch slides once the carcass force
//!    reaches the friction limit, so at standstill the deflection is capped where the carcass
//!    spring `c = K/sigma` (K = Kx or |Ky|) reaches it: `|u| <= mu_x Fz / c`, i.e. a practical
//!    slip of `mu_x Fz / Kx` (0.056 for the default tyre at Fz0, about 4 cm; the force there is
//!    77 % of the peak), and likewise `|tan alpha'| <= |mu_y Fz / Ky|` (0.086). From `V_low` up
//!    the cap widens to [`MAX_SLIP`], the +-1.5 slip range MF-Tyre files are fitted for. Where the
//!    cap is active the deflection no longer depends on the wheel speed.
//! 3. *Shifts.* The Magic Formula offsets (conicity, ply steer, rolling-resistance-like SHx) belong
//!    to a rolling tyre; they are scaled by `1 - w` (see
//!    [`super::magic_formula::combined_forces_scaled`]), so a tyre at rest with no deflection
//!    transmits exactly nothing.

use serde::{Deserialize, Serialize};

use super::coefficients::MfCoefficients;
use super::magic_formula::{
    friction_limited_slips, load_change, nominal_load_n, pure_slip_slope_ratios,
};

/// Speed below which the low-speed damping, wind-up limit and shift fade act, m/s.
pub const LOW_SPEED_THRESHOLD_MPS: f64 = 5.0;
/// Longitudinal carcass damping at standstill, as a time constant of the carcass spring, s.
pub const DAMPING_TIME_X_S: f64 = 0.025;
/// Lateral carcass damping at standstill, as a time constant of the carcass spring, s.
pub const DAMPING_TIME_Y_S: f64 = 0.15;
/// Largest practical slip (|kappa'| and |tan alpha'|) the deflection may hold from
/// [`LOW_SPEED_THRESHOLD_MPS`] up.
pub const MAX_SLIP: f64 = 1.5;
/// Floor of the slope ratio in the slip-dependent relaxation length (see the module
/// documentation): past the peak the effective relaxation length is this fraction of sigma.
pub const MIN_SLOPE_RATIO: f64 = 0.05;
/// Shortest relaxation length used, m; the MF 5.2 formulas go to zero with the load.
pub const MIN_RELAXATION_LENGTH_M: f64 = 0.01;

/// Carcass deflection of the contact point relative to the rim, per wheel.
///
/// `deflection_x_m` ("u") is positive forward and `deflection_y_m` ("v") positive to the left:
/// each points the way the force it produces points. Strictly these are the linear-equivalent
/// deflections `u = sigma_kappa kappa'`, `v = -sigma_alpha tan(alpha')`; near and past the peak of
/// the curve they exceed the physical carcass deflection `F / c`. Start a wheel from
/// `TireState::default()`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TireState {
    /// Longitudinal deflection u, m.
    pub deflection_x_m: f64,
    /// Lateral deflection v, m.
    pub deflection_y_m: f64,
}

/// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)` at load `fz_n`, never shorter than
/// [`MIN_RELAXATION_LENGTH_M`] (so also at `fz_n <= 0`).
pub fn relaxation_lengths_m(c: &MfCoefficients, fz_n: f64) -> (f64, f64) {
    let fz = if fz_n.is_finite() { fz_n.max(0.0) } else { 0.0 };
    let fz0 = nominal_load_n(c);
    let dfz = load_change(c, fz);
    let r0 = c.unloaded_radius_m;
    let sigma_kappa = fz * (c.ptx1 + c.ptx2 * dfz) * (-c.ptx3 * dfz).exp() * r0 / fz0;
    let pty2_fz0 = c.pty2 * fz0;
    let sigma_alpha = if pty2_fz0 != 0.0 {
        c.pty1 * (2.0 * (fz / pty2_fz0).atan()).sin() * r0
    } else {
        // PTY2 = 0 is the limit "maximum at zero load": sin(2 atan(inf)) = 0.
        0.0
    };
    (floor_length(sigma_kappa), floor_length(sigma_alpha))
}

fn floor_length(sigma_m: f64) -> f64 {
    if sigma_m.is_finite() {
        sigma_m.abs().max(MIN_RELAXATION_LENGTH_M)
    } else {
        MIN_RELAXATION_LENGTH_M
    }
}

/// Low-speed weight: 1 at standstill, 0 from [`LOW_SPEED_THRESHOLD_MPS`] up, smooth in between.
pub fn low_speed_weight(vx_mps: f64) -> f64 {
    let speed = vx_mps.abs();
    if speed >= LOW_SPEED_THRESHOLD_MPS || !speed.is_finite() {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * speed / LOW_SPEED_THRESHOLD_MPS).cos())
    }
}

/// Kinematic inputs of one slip step (contact-point velocity in the wheel frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SlipKinematics {
    /// Contact-point velocity along the wheel heading, m/s.
    pub vx_mps: f64,
    /// Contact-point velocity to the wheel's left, m/s.
    pub vy_mps: f64,
    /// Wheel spin, rad/s, positive when rolling forward.
    pub omega_radps: f64,
    /// Effective rolling radius Re, m.
    pub effective_radius_m: f64,
}

/// Result of one backward-Euler step of the deflections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SlipStep {
    /// Deflections after the step.
    pub next: TireState,
    /// Practical slip ratio fed to the Magic Formula (includes the damping term).
    pub kappa: f64,
    /// Practical slip angle fed to the Magic Formula (ISO sign, includes the damping term), rad.
    pub alpha_rad: f64,
    /// d kappa / d omega of this step at fixed old state, per rad/s.
    pub dkappa_domega: f64,
    /// Scale for the Magic Formula shifts, `1 - w`.
    pub shift_scale: f64,
}

/// Deflection after one backward-Euler step of `du/dt = g (-slip_velocity - speed u / sigma)`,
/// the rate of change it implies, and the derivatives of both with respect to `slip_velocity`.
struct AxisStep {
    next_m: f64,
    rate_mps: f64,
    dnext_dslip: f64,
    drate_dslip: f64,
}

/// One axis of the deflection update. `speedup` is `g = sigma / sigma_eff >= 1` (see the module
/// documentation), `limit_m` the largest deflection the contact patch can hold.
fn axis_step(
    deflection_m: f64,
    slip_velocity_mps: f64,
    speed_mps: f64,
    sigma_m: f64,
    speedup: f64,
    dt_s: f64,
    limit_m: f64,
) -> AxisStep {
    let lag = 1.0 + dt_s * speedup * speed_mps / sigma_m;
    let unclamped = (deflection_m - dt_s * speedup * slip_velocity_mps) / lag;
    if unclamped.abs() <= limit_m {
        // (u1 - u0)/dt written out, so that dt = 0 gives the instantaneous rate.
        let rate = speedup * (-slip_velocity_mps - speed_mps * deflection_m / sigma_m) / lag;
        AxisStep {
            next_m: unclamped,
            rate_mps: rate,
            dnext_dslip: -dt_s * speedup / lag,
            drate_dslip: -speedup / lag,
        }
    } else {
        // The contact patch slides: the deflection sits at the limit and does not move with the
        // slip velocity, so there is no deflection rate to damp either.
        AxisStep {
            next_m: limit_m.copysign(unclamped),
            rate_mps: 0.0,
            dnext_dslip: 0.0,
            drate_dslip: 0.0,
        }
    }
}

/// `g = 1 / max(slope ratio, MIN_SLOPE_RATIO)`.
fn speedup(slope_ratio: f64) -> f64 {
    if slope_ratio.is_finite() {
        1.0 / slope_ratio.max(MIN_SLOPE_RATIO)
    } else {
        1.0 / MIN_SLOPE_RATIO
    }
}

/// Advances the deflections by `dt_s` (clamped to >= 0; 0 gives the forces of the current
/// state) and returns the practical slips for the Magic Formula.
pub(crate) fn step(
    c: &MfCoefficients,
    state: &TireState,
    fz_n: f64,
    k: &SlipKinematics,
    dt_s: f64,
) -> SlipStep {
    let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
    let (sigma_kappa, sigma_alpha) = relaxation_lengths_m(c, fz_n);
    let speed = k.vx_mps.abs();
    let w = low_speed_weight(k.vx_mps);
    let shift_scale = 1.0 - w;
    let (hold_x, hold_y) = friction_limited_slips(c, fz_n);
    let limit =
        |hold: Option<f64>| hold.unwrap_or(MAX_SLIP).min(MAX_SLIP) * w + MAX_SLIP * (1.0 - w);
    let (limit_x, limit_y) = (limit(hold_x), limit(hold_y));

    // The slope is taken at the old state so the step stays linear in the new one (and in
    // omega), which keeps backward Euler unconditionally stable and dfx_domega exact.
    let (slope_x, slope_y) = pure_slip_slope_ratios(
        c,
        fz_n,
        state.deflection_x_m / sigma_kappa,
        (-state.deflection_y_m / sigma_alpha).atan(),
        shift_scale,
    );

    let vsx = k.vx_mps - k.omega_radps * k.effective_radius_m;
    let vsy = k.vy_mps;

    // A state outside the limit (the load, hence sigma, just fell) is pulled back to it at once.
    let x = axis_step(
        state.deflection_x_m,
        vsx,
        speed,
        sigma_kappa,
        speedup(slope_x),
        dt,
        limit_x * sigma_kappa,
    );
    let y = axis_step(
        state.deflection_y_m,
        vsy,
        speed,
        sigma_alpha,
        speedup(slope_y),
        dt,
        limit_y * sigma_alpha,
    );

    let u_eff = x.next_m + w * DAMPING_TIME_X_S * x.rate_mps;
    let v_eff = y.next_m + w * DAMPING_TIME_Y_S * y.rate_mps;

    // Vsx = vx - omega Re, so d/d omega = -Re d/d Vsx.
    let du_eff_dvsx = x.dnext_dslip + w * DAMPING_TIME_X_S * x.drate_dslip;
    let dkappa_domega = -du_eff_dvsx * k.effective_radius_m / sigma_kappa;

    SlipStep {
        next: TireState {
            deflection_x_m: x.next_m,
            deflection_y_m: y.next_m,
        },
        kappa: u_eff / sigma_kappa,
        alpha_rad: (-v_eff / sigma_alpha).atan(),
        dkappa_domega,
        shift_scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin(vx: f64, vy: f64, omega: f64) -> SlipKinematics {
        SlipKinematics {
            vx_mps: vx,
            vy_mps: vy,
            omega_radps: omega,
            effective_radius_m: 0.3,
        }
    }

    #[test]
    fn relaxation_lengths_are_finite_and_floored() {
        let c = MfCoefficients::default();
        for fz in [
            -10.0,
            0.0,
            1e-6,
            50.0,
            400.0,
            4000.0,
            8000.0,
            20_000.0,
            f64::NAN,
        ] {
            let (sk, sa) = relaxation_lengths_m(&c, fz);
            assert!(sk.is_finite() && sa.is_finite());
            assert!(
                sk >= MIN_RELAXATION_LENGTH_M && sa >= MIN_RELAXATION_LENGTH_M,
                "Fz {fz}: {sk} {sa}"
            );
        }
        // Both grow with load over the normal range.
        let (sk1, sa1) = relaxation_lengths_m(&c, 2000.0);
        let (sk2, sa2) = relaxation_lengths_m(&c, 4000.0);
        assert!(sk1 < sk2 && sa1 < sa2);
    }

    #[test]
    fn low_speed_weight_shape() {
        assert_eq!(low_speed_weight(0.0), 1.0);
        assert!((low_speed_weight(2.5) - 0.5).abs() < 1e-12);
        assert!((low_speed_weight(-2.5) - 0.5).abs() < 1e-12);
        assert_eq!(low_speed_weight(5.0), 0.0);
        assert_eq!(low_speed_weight(30.0), 0.0);
    }

    #[test]
    fn backward_euler_matches_closed_form_and_derivative() {
        let c = MfCoefficients::default();
        let (sk, sa) = relaxation_lengths_m(&c, 4000.0);
        let state = TireState {
            deflection_x_m: 0.01,
            deflection_y_m: -0.02,
        };
        let dt = 0.01;
        let s = step(&c, &state, 4000.0, &kin(20.0, 0.5, 70.0), dt);
        let (slope_x, _) = pure_slip_slope_ratios(&c, 4000.0, 0.01 / sk, (0.02 / sa).atan(), 1.0);
        let g = 1.0 / slope_x;
        // kappa' = 0.0135 is still nearly linear: sigma_eff is 5 % shorter than sigma.
        assert!(g > 1.0 && g < 1.1, "g = {g}");
        let vsx = 20.0 - 70.0 * 0.3;
        let expected_u = (0.01 - dt * g * vsx) / (1.0 + dt * g * 20.0 / sk);
        assert!((s.next.deflection_x_m - expected_u).abs() < 1e-15);
        assert_eq!(s.kappa, expected_u / sk); // no damping at 20 m/s
        // d kappa / d omega = dt g Re / (sigma (1 + dt g |Vx| / sigma)).
        let expected_d = dt * g * 0.3 / (sk * (1.0 + dt * g * 20.0 / sk));
        assert!((s.dkappa_domega - expected_d).abs() < 1e-12);
    }

    #[test]
    fn relaxation_length_shrinks_past_the_peak() {
        let c = MfCoefficients::default();
        let (sk, _) = relaxation_lengths_m(&c, 4000.0);
        // Locked wheel at 20 m/s, starting from the linear range vs from deep in the slide: from
        // the slide the state moves 1/MIN_SLOPE_RATIO = 20 times faster.
        let lin = step(
            &c,
            &TireState {
                deflection_x_m: -0.01 * sk,
                ..Default::default()
            },
            4000.0,
            &kin(20.0, 0.0, 0.0),
            1e-3,
        );
        let slid = step(
            &c,
            &TireState {
                deflection_x_m: -0.8 * sk,
                ..Default::default()
            },
            4000.0,
            &kin(20.0, 0.0, 0.0),
            1e-3,
        );
        // Past the peak the slope ratio is negative, so g = 1/MIN_SLOPE_RATIO = 20; near zero
        // slip g is about 1. Closed form: u1 = (u0 - dt g Vsx) / (1 + dt g |Vx| / sigma), Vsx = 20.
        let closed = |u0: f64, g: f64| (u0 - 1e-3 * g * 20.0) / (1.0 + 1e-3 * g * 20.0 / sk);
        assert!((slid.next.deflection_x_m - closed(-0.8 * sk, 20.0)).abs() < 1e-15);
        let (slope, _) = pure_slip_slope_ratios(&c, 4000.0, -0.01, 0.0, 1.0);
        assert!(slope > 0.95, "{slope}");
        assert!((lin.next.deflection_x_m - closed(-0.01 * sk, 1.0 / slope)).abs() < 1e-15);
        // The slid state moves 13 times as far per step toward the kinematic slip of -1.
        let moved = |s: &SlipStep, u0: f64| (s.next.deflection_x_m - u0) / (-sk - u0);
        let ratio = moved(&slid, -0.8 * sk) / moved(&lin, -0.01 * sk);
        assert!(ratio > 12.0 && ratio < 14.0, "ratio {ratio}");
    }

    #[test]
    fn wind_up_is_capped_at_standstill() {
        let c = MfCoefficients::default();
        let (sk, sa) = relaxation_lengths_m(&c, 4000.0);
        let mut state = TireState::default();
        // Spinning on the spot and being pushed sideways for 2 s.
        for _ in 0..2000 {
            state = step(&c, &state, 4000.0, &kin(0.0, 0.3, 30.0), 1e-3).next;
        }
        // Capped where the carcass spring force equals mu Fz: 0.056 sigma_kappa = 4.2 cm, and
        // 0.086 sigma_alpha = 4.6 cm sideways.
        let (hold_x, hold_y) = friction_limited_slips(&c, 4000.0);
        assert!((state.deflection_x_m - hold_x.unwrap() * sk).abs() < 1e-12);
        assert!((state.deflection_y_m + hold_y.unwrap() * sa).abs() < 1e-12);
        assert!((state.deflection_x_m - 0.0417).abs() < 1e-3, "{state:?}");
        assert!((state.deflection_y_m + 0.0464).abs() < 1e-3, "{state:?}");
        let s = step(&c, &state, 4000.0, &kin(0.0, 0.3, 30.0), 1e-3);
        assert_eq!(s.dkappa_domega, 0.0);
    }
}
