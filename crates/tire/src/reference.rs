//! A frozen copy of the tyre contact as it was at commit c4ba6df (before the per-wheel work was
//! shared and hoisted), kept only for the tests: the optimised path of [`super::contact`] must
//! give these numbers bit for bit. The code is the original, moved here unchanged but for
//! visibility, the items nothing calls, and the contact API written as free functions; the
//! primitives the optimisation did not touch (the curve, the kernels, the small guards, the
//! slip step's types) are the live ones, imported.

use super::coefficients::MfCoefficients;
use super::contact::{ContactForces, ContactInput};
use super::magic_formula::MfForces;
// The pieces the optimisation left as they were are shared with the live code rather than
// copied: both paths evaluating them alike is what the comparison assumes anyway, and what it
// checks is how the live path hoists and shares the work around them.
use super::magic_formula::{
    Curve, TINY, clamped_shift_scale, cos_atan, has_load, kernel_argument, nonzero, normalised,
    sign, weighting_kernel,
};
pub(super) use super::magic_formula::{load_change, nominal_load_n, sin_2atan};
use super::slip::{
    DAMPING_TIME_X_S, DAMPING_TIME_Y_S, SlipKinematics, SlipStep, TireState, floor_length,
};
pub(super) use super::slip::{low_speed_threshold_mps, low_speed_weight};

/// Pure longitudinal slip curve, (4.E9)-(4.E18). `shift_scale` multiplies SHx and SVx
/// (1 for the plain Magic Formula; see [`combined_forces_scaled`]).
fn longitudinal_curve(
    c: &MfCoefficients,
    fz_n: f64,
    dfz: f64,
    kappa: f64,
    gamma_rad: f64,
    shift_scale: f64,
) -> Curve {
    LongitudinalShape::new(c, fz_n, dfz, gamma_rad, shift_scale).curve(kappa)
}

/// The pure longitudinal curve (4.E9)-(4.E18) with everything worked out that does not depend on
/// the slip: all of it but the sign of `kappa + SHx` in Ex (4.E14), through `PEX4`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LongitudinalShape {
    b: f64,
    c: f64,
    d: f64,
    /// Ex before its `(1 - PEX4 sgn(kappa_x))` factor, LEX and the cap at 1.
    e_unsigned: f64,
    pex4: f64,
    lex: f64,
    sh: f64,
    sv: f64,
}

impl LongitudinalShape {
    fn new(c: &MfCoefficients, fz_n: f64, dfz: f64, gamma_rad: f64, shift_scale: f64) -> Self {
        let sh = (c.phx1 + c.phx2 * dfz) * c.lhx * shift_scale; // (4.E17)
        let cx = c.pcx1 * c.lcx; // (4.E11)
        let mu_x = (c.pdx1 + c.pdx2 * dfz) * (1.0 - c.pdx3 * gamma_rad * gamma_rad) * c.lmux; // (4.E13)
        let dx = mu_x * fz_n; // (4.E12)
        let kx = fz_n * (c.pkx1 + c.pkx2 * dfz) * (c.pkx3 * dfz).exp() * c.lkx; // (4.E15)
        let bx = kx / nonzero(cx * dx); // (4.E16)
        let sv = fz_n * (c.pvx1 + c.pvx2 * dfz) * c.lvx * c.lmux * shift_scale; // (4.E18)
        Self {
            b: bx,
            c: cx,
            d: dx,
            e_unsigned: c.pex1 + c.pex2 * dfz + c.pex3 * dfz * dfz,
            pex4: c.pex4,
            lex: c.lex,
            sh,
            sv,
        }
    }

    /// The curve at slip `kappa` (which sets only the sign factor of Ex).
    fn curve(&self, kappa: f64) -> Curve {
        let kappa_x = kappa + self.sh; // (4.E10)
        // (4.E14); MF 5.2 requires Ex <= 1, beyond which the curve folds back on itself.
        let ex = (self.e_unsigned * (1.0 - self.pex4 * sign(kappa_x)) * self.lex).min(1.0);
        Curve {
            b: self.b,
            c: self.c,
            d: self.d,
            e: ex,
            sh: self.sh,
            sv: self.sv,
        }
    }
}

