//! Transient slip: MF 5.2's first-order contact-point relaxation, with the least added at
//! standstill that keeps a parked or slowly moving wheel well behaved.
//!
//! # Model (MF-Tyre 5.2 / PAC2002)
//!
//! The contact point is tied to the rim by a longitudinal and a lateral carcass spring with
//! deflections `u` and `v` ([`TireState`]): the single-contact-point transient model of Pacejka,
//! *Tyre and Vehicle Dynamics*, 2nd ed. (2006), section 7.2 (the "linear" model with load-
//! dependent relaxation lengths), in the form of the MF-Tyre 5.2 equation manual (TNO, 2001) and
//! MSC Adams' PAC2002 documentation, whose first-order model goes back to Besselink's thesis
//! (*Shimmy of aircraft main landing gears*, TU Delft, 2000, ch. 4). With the slip velocities
//! `Vsx = Vx - omega*Re`, `Vsy = Vy` of the contact point:
//!
//! ```text
//! du/dt + |Vx| / sigma_kappa * u = -Vsx        kappa'      = u / sigma_kappa
//! dv/dt + |Vx| / sigma_alpha * v = -Vsy        tan(alpha') = -v / sigma_alpha
//! ```
//!
//! and the Magic Formula is evaluated at the practical slips kappa', alpha' (and the camber).
//! The relaxation lengths depend on load and camber only, never on the slip:
//!
//! ```text
//! sigma_kappa = Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) (R0 / Fz0') LSGKP
//! sigma_alpha = PTY1 sin(2 atan(Fz / (PTY2 Fz0'))) (1 - PKY3 |gamma|) R0 LFZO LSGAL
//! ```
//!
//! with `Fz0' = FNOMIN LFZO`, `dfz = (Fz - Fz0') / Fz0'`. These are the forms of the MF-Tyre 5.2
//! manual and the Adams PAC2002 text as I know them (I could not open either here); the only
//! public implementation at hand, Chrono's `ChPac02Tire::CalcSigmaK` / `CalcSigmaA` (commit
//! 7689fbc02d), has the same factors except `exp(+PTX3 dfz)`. The minus sign is kept: with the
//! positive PTX3 of every PAC2002 file it makes sigma_kappa grow less than linearly with load,
//! as measured relaxation lengths do. In steady state `u = -sigma_kappa
//! Vsx/|Vx|`, so kappa' equals the kinematic slip `-Vsx/|Vx|`, and alpha' equals
//! `atan(Vsy/|Vx|)`: the steady state is exactly the steady Magic Formula. `u` and `v` point the
//! way the force they produce points (forward, left). The book writes `tan(alpha') =
//! v/sigma_alpha` for its own (adapted SAE) slip angle, which is the negative of the ISO angle
//! used here; the deflection `v` is the same.
//!
//! What this linear model does *not* have is a relaxation length that shrinks with the slip
//! level (Pacejka's nonlinear variant, section 7.2.2ff, and MF-Tyre 6's carcass-stiffness form):
//! after heavy wheelspin or a locked wheel the stored practical slip unwinds with the time
//! constant `sigma/|Vx|` like any other, so the force lets go later than on a real tire. That
//! is MF 5.2's behaviour and is kept; an earlier version of this module divided sigma by the
//! local slope of the curve (up to 20 times) and so was not MF 5.2.
//!
//! # Integration
//!
//! Backward Euler per step, which is linear in the new state:
//!
//! ```text
//! u1 = (u0 - dt Vsx) / (1 + dt |Vx| / sigma_kappa)
//! ```
//!
//! stable for any `dt`, first-order accurate, and well defined at `Vx = 0`, where the equation
//! degenerates into `du/dt = -Vsx` (the carcass winds up as the contact patch is moved).
//!
//! # Below VXLOW: what is added, exactly
//!
//! From `VXLOW` up ([`low_speed_threshold_mps`]: the file's `VXLOW`, else
//! [`DEFAULT_VXLOW_MPS`] = 1 m/s) the model is the one above and nothing else. Below it three
//! things fade in, all with the weight `w = (1 + cos(pi |Vx| / VXLOW)) / 2` (1 at standstill, 0 at
//! and above `VXLOW`), the cosine blend of the low-speed damping `k_Vlow = 0.5 k_Vlow0 (1 +
//! cos(pi |Vx| / V_low))` in Pacejka's book and MF-Tyre (as I remember them; I could not open
//! either here to check the section):
//!
//! 1. *Damping.* At `Vx = 0` the `|Vx|/sigma` term, the model's only damping, vanishes, and the
//!    carcass spring together with the wheel inertia (or the vehicle mass, sideways) is an
//!    undamped oscillator of 10-20 Hz: a parked car would buzz. MF-Tyre adds a viscous term on
//!    the slip velocity; here it acts on the carcass deflection rate instead, `u_eff = u + w T_x
//!    du/dt` (a damper `c T_x` parallel to the carcass spring `c = C_Fkappa / sigma_kappa`),
//!    which leaves every steady state untouched. With `m` the mass the spring works against the
//!    damping ratio is `T sqrt(c/m) / 2`: `T_x` = [`DAMPING_TIME_X_S`] gives 1.2 for a car wheel
//!    (J = 1.2 kg m^2, Re = 0.3 m, so m = J/Re^2 = 13 kg, c = 116 kN/m for the default tire);
//!    `T_y` = [`DAMPING_TIME_Y_S`] gives 1.1 for a 400 kg corner mass sideways (c = 85 kN/m),
//!    still 0.9 at 600 kg. Overdamping only slows the settling; underdamping would ring.
//! 2. *Wind-up cap.* At `Vx = 0` nothing bounds `u`: a wheel spinning on the spot would wind the
//!    carcass up by metres, and once the car moves the tire would keep pushing for seconds while
//!    it unwinds. The real contact patch slides once the carcass force reaches the friction
//!    limit, so the deflection is capped where the carcass spring `c = K/sigma` (K = Kx or |Ky|)
//!    reaches it: `|u| <= mu_x Fz / c / w`, i.e. at standstill a practical slip of `mu_x Fz / Kx`
//!    (0.056 for the default tire at Fz0, about 4 cm; the force there is 77 % of the peak), and
//!    likewise `|tan alpha'| <= |mu_y Fz / Ky| / w` (0.086). The `1/w` widens the cap to
//!    infinity at `VXLOW`, so nothing is capped from there up. Where the cap acts the deflection
//!    does not depend on the wheel speed.
//! 3. *Shifts.* The Magic Formula offsets (conicity, ply steer, the camber thrust, the SHx offset)
//!    belong to a rolling tire; they are scaled by `1 - w` (see
//!    [`super::magic_formula::combined_forces_scaled`]), so a tire at rest with no deflection
//!    transmits exactly nothing.
//!
//! At every speed the relaxation lengths are floored at [`MIN_RELAXATION_LENGTH_M`] (the MF
//! formulas go to zero with the load; for the default tire the floor acts below about 60 N).