/// Pure lateral slip curve, (4.E19)-(4.E28), MF 5.2 camber terms. Returns the curve and the
/// cornering stiffness Ky.
fn lateral_curve(
    c: &MfCoefficients,
    fz_n: f64,
    dfz: f64,
    alpha_rad: f64,
    gamma_rad: f64,
    shift_scale: f64,
) -> (Curve, f64) {
    let fz0 = nominal_load_n(c);
    let sh = ((c.phy1 + c.phy2 * dfz) * c.lhy + c.phy3 * gamma_rad) * shift_scale; // (4.E27)
    let alpha_y = alpha_rad + sh; // (4.E20)
    let cy = c.pcy1 * c.lcy; // (4.E21)
    let mu_y = (c.pdy1 + c.pdy2 * dfz) * (1.0 - c.pdy3 * gamma_rad * gamma_rad) * c.lmuy; // (4.E23)
    let dy = mu_y * fz_n; // (4.E22)
    let ey =
        ((c.pey1 + c.pey2 * dfz) * (1.0 - (c.pey3 + c.pey4 * gamma_rad) * sign(alpha_y)) * c.ley)
            .min(1.0); // (4.E24)
    let ky = c.pky1
        * fz0
        * sin_2atan(fz_n / nonzero(c.pky2 * fz0))
        * (1.0 - c.pky3 * gamma_rad.abs())
        * c.lky; // (4.E25)
    let by = ky / nonzero(cy * dy); // (4.E26)
    let sv = fz_n
        * ((c.pvy1 + c.pvy2 * dfz) * c.lvy + (c.pvy3 + c.pvy4 * dfz) * gamma_rad)
        * c.lmuy
        * shift_scale; // (4.E28)
    (
        Curve {
            b: by,
            c: cy,
            d: dy,
            e: ey,
            sh,
            sv,
        },
        ky,
    )
}

/// `(weighting_kernel(b, c, e, x), d/db of it)`, the value the same bit for bit: with `v = B x -
/// E (B x - atan(B x))`, `d/db = -C sin(C atan v) / (1 + v^2) * x (1 - E + E / (1 + (B x)^2))`.
fn weighting_kernel_with_db(b: f64, c: f64, e: f64, x: f64) -> (f64, f64) {
    let bx = b * x;
    let v = kernel_argument(bx, e);
    let angle = c * v.atan();
    let dv_db = x * (1.0 - e + e / (1.0 + bx * bx));
    (angle.cos(), -c * angle.sin() / (1.0 + v * v) * dv_db)
}

/// The combined-slip formula at a fixed load, slip angle, camber and shift scale, with
/// everything worked out that does not depend on the slip ratio kappa: the longitudinal curve's
/// shape, the lateral curve and Fy0, the lateral weighting's shape and normaliser (4.E60) and
/// DVyk (4.E67). A tick asks for the forces at two slip ratios of one wheel at the same slip
/// angle (the driveline's prediction with its slope, [`Self::fx_and_slope`], then the commit),
/// so this part is done once.
/// [`Self::forces`] gives [`combined_forces_scaled`] bit for bit (that function is this one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct AtSlipAngle {
    /// Load, slip angle and camber are usable (else every force is 0).
    usable: bool,
    fz_n: f64,
    fx_shape: LongitudinalShape,
    // Gxa, (4.E51)-(4.E57), but its kappa-dependent Bxa (4.E54)
    rbx1: f64,
    rbx2: f64,
    lxal: f64,
    shxa: f64,
    alpha_s: f64,
    cxa: f64,
    exa: f64,
    // Fy0 and Gyk, (4.E19)-(4.E28) and (4.E58)-(4.E67)
    ky_n_per_rad: f64,
    fy0_n: f64,
    mu_y: f64,
    shyk: f64,
    byk: f64,
    cyk: f64,
    eyk: f64,
    gyk_at_zero: f64,
    dvyk_n: f64,
    rvy5: f64,
    rvy6: f64,
    lvyka: f64,
}