use serde::{Deserialize, Serialize};

use super::coefficients::MfCoefficients;
#[cfg(test)]
use super::magic_formula::friction_limited_slips;
use super::magic_formula::{LoadPoint, RoadFriction, friction_limited_slips_at, sin_2atan};

/// `VXLOW` when the coefficients have none, m/s: the value of every PAC2002 file at hand (the
/// five in Chrono's data, including Sedan_Pac02Tire.tir whose relaxation coefficients the
/// default set uses) and of MF-Tyre's own templates. Files use 0.5..5 m/s; it must exceed the
/// creep speeds at which a car stands, and should be far below normal driving speeds.
pub const DEFAULT_VXLOW_MPS: f64 = 1.0;
/// Longitudinal carcass damping at standstill, as a time constant of the carcass spring, s.
pub const DAMPING_TIME_X_S: f64 = 0.025;
/// Lateral carcass damping at standstill, as a time constant of the carcass spring, s.
pub const DAMPING_TIME_Y_S: f64 = 0.15;
/// Shortest relaxation length used, m; the MF 5.2 formulas go to zero with the load.
pub const MIN_RELAXATION_LENGTH_M: f64 = 0.01;

/// Carcass deflection of the contact point relative to the rim, per wheel.
///
/// `deflection_x_m` ("u") is positive forward and `deflection_y_m` ("v") positive to the left:
/// each points the way the force it produces points. They are the linear-model deflections
/// `u = sigma_kappa kappa'`, `v = -sigma_alpha tan(alpha')`; near and past the peak of the curve
/// they exceed the physical carcass deflection `F / c`. Start a wheel from
/// `TireState::default()`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TireState {
    /// Longitudinal deflection u, m.
    pub deflection_x_m: f64,
    /// Lateral deflection v, m.
    pub deflection_y_m: f64,
}

/// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)` at load `fz_n` and zero camber;
/// see [`relaxation_lengths_cambered_m`].
pub fn relaxation_lengths_m(c: &MfCoefficients, fz_n: f64) -> (f64, f64) {
    relaxation_lengths_cambered_m(c, fz_n, 0.0)
}

/// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)` at load `fz_n` and camber
/// `gamma_rad` (the formulas of the module documentation), never shorter than
/// [`MIN_RELAXATION_LENGTH_M`] (so also at `fz_n <= 0`).
pub fn relaxation_lengths_cambered_m(c: &MfCoefficients, fz_n: f64, gamma_rad: f64) -> (f64, f64) {
    let fz = if fz_n.is_finite() { fz_n.max(0.0) } else { 0.0 };
    let gamma = if gamma_rad.is_finite() {
        gamma_rad
    } else {
        0.0
    };
    relaxation_lengths_at(c, &LoadPoint::new(c, fz), gamma)
}

/// [`relaxation_lengths_cambered_m`] at a load point worked out already, whose load is finite
/// and not negative, and a finite camber: the same numbers bit for bit.
#[inline(always)]
fn relaxation_lengths_at(c: &MfCoefficients, load: &LoadPoint, gamma: f64) -> (f64, f64) {
    let (fz, fz0, dfz) = (load.fz_n, load.fz0_n, load.dfz);
    let r0 = c.unloaded_radius_m;
    let sigma_kappa = fz * (c.ptx1 + c.ptx2 * dfz) * (-c.ptx3 * dfz).exp() * r0 / fz0 * c.lsgkp;
    let pty2_fz0 = c.pty2 * fz0;
    let sigma_alpha = if pty2_fz0 != 0.0 {
        c.pty1 * sin_2atan(fz / pty2_fz0) * (1.0 - c.pky3 * gamma.abs()) * r0 * c.lfzo * c.lsgal
    } else {
        // PTY2 = 0 is the limit "maximum at zero load": sin(2 atan(inf)) = 0.
        0.0
    };
    (floor_length(sigma_kappa), floor_length(sigma_alpha))
}

pub(super) fn floor_length(sigma_m: f64) -> f64 {
    if sigma_m.is_finite() {
        sigma_m.abs().max(MIN_RELAXATION_LENGTH_M)
    } else {
        MIN_RELAXATION_LENGTH_M
    }
}

/// The speed below which the low-speed additions act, m/s: the coefficients' `VXLOW` when it is
/// a positive finite number, else [`DEFAULT_VXLOW_MPS`].
pub fn low_speed_threshold_mps(c: &MfCoefficients) -> f64 {
    c.vxlow_mps
        .filter(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(DEFAULT_VXLOW_MPS)
}

/// Low-speed weight: 1 at standstill, 0 from `vxlow_mps` up, smooth (cosine) in between.
pub fn low_speed_weight(vx_mps: f64, vxlow_mps: f64) -> f64 {
    let speed = vx_mps.abs();
    if speed >= vxlow_mps || !speed.is_finite() {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * speed / vxlow_mps).cos())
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
    /// Camber (inclination) angle, rad, ISO (see `ContactInput::camber_rad`).
    pub camber_rad: f64,
}