impl AtSlipAngle {
    /// The kappa-independent part of [`combined_forces_scaled`] at these inputs.
    pub(super) fn new(
        c: &MfCoefficients,
        fz_n: f64,
        alpha_rad: f64,
        gamma_rad: f64,
        shift_scale: f64,
    ) -> Self {
        let usable = has_load(fz_n) && alpha_rad.is_finite() && gamma_rad.is_finite();
        // Unusable inputs are never evaluated (`forces` returns zeros first); a load of 1 N keeps
        // the arithmetic below quiet for them.
        let fz_n = if usable { fz_n } else { 1.0 };
        let shift_scale = clamped_shift_scale(shift_scale);
        let dfz = load_change(c, fz_n);
        let fx_shape = LongitudinalShape::new(c, fz_n, dfz, gamma_rad, shift_scale);
        let shxa = c.rhx1; // (4.E57)
        let (fy_curve, ky) = lateral_curve(c, fz_n, dfz, alpha_rad, gamma_rad, shift_scale);
        let fy0 = fy_curve.eval(alpha_rad); // (4.E19)
        let mu_y = fy_curve.d / fz_n;
        let shyk = c.rhy1 + c.rhy2 * dfz; // (4.E65)
        let byk = c.rby1 * cos_atan(c.rby2 * (alpha_rad - c.rby3)) * c.lyka; // (4.E62)
        let cyk = c.rcy1; // (4.E63)
        let eyk = (c.rey1 + c.rey2 * dfz).min(1.0); // (4.E64)
        let dvyk = mu_y
            * fz_n
            * (c.rvy1 + c.rvy2 * dfz + c.rvy3 * gamma_rad)
            * cos_atan(c.rvy4 * alpha_rad); // (4.E67)
        Self {
            usable,
            fz_n,
            fx_shape,
            rbx1: c.rbx1,
            rbx2: c.rbx2,
            lxal: c.lxal,
            shxa,
            alpha_s: alpha_rad + shxa,             // (4.E53)
            cxa: c.rcx1,                           // (4.E55)
            exa: (c.rex1 + c.rex2 * dfz).min(1.0), // (4.E56)
            ky_n_per_rad: ky,
            fy0_n: fy0,
            mu_y,
            shyk,
            byk,
            cyk,
            eyk,
            gyk_at_zero: weighting_kernel(byk, cyk, eyk, shyk), // (4.E60)
            dvyk_n: dvyk,
            rvy5: c.rvy5,
            rvy6: c.rvy6,
            lvyka: c.lvyka,
        }
    }

    /// Fx under combined slip at `kappa`, (4.E50)-(4.E57), and what [`Self::forces`] reports of
    /// it: the pure-slip curve, Fx0 and Gxa.
    fn longitudinal(&self, kappa: f64) -> (f64, Curve, f64, f64) {
        let fx_curve = self.fx_shape.curve(kappa);
        let fx0 = fx_curve.eval(kappa); // (4.E9)
        let bxa = self.rbx1 * cos_atan(self.rbx2 * kappa) * self.lxal; // (4.E54)
        let gxa = normalised(
            weighting_kernel(bxa, self.cxa, self.exa, self.alpha_s),
            weighting_kernel(bxa, self.cxa, self.exa, self.shxa), // (4.E52)
        ); // (4.E51)
        (gxa * fx0, fx_curve, fx0, gxa) // (4.E50)
    }

    /// `(self.fx_n(kappa), dFx/dkappa)`: the force the same bit for bit, the slope in closed
    /// form, the derivative of (4.E50) `Fx = Gxa Fx0` through Fx0 (4.E9) and through Gxa's
    /// kappa-dependent Bxa (4.E54): with `z = RBX2 kappa`, `Bxa = RBX1 LXAL / sqrt(1 + z^2)`,
    /// `dBxa/dkappa = -RBX1 LXAL RBX2 z / (1 + z^2)^(3/2)`, and `Gxa = k(alpha_s) / k(SHxa)`
    /// (4.E51, 4.E52), `dGxa/dBxa = (k'(alpha_s) - Gxa k'(SHxa)) / k(SHxa)`. Ex, Exa and the
    /// shifts do not depend on kappa (Ex only jumps with the sign of `kappa + SHx`, and is taken
    /// on this side). It replaces a one-sided difference that evaluated Fx a second time.
    pub(super) fn fx_and_slope(&self, kappa: f64) -> (f64, f64) {
        if !self.usable || !kappa.is_finite() {
            return (0.0, 0.0);
        }
        let (fx0, dfx0) = self.fx_shape.curve(kappa).eval_with_slope(kappa); // (4.E9)
        let z = self.rbx2 * kappa;
        let q = cos_atan(z);
        let bxa = self.rbx1 * q * self.lxal; // (4.E54)
        let dbxa = -self.rbx1 * self.lxal * self.rbx2 * z * q * q * q;
        let (kn, dkn) = weighting_kernel_with_db(bxa, self.cxa, self.exa, self.alpha_s);
        let (kd, dkd) = weighting_kernel_with_db(bxa, self.cxa, self.exa, self.shxa); // (4.E52)
        let gxa = normalised(kn, kd); // (4.E51)
        // `normalised` leaves a vanishing normaliser out; so does its derivative
        let dgxa_dbxa = if kd.abs() > TINY {
            (dkn - gxa * dkd) / kd
        } else {
            dkn
        };
        (gxa * fx0, dgxa_dbxa * dbxa * fx0 + gxa * dfx0) // (4.E50)
    }

    /// `self.forces(kappa).fx_n` alone, the same number bit for bit, without the lateral half.
    pub(super) fn fx_n(&self, kappa: f64) -> f64 {
        if !self.usable || !kappa.is_finite() {
            return 0.0;
        }
        self.longitudinal(kappa).0
    }

    /// All combined-slip forces at slip ratio `kappa`.
    pub(super) fn forces(&self, kappa: f64) -> MfForces {
        if !self.usable || !kappa.is_finite() {
            return MfForces::default();
        }
        let (fx, fx_curve, fx0, gxa) = self.longitudinal(kappa);
        let fz_n = self.fz_n;
        // Fy under combined slip, (4.E58)-(4.E67).
        let kappa_s = kappa + self.shyk; // (4.E61)
        let gyk = normalised(
            weighting_kernel(self.byk, self.cyk, self.eyk, kappa_s),
            self.gyk_at_zero,
        ); // (4.E59)
        let svyk = self.dvyk_n * (self.rvy5 * (self.rvy6 * kappa).atan()).sin() * self.lvyka; // (4.E66)
        let fy = gyk * self.fy0_n + svyk; // (4.E58)
        MfForces {
            fx_n: fx,
            fy_n: fy,
            fx0_n: fx0,
            fy0_n: self.fy0_n,
            mu_x: fx_curve.d / fz_n,
            mu_y: self.mu_y,
            kx_n: fx_curve.b * fx_curve.c * fx_curve.d,
            ky_n_per_rad: self.ky_n_per_rad,
            gxa,
            gyk,
            svyk_n: svyk,
        }
    }
}

/// `combined_forces` with the pure-slip shifts SHx, SVx, SHy, SVy multiplied by
/// `shift_scale` (clamped to 0..=1).
///
/// The shifts model conicity, ply steer and rolling resistance, effects of a *rolling* tyre; at
/// standstill they would push a parked car around, so the slip step fades them out at low speed
/// (the same reason MF-Tyre treats speeds below `VXLOW` specially).
pub(super) fn combined_forces_scaled(
    c: &MfCoefficients,
    fz_n: f64,
    kappa: f64,
    alpha_rad: f64,
    gamma_rad: f64,
    shift_scale: f64,
) -> MfForces {
    AtSlipAngle::new(c, fz_n, alpha_rad, gamma_rad, shift_scale).forces(kappa)
}