/// Result of one backward-Euler step of the deflections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SlipStep {
    /// Deflections after the step.
    pub next: TireState,
    /// Practical slip ratio fed to the Magic Formula (with the low-speed damping term).
    pub kappa: f64,
    /// Practical slip angle fed to the Magic Formula (ISO sign, with the damping term), rad.
    pub alpha_rad: f64,
    /// d kappa / d omega of this step at fixed old state, per rad/s.
    pub dkappa_domega: f64,
    /// Scale for the Magic Formula shifts, `1 - w`.
    pub shift_scale: f64,
}

/// Deflection after one backward-Euler step of `du/dt = -slip_velocity - speed u / sigma` and
/// the rate of change it implies. (Their derivatives with respect to `slip_velocity`, `-dt /
/// lag` and `-1 / lag` inside the limit and 0 at it, are needed only for the longitudinal axis,
/// whose step [`SpinFree::at_spin`] writes out with its spin-free terms hoisted.)
struct AxisStep {
    next_m: f64,
    rate_mps: f64,
}

/// One axis of the deflection update; `limit_m` is the largest deflection the contact patch can
/// hold (infinite from VXLOW up).
fn axis_step(
    deflection_m: f64,
    slip_velocity_mps: f64,
    speed_mps: f64,
    sigma_m: f64,
    dt_s: f64,
    limit_m: f64,
) -> AxisStep {
    let lag = 1.0 + dt_s * speed_mps / sigma_m;
    let unclamped = (deflection_m - dt_s * slip_velocity_mps) / lag;
    if unclamped.abs() <= limit_m {
        // (u1 - u0)/dt written out, so that dt = 0 gives the instantaneous rate.
        let rate = (-slip_velocity_mps - speed_mps * deflection_m / sigma_m) / lag;
        AxisStep {
            next_m: unclamped,
            rate_mps: rate,
        }
    } else {
        // The contact patch slides: the deflection sits at the limit and does not move with the
        // slip velocity, so there is no deflection rate to damp either.
        AxisStep {
            next_m: limit_m.copysign(unclamped),
            rate_mps: 0.0,
        }
    }
}

/// Advances the deflections by `dt_s` (clamped to >= 0; 0 gives the forces of the current
/// state) and returns the practical slips for the Magic Formula. The tick uses its two halves,
/// [`SpinFree`], directly; this whole is what the slip tests step.
#[cfg(test)]
pub(crate) fn step(
    c: &MfCoefficients,
    state: &TireState,
    fz_n: f64,
    k: &SlipKinematics,
    dt_s: f64,
) -> SlipStep {
    SpinFree::new(c, state, fz_n, k, dt_s).at_spin(k.omega_radps)
}

/// The part of one slip [`step`] that does not depend on the wheel spin: the relaxation
/// lengths, the low-speed weight, the caps, the whole lateral axis (the slip angle) and of the
/// longitudinal axis every term of `axis_step` that does not involve the slip velocity (the
/// lag, the relaxation term of the rate, the limit, the damping factor and dkappa/domega on
/// either side of the cap). The driveline asks for the slips of one wheel at two spins a tick
/// (its prediction, then the commit with the new spin); this is worked out once for both.
/// [`Self::at_spin`] gives [`step`] bit for bit (that function is this one): each hoisted term
/// is a whole sub-expression of `axis_step`, evaluated in the same order on the same operands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct SpinFree {
    dt_s: f64,
    vx_mps: f64,
    effective_radius_m: f64,
    sigma_kappa_m: f64,
    /// `1 + dt |Vx| / sigma_kappa`, the backward-Euler lag of the longitudinal axis.
    lag_x: f64,
    /// `|Vx| u0 / sigma_kappa`, m/s: the relaxation part of the deflection rate.
    relaxing_x_mps: f64,
    /// The largest longitudinal deflection the patch holds, m (infinite from VXLOW up).
    limit_x_m: f64,
    /// `w T_x`, s: the low-speed damping time of the longitudinal axis (0 from VXLOW up).
    damping_x_s: f64,
    /// dkappa/domega while the deflection is inside its limit, per rad/s.
    dkappa_domega_free: f64,
    /// dkappa/domega while the deflection sits at its limit (the patch slides), per rad/s.
    dkappa_domega_held: f64,
    deflection_x_m: f64,
    next_y_m: f64,
    alpha_rad: f64,
    shift_scale: f64,
}