/// Slips at which the *linearised* pure-slip forces reach the friction limit,
/// `(mu_x Fz / Kx, |mu_y Fz / Ky|)` = `(1 / (Bx Cx), 1 / |By Cy|)`, at zero camber. Multiplied by
/// the relaxation length this is the carcass deflection whose spring force equals the friction
/// limit: the most a tyre at rest can hold (see the slip step). `None` for an axis whose slip
/// stiffness vanishes (or `fz_n <= 0`).
pub(super) fn friction_limited_slips(c: &MfCoefficients, fz_n: f64) -> (Option<f64>, Option<f64>) {
    if !has_load(fz_n) {
        return (None, None);
    }
    let dfz = load_change(c, fz_n);
    let x = longitudinal_curve(c, fz_n, dfz, 0.0, 0.0, 1.0);
    let (y, ky) = lateral_curve(c, fz_n, dfz, 0.0, 0.0, 1.0);
    let ratio = |d: f64, k: f64| {
        if k.abs() > TINY {
            Some((d / k).abs())
        } else {
            None
        }
    };
    (ratio(x.d, x.b * x.c * x.d), ratio(y.d, ky))
}

/// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)` at load `fz_n` and camber
/// `gamma_rad` (the formulas of the module documentation), never shorter than
/// [`MIN_RELAXATION_LENGTH_M`] (so also at `fz_n <= 0`).
pub(super) fn relaxation_lengths_cambered_m(
    c: &MfCoefficients,
    fz_n: f64,
    gamma_rad: f64,
) -> (f64, f64) {
    let fz = if fz_n.is_finite() { fz_n.max(0.0) } else { 0.0 };
    let gamma = if gamma_rad.is_finite() {
        gamma_rad
    } else {
        0.0
    };
    let fz0 = nominal_load_n(c);
    let dfz = load_change(c, fz);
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

/// Deflection after one backward-Euler step of `du/dt = -slip_velocity - speed u / sigma`, the
/// rate of change it implies, and the derivatives of both with respect to `slip_velocity`.
struct AxisStep {
    next_m: f64,
    rate_mps: f64,
    dnext_dslip: f64,
    drate_dslip: f64,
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
            dnext_dslip: -dt_s / lag,
            drate_dslip: -1.0 / lag,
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

/// The part of one slip the slip step that does not depend on the wheel spin: the relaxation
/// lengths, the low-speed weight, the caps and the whole lateral axis (the slip angle). The
/// driveline asks for the slips of one wheel at two spins a tick (its prediction, then the
/// commit with the new spin); this is worked out once for both. [`Self::at_spin`] gives
/// the slip step bit for bit (that function is this one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SpinFree {
    dt_s: f64,
    speed_mps: f64,
    vx_mps: f64,
    effective_radius_m: f64,
    sigma_kappa_m: f64,
    w: f64,
    shift_scale: f64,
    limit_x: f64,
    deflection_x_m: f64,
    next_y_m: f64,
    alpha_rad: f64,
}

impl SpinFree {
    /// Everything of the slip step but the longitudinal axis; `k.omega_radps` is not read.
    pub(super) fn new(
        c: &MfCoefficients,
        state: &TireState,
        fz_n: f64,
        k: &SlipKinematics,
        dt_s: f64,
    ) -> Self {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        let (sigma_kappa, sigma_alpha) = relaxation_lengths_cambered_m(c, fz_n, k.camber_rad);
        let speed = k.vx_mps.abs();
        let w = low_speed_weight(k.vx_mps, low_speed_threshold_mps(c));
        let shift_scale = 1.0 - w;
        // The cap in slip units, hold / w: the friction-limited slip at standstill, infinite
        // from VXLOW up (w = 0), where the model is MF 5.2 alone.
        // Needed only below VXLOW (w > 0); from VXLOW up the cap is infinite whatever the hold,
        // so the two pure-slip curves it takes are not evaluated there.
        let (hold_x, hold_y) = if w > 0.0 {
            friction_limited_slips(c, fz_n)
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
        Self {
            dt_s: dt,
            speed_mps: speed,
            vx_mps: k.vx_mps,
            effective_radius_m: k.effective_radius_m,
            sigma_kappa_m: sigma_kappa,
            w,
            shift_scale,
            limit_x,
            deflection_x_m: state.deflection_x_m,
            next_y_m: y.next_m,
            alpha_rad: (-v_eff / sigma_alpha).atan(),
        }
    }

    /// The practical slip angle (ISO sign), rad: the same at every spin.
    pub(super) fn alpha_rad(&self) -> f64 {
        self.alpha_rad
    }

    /// The shift scale `1 - w`: the same at every spin.
    pub(super) fn shift_scale(&self) -> f64 {
        self.shift_scale
    }

    /// The step at wheel spin `omega_radps`.
    pub(super) fn at_spin(&self, omega_radps: f64) -> SlipStep {
        let (w, sigma_kappa) = (self.w, self.sigma_kappa_m);
        let vsx = self.vx_mps - omega_radps * self.effective_radius_m;
        let x = axis_step(
            self.deflection_x_m,
            vsx,
            self.speed_mps,
            sigma_kappa,
            self.dt_s,
            self.limit_x * sigma_kappa,
        );
        // w = 0 from VXLOW up: u_eff = u exactly, no damping term.
        let u_eff = x.next_m + w * DAMPING_TIME_X_S * x.rate_mps;
        // Vsx = vx - omega Re, so d/d omega = -Re d/d Vsx.
        let du_eff_dvsx = x.dnext_dslip + w * DAMPING_TIME_X_S * x.drate_dslip;
        let dkappa_domega = -du_eff_dvsx * self.effective_radius_m / sigma_kappa;
        SlipStep {
            next: TireState {
                deflection_x_m: x.next_m,
                deflection_y_m: self.next_y_m,
            },
            kappa: u_eff / sigma_kappa,
            alpha_rad: self.alpha_rad,
            dkappa_domega,
            shift_scale: self.shift_scale,
        }
    }
}

/// One wheel's step as `TireModel::prepare` and its `PreparedContact` did it at c4ba6df:
/// `(predict(omega), predict_longitudinal(omega), commit(omega) and the state it leaves)`.
pub(super) fn contact(
    coefficients: &MfCoefficients,
    state: &TireState,
    input: &ContactInput,
    dt_s: f64,
    omega_radps: f64,
) -> (ContactForces, (f64, f64), ContactForces, TireState) {
    let finite = [
        input.fz_n,
        input.vx_mps,
        input.vy_mps,
        input.effective_radius_m,
        input.camber_rad,
        input.friction_scale,
    ]
    .iter()
    .chain([state.deflection_x_m, state.deflection_y_m].iter())
    .all(|x| x.is_finite());
    let ready = if !finite || input.fz_n <= 0.0 || input.friction_scale <= 0.0 {
        None
    } else {
        let mut c = coefficients.clone();
        if input.friction_scale != 1.0 {
            c.lmux *= input.friction_scale;
            c.lmuy *= input.friction_scale;
        }
        let kinematics = SlipKinematics {
            vx_mps: input.vx_mps,
            vy_mps: input.vy_mps,
            omega_radps: f64::NAN,
            effective_radius_m: input.effective_radius_m,
            camber_rad: input.camber_rad,
        };
        let slip = SpinFree::new(&c, state, input.fz_n, &kinematics, dt_s);
        let mf = AtSlipAngle::new(
            &c,
            input.fz_n,
            slip.alpha_rad(),
            input.camber_rad,
            slip.shift_scale(),
        );
        Some((slip, mf))
    };
    let Some((slip, mf)) = ready.filter(|_| omega_radps.is_finite()) else {
        let next = if finite && input.fz_n <= 0.0 && omega_radps.is_finite() {
            TireState::default()
        } else {
            *state
        };
        let zero = ContactForces::default();
        return (zero, (0.0, 0.0), zero, next);
    };
    let s = slip.at_spin(omega_radps);
    let longitudinal = if s.dkappa_domega == 0.0 {
        (mf.fx_n(s.kappa), 0.0)
    } else {
        let (fx_n, dfx_dkappa) = mf.fx_and_slope(s.kappa);
        (fx_n, dfx_dkappa * s.dkappa_domega)
    };
    let m = mf.forces(s.kappa);
    let committed = ContactForces {
        fx_n: m.fx_n,
        fy_n: m.fy_n,
        kappa: s.kappa,
        alpha_rad: s.alpha_rad,
        dfx_domega: 0.0,
    };
    let predicted = ContactForces {
        dfx_domega: longitudinal.1,
        ..committed
    };
    (predicted, longitudinal, committed, s.next)
}