impl SpinFree {
    /// Everything of [`step`] but the longitudinal axis; `k.omega_radps` is not read.
    #[cfg(test)]
    pub(crate) fn new(
        c: &MfCoefficients,
        state: &TireState,
        fz_n: f64,
        k: &SlipKinematics,
        dt_s: f64,
    ) -> Self {
        // what `relaxation_lengths_cambered_m` makes of a load and a camber that are not usable
        let fz = if fz_n.is_finite() { fz_n.max(0.0) } else { 0.0 };
        let gamma = if k.camber_rad.is_finite() {
            k.camber_rad
        } else {
            0.0
        };
        let k = SlipKinematics {
            camber_rad: gamma,
            ..*k
        };
        Self::at_load(
            c,
            state,
            &LoadPoint::new(c, fz),
            RoadFriction::of(c, 1.0),
            &k,
            dt_s,
        )
    }

    /// [`Self::new`] at a load point worked out already (its load finite and not negative, the
    /// camber finite) on a road of these friction factors (they set the caps below VXLOW):
    /// the tick's own path. Inlined so that it is written where the prepared contact is kept.
    #[inline(always)]
    pub(crate) fn at_load(
        c: &MfCoefficients,
        state: &TireState,
        load: &LoadPoint,
        road: RoadFriction,
        k: &SlipKinematics,
        dt_s: f64,
    ) -> Self {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let (sigma_kappa, sigma_alpha) = relaxation_lengths_at(c, load, k.camber_rad);
        let speed = k.vx_mps.abs();
        let w = low_speed_weight(k.vx_mps, low_speed_threshold_mps(c));
        let shift_scale = 1.0 - w;
        // The cap in slip units, hold / w: the friction-limited slip at standstill, infinite
        // from VXLOW up (w = 0), where the model is MF 5.2 alone.
        // Needed only below VXLOW (w > 0); from VXLOW up the cap is infinite whatever the hold,
        // so the two pure-slip curves it takes are not evaluated there.
        let (hold_x, hold_y) = if w > 0.0 {
            friction_limited_slips_at(c, load, road)
        } else {
            (None, None)
        };
        let cap = |hold: Option<f64>| match hold {
            Some(h) if w > 0.0 => h / w,
            _ => f64::INFINITY,
        };
        let (limit_x, limit_y) = (cap(hold_x), cap(hold_y));
        let vsy = k.vy_mps;
        // A state outside the limit (the load, hence sigma, just fell) is pulled back to it at
        // once.
        let y = axis_step(
            state.deflection_y_m,
            vsy,
            speed,
            sigma_alpha,
            dt,
            limit_y * sigma_alpha,
        );
        // w = 0 from VXLOW up: v_eff = v exactly, no damping term.
        let v_eff = y.next_m + w * DAMPING_TIME_Y_S * y.rate_mps;
        // The spin-free terms of `axis_step` for the longitudinal axis, each as it writes them.
        let lag_x = 1.0 + dt * speed / sigma_kappa;
        let damping_x_s = w * DAMPING_TIME_X_S;
        // `at_spin`'s `-du_eff/dVsx Re / sigma_kappa` on each side of the cap, with `axis_step`'s
        // derivatives there: (-dt / lag, -1 / lag) inside, (0, 0) at the limit.
        let dkappa_domega = |dnext_dslip: f64, drate_dslip: f64| {
            let du_eff_dvsx = dnext_dslip + damping_x_s * drate_dslip;
            -du_eff_dvsx * k.effective_radius_m / sigma_kappa
        };
        Self {
            dt_s: dt,
            vx_mps: k.vx_mps,
            effective_radius_m: k.effective_radius_m,
            sigma_kappa_m: sigma_kappa,
            lag_x,
            relaxing_x_mps: speed * state.deflection_x_m / sigma_kappa,
            limit_x_m: limit_x * sigma_kappa,
            damping_x_s,
            dkappa_domega_free: dkappa_domega(-dt / lag_x, -1.0 / lag_x),
            dkappa_domega_held: dkappa_domega(0.0, 0.0),
            deflection_x_m: state.deflection_x_m,
            next_y_m: y.next_m,
            alpha_rad: (-v_eff / sigma_alpha).atan(),
            shift_scale,
        }
    }

    /// The practical slip angle (ISO sign), rad: the same at every spin.
    pub(crate) fn alpha_rad(&self) -> f64 {
        self.alpha_rad
    }

    /// The shift scale `1 - w`: the same at every spin.
    pub(crate) fn shift_scale(&self) -> f64 {
        self.shift_scale
    }

    /// The step at wheel spin `omega_radps`: `axis_step` of the longitudinal axis with its
    /// spin-free terms taken from `self`.
    #[inline]
    pub(crate) fn at_spin(&self, omega_radps: f64) -> SlipStep {
        let sigma_kappa = self.sigma_kappa_m;
        let vsx = self.vx_mps - omega_radps * self.effective_radius_m;
        let unclamped = (self.deflection_x_m - self.dt_s * vsx) / self.lag_x;
        let (next_m, rate_mps, dkappa_domega) = if unclamped.abs() <= self.limit_x_m {
            // (u1 - u0)/dt written out, so that dt = 0 gives the instantaneous rate.
            (
                unclamped,
                (-vsx - self.relaxing_x_mps) / self.lag_x,
                self.dkappa_domega_free,
            )
        } else {
            // The contact patch slides: the deflection sits at the limit.
            (
                self.limit_x_m.copysign(unclamped),
                0.0,
                self.dkappa_domega_held,
            )
        };
        // w = 0 from VXLOW up: u_eff = u exactly, no damping term.
        let u_eff = next_m + self.damping_x_s * rate_mps;
        SlipStep {
            next: TireState {
                deflection_x_m: next_m,
                deflection_y_m: self.next_y_m,
            },
            kappa: u_eff / sigma_kappa,
            alpha_rad: self.alpha_rad,
            dkappa_domega,
            shift_scale: self.shift_scale,
        }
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
            camber_rad: 0.0,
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
    fn relaxation_lengths_follow_the_mf52_formulas_in_load_and_camber() {
        // The formulas of the module documentation, written out again from the coefficients,
        // with scaling factors that are not 1 so each one is seen to act once.
        let c = MfCoefficients {
            lfzo: 1.1,
            lsgkp: 0.9,
            lsgal: 1.2,
            pky3: -0.4, // a camber factor large enough to see (the default's is -0.028)
            ..Default::default()
        };
        let fz0 = c.fnomin_n * c.lfzo;
        let r0 = c.unloaded_radius_m;
        for fz in [1500.0, 3000.0, 4400.0, 6000.0, 8000.0] {
            for gamma_deg in [0.0f64, 3.0, -3.0, 6.0] {
                let gamma = gamma_deg.to_radians();
                let dfz = (fz - fz0) / fz0;
                let sk =
                    fz * (c.ptx1 + c.ptx2 * dfz) * (-c.ptx3 * dfz).exp() * (r0 / fz0) * c.lsgkp;
                let sa = c.pty1
                    * (2.0 * (fz / (c.pty2 * fz0)).atan()).sin()
                    * (1.0 - c.pky3 * gamma.abs())
                    * r0
                    * c.lfzo
                    * c.lsgal;
                let (got_k, got_a) = relaxation_lengths_cambered_m(&c, fz, gamma);
                assert!((got_k - sk).abs() < 1e-12 * sk, "Fz {fz}: {got_k} vs {sk}");
                assert!(
                    (got_a - sa).abs() < 1e-12 * sa,
                    "Fz {fz} gamma {gamma_deg}: {got_a} vs {sa}"
                );
            }
        }
        // PKY3 < 0: camber lengthens sigma_alpha, by 1 + 0.4 * 6 deg = 4.2 % here; sigma_kappa
        // does not depend on camber.
        let (k0, a0) = relaxation_lengths_cambered_m(&c, 4000.0, 0.0);
        let (k6, a6) = relaxation_lengths_cambered_m(&c, 4000.0, 6f64.to_radians());
        assert_eq!(k0, k6);
        assert!((a6 / a0 - (1.0 + 0.4 * 6f64.to_radians())).abs() < 1e-12);
        // The default tire at Fz0 and its own PKY3 at 3 deg: 0.7405 m and 0.5396 * 1.0015 m.
        let d = MfCoefficients::default();
        let (sk, sa) = relaxation_lengths_cambered_m(&d, 4000.0, 3f64.to_radians());
        assert!(
            (sk - 0.7405).abs() < 1e-4 && (sa - 0.5404).abs() < 1e-4,
            "{sk} {sa}"
        );
    }

    #[test]
    fn low_speed_weight_shape() {
        assert_eq!(low_speed_weight(0.0, 1.0), 1.0);
        assert!((low_speed_weight(0.5, 1.0) - 0.5).abs() < 1e-12);
        assert!((low_speed_weight(-0.5, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(low_speed_weight(1.0, 1.0), 0.0);
        assert_eq!(low_speed_weight(30.0, 1.0), 0.0);
        // VXLOW from the coefficients when it is usable, else the default.
        let mut c = MfCoefficients::default();
        assert_eq!(low_speed_threshold_mps(&c), DEFAULT_VXLOW_MPS);
        c.vxlow_mps = Some(2.5);
        assert_eq!(low_speed_threshold_mps(&c), 2.5);
        for bad in [0.0, -1.0, f64::NAN] {
            c.vxlow_mps = Some(bad);
            assert_eq!(low_speed_threshold_mps(&c), DEFAULT_VXLOW_MPS);
        }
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
        let vsx = 20.0 - 70.0 * 0.3;
        let expected_u = (0.01 - dt * vsx) / (1.0 + dt * 20.0 / sk);
        let expected_v = (-0.02 - dt * 0.5) / (1.0 + dt * 20.0 / sa);
        assert_eq!(s.next.deflection_x_m, expected_u);
        assert_eq!(s.next.deflection_y_m, expected_v);
        assert_eq!(s.kappa, expected_u / sk); // no damping at 20 m/s
        assert_eq!(s.alpha_rad, (-expected_v / sa).atan());
        // d kappa / d omega = dt Re / (sigma (1 + dt |Vx| / sigma)).
        let expected_d = dt * 0.3 / (sk * (1.0 + dt * 20.0 / sk));
        assert!((s.dkappa_domega - expected_d).abs() < 1e-15);
    }

    /// Regression: the earlier model divided sigma by the local slope of the curve (up to 20
    /// times past the peak), so a state deep in the slide moved 13 times faster than MF 5.2's.
    #[test]
    fn the_relaxation_length_does_not_depend_on_the_slip_level() {
        let c = MfCoefficients::default();
        let (sk, sa) = relaxation_lengths_m(&c, 4000.0);
        let dt = 1e-3;
        // Locked wheel at 20 m/s (Vsx = 20) and a 30 deg sideways slide, starting from the linear
        // range or from deep in the slide: the same |Vx| / sigma either way.
        for (u0, v0) in [(-0.01 * sk, 0.01 * sa), (-0.8 * sk, 0.5 * sa)] {
            let s = step(
                &c,
                &TireState {
                    deflection_x_m: u0,
                    deflection_y_m: v0,
                },
                4000.0,
                &kin(20.0, 20.0 * 30f64.to_radians().tan(), 0.0),
                dt,
            );
            let vsy = 20.0 * 30f64.to_radians().tan();
            assert_eq!(
                s.next.deflection_x_m,
                (u0 - dt * 20.0) / (1.0 + dt * 20.0 / sk)
            );
            assert_eq!(
                s.next.deflection_y_m,
                (v0 - dt * vsy) / (1.0 + dt * 20.0 / sa)
            );
        }
    }

    /// Steps `v` at constant kinematics and returns tan(alpha') after `t_s`.
    fn tan_alpha_after(c: &MfCoefficients, fz: f64, vx: f64, vy: f64, t_s: f64, dt: f64) -> f64 {
        let mut state = TireState::default();
        let n = (t_s / dt).round() as usize;
        let mut s = step(c, &state, fz, &kin(vx, vy, vx / 0.3), 0.0);
        for _ in 0..n {
            s = step(c, &state, fz, &kin(vx, vy, vx / 0.3), dt);
            state = s.next;
        }
        s.alpha_rad.tan()
    }

    #[test]
    fn a_step_in_vy_relaxes_first_order_with_sigma_alpha_over_vx() {
        // 22 m/s, a 2 deg step of the slip angle: tan(alpha') = tan(2 deg) (1 - exp(-t Vx /
        // sigma_alpha)), so after one time constant sigma_alpha / Vx it is at 63.2 %. With dt =
        // 0.1 ms (245 steps per time constant) backward Euler is within 0.1 % of that.
        let c = MfCoefficients::default();
        let (vx, alpha) = (22.0, 2f64.to_radians());
        for fz in [2500.0, 4000.0, 6000.0] {
            let (_, sa) = relaxation_lengths_m(&c, fz);
            let tau = sa / vx;
            for (t, expected) in [
                (tau, 1.0 - (-1.0f64).exp()),
                (3.0 * tau, 1.0 - (-3.0f64).exp()),
            ] {
                let progress = tan_alpha_after(&c, fz, vx, vx * alpha.tan(), t, 1e-4) / alpha.tan();
                assert!(
                    (progress - expected).abs() < 2e-3,
                    "Fz {fz}: {progress} at t = {t} s, expected {expected}"
                );
            }
        }
    }

    #[test]
    fn halving_dt_converges_at_first_order() {
        let c = MfCoefficients::default();
        let (vx, alpha) = (22.0, 2f64.to_radians());
        let (_, sa) = relaxation_lengths_m(&c, 4000.0);
        let tau = sa / vx;
        let exact = alpha.tan() * (1.0 - (-1.0f64).exp());
        let errors: Vec<f64> = [4e-3, 2e-3, 1e-3, 5e-4]
            .iter()
            .map(|&dt| {
                // tau is not a multiple of dt: integrate to the nearest step and compare with the
                // exact value there.
                let n = (tau / dt).round();
                let exact_n = alpha.tan() * (1.0 - (-n * dt / tau).exp());
                tan_alpha_after(&c, 4000.0, vx, vx * alpha.tan(), n * dt, dt) - exact_n
            })
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!(
                (ratio - 2.0).abs() < 0.25,
                "error ratio {ratio}: {errors:?}"
            );
        }
        assert!(errors[3].abs() < 0.01 * exact, "{errors:?}");
    }

    #[test]
    fn from_vxlow_up_nothing_is_added() {
        // Just above VXLOW: a wheel spinning at twice the road speed winds up the full MF 5.2
        // deflection sigma_kappa * kappa (no cap), with no damping term and no shift fade.
        let c = MfCoefficients::default();
        let vx = 1.05 * DEFAULT_VXLOW_MPS;
        let (sk, _) = relaxation_lengths_m(&c, 4000.0);
        let mut state = TireState::default();
        let mut s = step(&c, &state, 4000.0, &kin(vx, 0.0, 2.0 * vx / 0.3), 0.0);
        for _ in 0..20_000 {
            s = step(&c, &state, 4000.0, &kin(vx, 0.0, 2.0 * vx / 0.3), 1e-3);
            state = s.next;
        }
        assert!((state.deflection_x_m - sk).abs() < 1e-6 * sk, "{state:?}");
        assert_eq!(s.kappa, state.deflection_x_m / sk);
        assert_eq!(s.shift_scale, 1.0);
        // Below it the cap holds, widening as 1/w: at 0.5 VXLOW (w = 0.5) it is twice the
        // friction-limited slip, 2 * 0.056.
        let mut state = TireState::default();
        for _ in 0..20_000 {
            state = step(&c, &state, 4000.0, &kin(0.5, 0.0, 1.0 / 0.3), 1e-3).next;
        }
        let (hold_x, _) = friction_limited_slips(&c, 4000.0);
        assert!(
            (state.deflection_x_m - 2.0 * hold_x.unwrap() * sk).abs() < 1e-9,
            "{state:?}"
        );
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
