//! Pacejka Magic Formula 5.2 steady-state tire forces (the MF-Tyre 5.2 / PAC2002 formulation).
//!
//! Source: H. B. Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed. (2006), section 4.3.2,
//! eqs. (4.E1)-(4.E67), in the MF 5.2 form of the PAC2002 property files (camber enters through
//! `PDX3`, `PDY3`, `PEY3`/`PEY4`, `PKY3`, `PHY3`, `PVY3`/`PVY4` and `RVY3`). The equation
//! numbers in the comments follow the book's numbering; I took them from the MF literature and
//! could not check them page by page against the book.
//!
//! * pure longitudinal slip Fx0(kappa, Fz): (4.E9)-(4.E18)
//! * pure lateral slip Fy0(alpha, Fz): (4.E19)-(4.E28)
//! * combined slip, Fx = Gxa * Fx0: (4.E50)-(4.E57)
//! * combined slip, Fy = Gyk * Fy0 + SVyk: (4.E58)-(4.E67)
//!
//! Left out on purpose: aligning and overturning moments, rolling resistance, turn slip and the
//! speed dependence of friction (`LMUV`); nothing in the simulator consumes them.
//!
//! # Sign convention (ISO / TYDEX W-axis, the convention of MF-Tyre property files)
//!
//! Axes: x forward along the wheel heading, y to the left, z up. With `Vsx = Vx - omega*Re` the
//! longitudinal and `Vsy` the lateral slip velocity of the contact point:
//!
//! * `kappa = -Vsx / |Vx|`: positive when the wheel spins faster than it rolls (driving);
//! * `tan(alpha) = Vsy / |Vx|`: positive when the contact point slides to the left;
//! * `Fx` forward, `Fy` to the left, both acting on the wheel.
//!
//! An ISO-signed coefficient set (`PKY1 < 0`, as in the default set and in every MF-Tyre / PAC2002
//! file) gives `Fy < 0` for `alpha > 0`. Since a positive alpha means sliding to the left, that
//! negative `Fy` pushes to the right: in this convention `Fy` already opposes the lateral sliding,
//! which is what the vehicle needs. [`lateral_force_opposing_slip_n`] takes velocities instead of
//! an angle, for callers who would rather not think about the slip-angle sign.

use super::coefficients::MfCoefficients;

/// Smallest magnitude used for a denominator, so degenerate coefficients (zero friction, zero
/// load) give finite forces instead of NaN.
pub(super) const TINY: f64 = 1e-12;

/// Steady-state forces and the intermediate quantities that tests and callers find useful.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MfForces {
    /// Combined-slip longitudinal force, N (forward).
    pub fx_n: f64,
    /// Combined-slip lateral force, N (to the left).
    pub fy_n: f64,
    /// Pure-slip longitudinal force Fx0, N.
    pub fx0_n: f64,
    /// Pure-slip lateral force Fy0, N.
    pub fy0_n: f64,
    /// Longitudinal friction coefficient mu_x at this load (4.E13).
    pub mu_x: f64,
    /// Lateral friction coefficient mu_y at this load (4.E23); negative for ISO-signed sets.
    pub mu_y: f64,
    /// Longitudinal slip stiffness Kx = dFx0/dkappa at kappa = -SHx, N (4.E15).
    pub kx_n: f64,
    /// Cornering stiffness Ky = dFy0/dalpha at alpha = -SHy, N/rad (4.E25).
    pub ky_n_per_rad: f64,
    /// Combined-slip weighting of Fx, Gxa (4.E51).
    pub gxa: f64,
    /// Combined-slip weighting of Fy, Gyk (4.E59).
    pub gyk: f64,
    /// kappa-induced side force SVyk, N (4.E66).
    pub svyk_n: f64,
}

/// The shape of one pure-slip Magic Formula curve, `y = D sin(C atan(B x - E (B x - atan(B x)))) + SV`
/// with `x = slip + SH`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Curve {
    pub(super) b: f64,
    pub(super) c: f64,
    pub(super) d: f64,
    pub(super) e: f64,
    pub(super) sh: f64,
    pub(super) sv: f64,
}

impl Curve {
    pub(super) fn eval(&self, slip: f64) -> f64 {
        let x = slip + self.sh;
        let bx = self.b * x;
        self.d * (self.c * (bx - self.e * (bx - bx.atan())).atan()).sin() + self.sv
    }

    /// `(self.eval(slip), dy/dslip)`, the value the same bit for bit (the same sine of the same
    /// angle), the slope from the same two arctangents: with `u = B x - E (B x - atan(B x))`,
    /// `dy/dx = D C cos(C atan u) / (1 + u^2) * B (1 - E + E / (1 + (B x)^2))`, E held at its
    /// value on this side of `x = 0` (where PEX4 may make it jump).
    pub(super) fn eval_with_slope(&self, slip: f64) -> (f64, f64) {
        let x = slip + self.sh;
        let bx = self.b * x;
        let u = bx - self.e * (bx - bx.atan());
        let angle = self.c * u.atan();
        let du_dx = self.b * (1.0 - self.e + self.e / (1.0 + bx * bx));
        (
            self.d * angle.sin() + self.sv,
            self.d * self.c * angle.cos() / (1.0 + u * u) * du_dx,
        )
    }
}

/// `cos(atan x)` as `1 / sqrt(1 + x^2)`: the same function (cos(atan x) = 1 / sqrt(1 + x^2) for
/// every real x), one square root instead of an arctangent and a cosine. It may differ from the
/// two-call form in the last bit; no libm call is approximated.
pub(super) fn cos_atan(x: f64) -> f64 {
    1.0 / (1.0 + x * x).sqrt()
}

/// `sin(2 atan x)` as `2 x / (1 + x^2)`: the same function (the double-angle formula with
/// tan(atan x) = x), no transcendental call. It may differ from the two-call form in the last
/// bit. An infinite `x` is sin(+-pi), a zero (the quotient would be inf / inf).
pub(crate) fn sin_2atan(x: f64) -> f64 {
    if x.is_infinite() {
        0.0
    } else {
        2.0 * x / (1.0 + x * x)
    }
}

/// Normalised load change dfz = (Fz - Fz0') / Fz0' with Fz0' = FNOMIN * LFZO (4.E1, 4.E2a); the
/// tick uses [`LoadPoint`], which holds it with the nominal load.
#[cfg(test)]
pub fn load_change(c: &MfCoefficients, fz_n: f64) -> f64 {
    let fz0 = nominal_load_n(c);
    (fz_n - fz0) / fz0
}

/// The scaled nominal load Fz0' = FNOMIN * LFZO, kept away from zero.
pub fn nominal_load_n(c: &MfCoefficients) -> f64 {
    nonzero(c.fnomin_n * c.lfzo)
}

/// The load-only quantities of one wheel at one step, worked out once and shared by the
/// relaxation lengths ([`super::slip`]) and both Magic Formula curves: the load, the scaled
/// nominal load Fz0' (4.E1) and the normalised load change dfz (4.E2a). `dfz` is
/// [`load_change`]'s number bit for bit (the same quotient of the same operands).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LoadPoint {
    /// Wheel load Fz, N.
    pub fz_n: f64,
    /// Fz0' = FNOMIN * LFZO, kept away from zero ([`nominal_load_n`]), N.
    pub fz0_n: f64,
    /// (Fz - Fz0') / Fz0'.
    pub dfz: f64,
}

impl LoadPoint {
    /// The load point of `c` at load `fz_n`.
    #[inline(always)]
    pub(crate) fn new(c: &MfCoefficients, fz_n: f64) -> Self {
        let fz0_n = nominal_load_n(c);
        Self {
            fz_n,
            fz0_n,
            dfz: (fz_n - fz0_n) / fz0_n,
        }
    }
}

/// The friction scaling factors LMUX and LMUY on a road of friction scale `s` (see
/// `ContactInput::friction_scale`): `c.lmux * s` and `c.lmuy * s`, each product formed once,
/// as the copy of the coefficient set with those two fields multiplied by `s` had them, so
/// carrying these two numbers instead of the 1.2 kB copy gives the same forces bit for bit.
/// On the property file's own surface (exactly 1) they are the file's own values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RoadFriction {
    /// LMUX on this road.
    pub lmux: f64,
    /// LMUY on this road.
    pub lmuy: f64,
}

impl RoadFriction {
    /// LMUX and LMUY of `c` on a road of friction scale `scale`.
    #[inline(always)]
    pub(crate) fn of(c: &MfCoefficients, scale: f64) -> Self {
        if scale == 1.0 {
            Self {
                lmux: c.lmux,
                lmuy: c.lmuy,
            }
        } else {
            Self {
                lmux: c.lmux * scale,
                lmuy: c.lmuy * scale,
            }
        }
    }
}

/// `x` with its magnitude raised to at least [`TINY`], keeping the sign (zero counts as positive).
pub(super) fn nonzero(x: f64) -> f64 {
    if x.abs() >= TINY {
        x
    } else if x < 0.0 {
        -TINY
    } else {
        TINY
    }
}

/// A finite, positive wheel load: anything else means the wheel is off the ground (or the input
/// is garbage) and transmits nothing.
pub(super) fn has_load(fz_n: f64) -> bool {
    fz_n.is_finite() && fz_n > 0.0
}

pub(super) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Pure longitudinal slip curve, (4.E9)-(4.E18). `shift_scale` multiplies SHx and SVx
/// (1 for the plain Magic Formula; see [`combined_forces_scaled`]).
fn longitudinal_curve(
    c: &MfCoefficients,
    load: &LoadPoint,
    lmux: f64,
    kappa: f64,
    gamma_rad: f64,
    shift_scale: f64,
) -> Curve {
    LongitudinalShape::new(c, load, lmux, gamma_rad, shift_scale).curve(kappa)
}

/// The pure longitudinal curve (4.E9)-(4.E18) with everything worked out that does not depend on
/// the slip: all of it but the sign of `kappa + SHx` in Ex (4.E14), through `PEX4`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct LongitudinalShape {
    b: f64,
    c: f64,
    d: f64,
    /// Ex (4.E14) where `kappa_x = kappa + SHx` is positive, negative and zero (or not a
    /// number, which `sign` takes as zero): the only part of the curve that depends on kappa,
    /// through `sgn(kappa_x)`, worked out for all three signs once per prepared contact
    /// instead of at each of the tick's two slip ratios.
    ex_positive: f64,
    ex_negative: f64,
    ex_zero: f64,
    sh: f64,
    sv: f64,
}

impl LongitudinalShape {
    /// `lmux`: LMUX on this road ([`RoadFriction`]).
    #[inline(always)]
    fn new(
        c: &MfCoefficients,
        load: &LoadPoint,
        lmux: f64,
        gamma_rad: f64,
        shift_scale: f64,
    ) -> Self {
        let (fz_n, dfz) = (load.fz_n, load.dfz);
        let sh = (c.phx1 + c.phx2 * dfz) * c.lhx * shift_scale; // (4.E17)
        let cx = c.pcx1 * c.lcx; // (4.E11)
        let mu_x = (c.pdx1 + c.pdx2 * dfz) * (1.0 - c.pdx3 * gamma_rad * gamma_rad) * lmux; // (4.E13)
        let dx = mu_x * fz_n; // (4.E12)
        let kx = fz_n * (c.pkx1 + c.pkx2 * dfz) * (c.pkx3 * dfz).exp() * c.lkx; // (4.E15)
        let bx = kx / nonzero(cx * dx); // (4.E16)
        let sv = fz_n * (c.pvx1 + c.pvx2 * dfz) * c.lvx * lmux * shift_scale; // (4.E18)
        let e_unsigned = c.pex1 + c.pex2 * dfz + c.pex3 * dfz * dfz;
        // (4.E14); MF 5.2 requires Ex <= 1, beyond which the curve folds back on itself.
        let ex = |sign_kappa_x: f64| (e_unsigned * (1.0 - c.pex4 * sign_kappa_x) * c.lex).min(1.0);
        let ex_zero = ex(0.0);
        // With PEX4 = 0 (the default set) `1 - 0 * sgn` is 1 exactly for every sign (0 * -1 is
        // -0, and 1 - -0 is 1), so the three are one number.
        let (ex_positive, ex_negative) = if c.pex4 == 0.0 {
            (ex_zero, ex_zero)
        } else {
            (ex(1.0), ex(-1.0))
        };
        Self {
            b: bx,
            c: cx,
            d: dx,
            ex_positive,
            ex_negative,
            ex_zero,
            sh,
            sv,
        }
    }

    /// The curve at slip `kappa` (which sets only the sign factor of Ex).
    #[inline(always)]
    fn curve(&self, kappa: f64) -> Curve {
        let kappa_x = kappa + self.sh; // (4.E10)
        // `sign(kappa_x)`'s three cases, NaN with zero
        let ex = if kappa_x > 0.0 {
            self.ex_positive
        } else if kappa_x < 0.0 {
            self.ex_negative
        } else {
            self.ex_zero
        };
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
/// cornering stiffness Ky. `lmuy`: LMUY on this road ([`RoadFriction`]). Inlined: called, its
/// curve came back through memory and the prepared contact's part of it was copied over.
#[inline(always)]
fn lateral_curve(
    c: &MfCoefficients,
    load: &LoadPoint,
    lmuy: f64,
    alpha_rad: f64,
    gamma_rad: f64,
    shift_scale: f64,
) -> (Curve, f64) {
    let (fz_n, fz0, dfz) = (load.fz_n, load.fz0_n, load.dfz);
    let sh = ((c.phy1 + c.phy2 * dfz) * c.lhy + c.phy3 * gamma_rad) * shift_scale; // (4.E27)
    let alpha_y = alpha_rad + sh; // (4.E20)
    let cy = c.pcy1 * c.lcy; // (4.E21)
    let mu_y = (c.pdy1 + c.pdy2 * dfz) * (1.0 - c.pdy3 * gamma_rad * gamma_rad) * lmuy; // (4.E23)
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
        * lmuy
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

/// `cos(C atan(B x - E (B x - atan(B x))))`, the combined-slip weighting kernel.
pub(super) fn weighting_kernel(b: f64, c: f64, e: f64, x: f64) -> f64 {
    (c * kernel_argument(b * x, e).atan()).cos()
}

/// `B x - E (B x - atan(B x))` from `bx = B x`. With `E = 0` (REX1 = REX2 = 0 or REY1 = REY2 =
/// 0: the default set and Pacejka's 205/60R15 file) the curvature term is `0 * finite`, a zero,
/// and `bx - 0` is `bx`: skipping it and its arctangent gives the same number bit for bit (a
/// zero's sign may differ, and the kernel's cosine is even). A non-finite `bx` keeps the full
/// form, whose `0 * inf` is the NaN it always was.
pub(super) fn kernel_argument(bx: f64, e: f64) -> f64 {
    if e == 0.0 && bx.is_finite() {
        bx
    } else {
        bx - e * (bx - bx.atan())
    }
}

/// `(weighting_kernel(b, c, e, x), d/db of it)`, the value the same bit for bit: with `v = B x -
/// E (B x - atan(B x))`, `d/db = -C sin(C atan v) / (1 + v^2) * x (1 - E + E / (1 + (B x)^2))`.
fn weighting_kernel_with_db(b: f64, c: f64, e: f64, x: f64) -> (f64, f64) {
    let bx = b * x;
    let v = kernel_argument(bx, e);
    let angle = c * v.atan();
    // With E = 0 and a finite B x the bracket is `1 - 0 + 0 / (1 + (B x)^2)` = 1 exactly and
    // `x * 1` is `x`: the same number without the division (as in `kernel_argument`).
    let dv_db = if e == 0.0 && bx.is_finite() {
        x
    } else {
        x * (1.0 - e + e / (1.0 + bx * bx))
    };
    (angle.cos(), -c * angle.sin() / (1.0 + v * v) * dv_db)
}

/// Divides a weighting kernel by its value at zero slip; a vanishing normaliser (only possible
/// with nonsensical coefficients) leaves the kernel unnormalised rather than dividing by zero.
pub(super) fn normalised(kernel: f64, at_zero: f64) -> f64 {
    if at_zero.abs() > TINY {
        kernel / at_zero
    } else {
        kernel
    }
}

/// The shift scale of [`combined_forces_scaled`] clamped to 0..=1 (1 when not finite).
pub(super) fn clamped_shift_scale(shift_scale: f64) -> f64 {
    if shift_scale.is_finite() {
        shift_scale.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The combined-slip formula at a fixed load, slip angle, camber and shift scale, with
/// everything worked out that does not depend on the slip ratio kappa: the longitudinal curve's
/// shape, the lateral curve and Fy0, the lateral weighting's shape and normaliser (4.E60) and
/// DVyk (4.E67). A tick asks for the forces at two slip ratios of one wheel at the same slip
/// angle (the driveline's prediction with its slope, [`Self::fx_and_slope`], then the commit),
/// so this part is done once.
/// [`Self::forces`] gives [`combined_forces_scaled`] bit for bit (that function is this one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct AtSlipAngle {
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
    pub(crate) fn new(
        c: &MfCoefficients,
        fz_n: f64,
        alpha_rad: f64,
        gamma_rad: f64,
        shift_scale: f64,
    ) -> Self {
        let has_load = has_load(fz_n);
        let usable = has_load && alpha_rad.is_finite() && gamma_rad.is_finite();
        // Unusable inputs are never evaluated (`forces` returns zeros first); a load of 1 N keeps
        // the arithmetic below quiet for them.
        let fz_n = if usable { fz_n } else { 1.0 };
        let load = LoadPoint::new(c, fz_n);
        Self::at(
            c,
            &load,
            has_load,
            RoadFriction::of(c, 1.0),
            alpha_rad,
            gamma_rad,
            shift_scale,
        )
    }

    /// [`Self::new`] at a load point worked out already (`has_load`: the load is finite and
    /// positive) on a road of these friction factors: the tick's own path, which shares the
    /// load point with the relaxation lengths and the friction factors with the slip caps.
    #[inline(always)]
    pub(crate) fn at(
        c: &MfCoefficients,
        load: &LoadPoint,
        has_load: bool,
        road: RoadFriction,
        alpha_rad: f64,
        gamma_rad: f64,
        shift_scale: f64,
    ) -> Self {
        let mut s = Self::default();
        s.set_at(c, load, has_load, road, alpha_rad, gamma_rad, shift_scale);
        s
    }

    /// `*self = Self::at(..)`, each field written as soon as it is known: inlined into the
    /// prepared contact, the numbers worked out before a libm call are stored where they are
    /// kept instead of on the stack across the call and copied over at the end.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn set_at(
        &mut self,
        c: &MfCoefficients,
        load: &LoadPoint,
        has_load: bool,
        road: RoadFriction,
        alpha_rad: f64,
        gamma_rad: f64,
        shift_scale: f64,
    ) {
        let (fz_n, dfz) = (load.fz_n, load.dfz);
        self.usable = has_load && alpha_rad.is_finite() && gamma_rad.is_finite();
        self.fz_n = fz_n;
        let shift_scale = clamped_shift_scale(shift_scale);
        self.fx_shape = LongitudinalShape::new(c, load, road.lmux, gamma_rad, shift_scale);
        let shxa = c.rhx1; // (4.E57)
        self.rbx1 = c.rbx1;
        self.rbx2 = c.rbx2;
        self.lxal = c.lxal;
        self.shxa = shxa;
        self.alpha_s = alpha_rad + shxa; // (4.E53)
        self.cxa = c.rcx1; // (4.E55)
        self.exa = (c.rex1 + c.rex2 * dfz).min(1.0); // (4.E56)
        self.rvy5 = c.rvy5;
        self.rvy6 = c.rvy6;
        self.lvyka = c.lvyka;
        let shyk = c.rhy1 + c.rhy2 * dfz; // (4.E65)
        let byk = c.rby1 * cos_atan(c.rby2 * (alpha_rad - c.rby3)) * c.lyka; // (4.E62)
        let cyk = c.rcy1; // (4.E63)
        let eyk = (c.rey1 + c.rey2 * dfz).min(1.0); // (4.E64)
        self.shyk = shyk;
        self.byk = byk;
        self.cyk = cyk;
        self.eyk = eyk;
        let (fy_curve, ky) = lateral_curve(c, load, road.lmuy, alpha_rad, gamma_rad, shift_scale);
        self.ky_n_per_rad = ky;
        let mu_y = fy_curve.d / fz_n;
        self.mu_y = mu_y;
        self.dvyk_n = mu_y
            * fz_n
            * (c.rvy1 + c.rvy2 * dfz + c.rvy3 * gamma_rad)
            * cos_atan(c.rvy4 * alpha_rad); // (4.E67)
        self.fy0_n = fy_curve.eval(alpha_rad); // (4.E19)
        self.gyk_at_zero = weighting_kernel(byk, cyk, eyk, shyk); // (4.E60)
    }

    /// Fx under combined slip at `kappa`, (4.E50)-(4.E57), and what [`Self::forces`] reports of
    /// it: the pure-slip curve, Fx0 and Gxa. Inlined: called from the commit, its four results
    /// came back through memory though the commit reads one.
    #[inline(always)]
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
    pub(crate) fn fx_and_slope(&self, kappa: f64) -> (f64, f64) {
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
    pub(crate) fn fx_n(&self, kappa: f64) -> f64 {
        if !self.usable || !kappa.is_finite() {
            return 0.0;
        }
        self.longitudinal(kappa).0
    }

    /// `(self.forces(kappa).fx_n, self.forces(kappa).fy_n)`, the same numbers bit for bit, without
    /// the parts of [`MfForces`] the contact does not report (mu_x's division, Kx): the commit's
    /// evaluation.
    pub(crate) fn fx_fy(&self, kappa: f64) -> (f64, f64) {
        if !self.usable || !kappa.is_finite() {
            return (0.0, 0.0);
        }
        let fx = self.longitudinal(kappa).0;
        (fx, self.lateral(kappa).0)
    }

    /// Fy under combined slip at `kappa`, (4.E58)-(4.E67), with Gyk and SVyk.
    #[inline(always)]
    fn lateral(&self, kappa: f64) -> (f64, f64, f64) {
        let kappa_s = kappa + self.shyk; // (4.E61)
        let gyk = normalised(
            weighting_kernel(self.byk, self.cyk, self.eyk, kappa_s),
            self.gyk_at_zero,
        ); // (4.E59)
        let svyk = self.dvyk_n * (self.rvy5 * (self.rvy6 * kappa).atan()).sin() * self.lvyka; // (4.E66)
        (gyk * self.fy0_n + svyk, gyk, svyk) // (4.E58)
    }

    /// All combined-slip forces at slip ratio `kappa`.
    pub(crate) fn forces(&self, kappa: f64) -> MfForces {
        if !self.usable || !kappa.is_finite() {
            return MfForces::default();
        }
        let (fx, fx_curve, fx0, gxa) = self.longitudinal(kappa);
        let fz_n = self.fz_n;
        let (fy, gyk, svyk) = self.lateral(kappa);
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

/// Combined-slip Magic Formula forces in the ISO convention of the module documentation.
///
/// `kappa` is the longitudinal slip ratio, `alpha_rad` the slip angle, `gamma_rad` the camber
/// (inclination) angle. A load `fz_n <= 0` means the wheel is off the ground: all forces are 0.
pub fn combined_forces(
    c: &MfCoefficients,
    fz_n: f64,
    kappa: f64,
    alpha_rad: f64,
    gamma_rad: f64,
) -> MfForces {
    combined_forces_scaled(c, fz_n, kappa, alpha_rad, gamma_rad, 1.0)
}

/// [`combined_forces`] with the pure-slip shifts SHx, SVx, SHy, SVy multiplied by
/// `shift_scale` (clamped to 0..=1).
///
/// The shifts model conicity, ply steer and rolling resistance, effects of a *rolling* tire; at
/// standstill they would push a parked car around, so [`super::slip`] fades them out at low speed
/// (the same reason MF-Tyre treats speeds below `VXLOW` specially).
pub fn combined_forces_scaled(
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
/// limit: the most a tire at rest can hold (see [`super::slip`]). `None` for an axis whose slip
/// stiffness vanishes (or `fz_n <= 0`).
#[cfg(test)]
pub fn friction_limited_slips(c: &MfCoefficients, fz_n: f64) -> (Option<f64>, Option<f64>) {
    friction_limited_slips_at(c, &LoadPoint::new(c, fz_n), RoadFriction::of(c, 1.0))
}

/// [`friction_limited_slips`] at a load point worked out already, on a road of these friction
/// factors (the slip caps of a tick on a wet road: the peaks there are lower).
pub(crate) fn friction_limited_slips_at(
    c: &MfCoefficients,
    load: &LoadPoint,
    road: RoadFriction,
) -> (Option<f64>, Option<f64>) {
    if !has_load(load.fz_n) {
        return (None, None);
    }
    let x = longitudinal_curve(c, load, road.lmux, 0.0, 0.0, 1.0);
    let (y, ky) = lateral_curve(c, load, road.lmuy, 0.0, 0.0, 1.0);
    let ratio = |d: f64, k: f64| {
        if k.abs() > TINY {
            Some((d / k).abs())
        } else {
            None
        }
    };
    (ratio(x.d, x.b * x.c * x.d), ratio(y.d, ky))
}

/// Lateral force in the vehicle convention, from velocities instead of a slip angle: positive
/// (to the left) when the contact point slides to the right (`vy_mps < 0`), i.e. always against
/// the lateral sliding for an ISO-signed coefficient set.
///
/// `vx_mps`, `vy_mps`: contact-point velocity in the wheel frame (x forward, y left). The slip
/// angle is `atan2(vy, |vx|)`, so `vx = 0` is fine (a pure sideways slide is +-90 degrees).
pub fn lateral_force_opposing_slip_n(
    c: &MfCoefficients,
    fz_n: f64,
    kappa: f64,
    vx_mps: f64,
    vy_mps: f64,
) -> f64 {
    let alpha_rad = vy_mps.atan2(vx_mps.abs());
    combined_forces(c, fz_n, kappa, alpha_rad, 0.0).fy_n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tire() -> MfCoefficients {
        MfCoefficients::default()
    }

    fn fx(fz: f64, kappa: f64, alpha: f64) -> f64 {
        combined_forces(&tire(), fz, kappa, alpha, 0.0).fx_n
    }

    fn fy(fz: f64, kappa: f64, alpha: f64) -> f64 {
        combined_forces(&tire(), fz, kappa, alpha, 0.0).fy_n
    }

    /// Extremes of `f` over `[lo, hi]` on a fine grid.
    fn extremes(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
        let n = 40_000;
        (0..=n)
            .map(|i| f(lo + (hi - lo) * i as f64 / n as f64))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(mn, mx), y| {
                (mn.min(y), mx.max(y))
            })
    }

    #[test]
    fn peak_longitudinal_friction_at_nominal_load_is_pdx1() {
        // SVx = 0 for this set, so both peaks are +-Dx = +-PDX1*LMUX*Fz.
        let fz = 4000.0;
        let (min, max) = extremes(|k| fx(fz, k, 0.0), -1.0, 1.0);
        assert!(
            (max / fz - 1.210).abs() < 1e-4,
            "driving peak mu_x = {}",
            max / fz
        );
        assert!(
            (min / fz + 1.210).abs() < 1e-4,
            "braking peak mu_x = {}",
            min / fz
        );
    }

    #[test]
    fn peak_lateral_friction_at_nominal_load_is_pdy1_shifted_by_svy() {
        // Fy0 = Dy sin(..) + SVy with Dy = PDY1*Fz = -3960 N and SVy = PVY1*Fz = +180 N at Fz0,
        // so the two peaks are |PDY1| +- PVY1 = 1.035 and 0.945 in units of Fz.
        let fz = 4000.0;
        let (min, max) = extremes(|a| fy(fz, 0.0, a), -0.6, 0.6);
        assert!(
            (max / fz - (0.990 + 0.045)).abs() < 1e-4,
            "left peak {}",
            max / fz
        );
        assert!(
            (min / fz - (-0.990 + 0.045)).abs() < 1e-4,
            "right peak {}",
            min / fz
        );
        let m = combined_forces(&tire(), fz, 0.0, 0.0, 0.0);
        assert!((m.mu_y + 0.990).abs() < 1e-12);
        assert!((m.mu_x - 1.210).abs() < 1e-12);
    }

    #[test]
    fn slip_stiffness_equals_bcd() {
        let c = tire();
        for fz in [2000.0, 4000.0, 6500.0] {
            let m = combined_forces(&c, fz, 0.0, 0.0, 0.0);
            let dfz = load_change(&c, fz);
            // Kx = Fz (PKX1 + PKX2 dfz) exp(PKX3 dfz): 86 040 N at Fz0.
            let expected_kx = fz * (c.pkx1 + c.pkx2 * dfz) * (c.pkx3 * dfz).exp();
            assert!((m.kx_n - expected_kx).abs() < 1e-6 * expected_kx);
            // Slope of Fx0 where kappa + SHx = 0 (pure slip, alpha = 0 so Gxa = 1).
            let shx = c.phx1 + c.phx2 * dfz;
            let h = 1e-6;
            let slope = (fx(fz, -shx + h, 0.0) - fx(fz, -shx - h, 0.0)) / (2.0 * h);
            assert!(
                (slope - m.kx_n).abs() < 1e-5 * m.kx_n,
                "Fz {fz}: slope {slope} vs BCD {}",
                m.kx_n
            );
            // Same for the cornering stiffness; E jumps with sgn(alpha) (PEY3) but only enters at
            // third order, so the central difference is still exact to O(h^2).
            let shy = c.phy1 + c.phy2 * dfz;
            let slope_y = (fy(fz, 0.0, -shy + h) - fy(fz, 0.0, -shy - h)) / (2.0 * h);
            assert!((slope_y - m.ky_n_per_rad).abs() < 1e-5 * m.ky_n_per_rad.abs());
        }
        let m = combined_forces(&c, 4000.0, 0.0, 0.0, 0.0);
        assert!((m.kx_n - 86_040.0).abs() < 1e-6);
        // PKY1 Fz0 sin(2 atan(1/PKY2)) = -46.0 kN/rad: negative, ISO sign.
        let expected_ky = -14.95 * 4000.0 * (2.0 * (1.0f64 / 2.130).atan()).sin();
        assert!((m.ky_n_per_rad - expected_ky).abs() < 1e-9);
        assert!(
            (m.ky_n_per_rad + 46_009.1).abs() < 0.1,
            "Ky = {}",
            m.ky_n_per_rad
        );
    }

    #[test]
    fn peak_friction_falls_with_load() {
        // PDX2 < 0 and PDY2 > 0 with PDY1 < 0: both |mu| shrink as the load grows.
        let mut last = (f64::INFINITY, f64::INFINITY);
        for fz in [1500.0, 3000.0, 4000.0, 6000.0, 8000.0] {
            let (_, max_x) = extremes(|k| fx(fz, k, 0.0), 0.0, 1.0);
            let (min_y, max_y) = extremes(|a| fy(fz, 0.0, a), -0.6, 0.6);
            let mu_x = max_x / fz;
            let mu_y = 0.5 * (max_y - min_y) / fz; // the mean of both sides removes SVy
            let dfz = (fz - 4000.0) / 4000.0;
            assert!(
                (mu_x - (1.210 - 0.037 * dfz)).abs() < 1e-4,
                "Fz {fz}: mu_x {mu_x}"
            );
            assert!(
                (mu_y - (0.990 - 0.145 * dfz)).abs() < 1e-4,
                "Fz {fz}: mu_y {mu_y}"
            );
            assert!(mu_x < last.0 && mu_y < last.1);
            last = (mu_x, mu_y);
        }
    }

    #[test]
    fn combined_slip_reduces_the_other_force() {
        let fz = 4000.0;
        for kappa in [-0.3, -0.1, -0.03, 0.03, 0.1, 0.3] {
            for alpha_deg in [-8.0f64, -3.0, 3.0, 8.0] {
                let alpha = alpha_deg.to_radians();
                let m = combined_forces(&tire(), fz, kappa, alpha, 0.0);
                assert!(
                    m.gxa > 0.0 && m.gxa < 1.0,
                    "Gxa {} at k {kappa} a {alpha_deg}",
                    m.gxa
                );
                assert!(
                    m.gyk > 0.0 && m.gyk < 1.0,
                    "Gyk {} at k {kappa} a {alpha_deg}",
                    m.gyk
                );
                assert!(m.fx_n.abs() < fx(fz, kappa, 0.0).abs());
            }
        }
        // Fy = Gyk Fy0 + SVyk: the kappa-induced SVyk (RVY*) can add up to ~100 N at small slip
        // angles, so the net reduction is asserted where Gyk dominates.
        for kappa in [-0.3, -0.1, 0.1, 0.3] {
            for alpha_deg in [-8.0f64, -4.0, 4.0, 8.0] {
                let alpha = alpha_deg.to_radians();
                assert!(
                    fy(fz, kappa, alpha).abs() < fy(fz, 0.0, alpha).abs(),
                    "k {kappa} a {alpha_deg}"
                );
            }
        }
        // Numbers: braking at kappa = -0.1 while cornering at 5 deg keeps roughly 80 % of Fx0.
        let m = combined_forces(&tire(), fz, -0.1, 5f64.to_radians(), 0.0);
        assert!(m.gxa > 0.7 && m.gxa < 0.95, "Gxa = {}", m.gxa);
    }

    #[test]
    fn longitudinal_curve_is_antisymmetric_about_its_shift() {
        // With SVx = 0 and PEX4 = 0 the curve is odd about kappa = -SHx exactly; about kappa = 0
        // it is odd up to the small SHx (-0.002 at Fz0: about 2 * SHx * Kx = 344 N).
        let c = tire();
        let fz = 4000.0;
        let shx = c.phx1;
        for kappa in [0.01, 0.05, 0.1, 0.3, 0.9] {
            let sum = fx(fz, kappa - shx, 0.0) + fx(fz, -kappa - shx, 0.0);
            assert!(sum.abs() < 1e-9, "kappa {kappa}: {sum}");
            let plain = fx(fz, kappa, 0.0) + fx(fz, -kappa, 0.0);
            assert!(
                plain.abs() <= 2.0 * shx.abs() * 86_040.0 + 1e-6,
                "kappa {kappa}: {plain}"
            );
        }
    }

    #[test]
    fn friction_limited_slips_are_mu_fz_over_stiffness() {
        let (kx, ky) = friction_limited_slips(&tire(), 4000.0);
        // 1.21 * 4000 / 86 040 and 0.99 * 4000 / 46 009.
        assert!((kx.unwrap() - 0.056253).abs() < 1e-6, "{kx:?}");
        assert!((ky.unwrap() - 0.086070).abs() < 1e-6, "{ky:?}");
        assert_eq!(friction_limited_slips(&tire(), 0.0), (None, None));
    }

    #[test]
    fn zero_or_negative_load_gives_zero_force() {
        for fz in [0.0, -100.0, f64::NAN] {
            let m = combined_forces(&tire(), fz, 0.2, 0.1, 0.0);
            assert_eq!(m, MfForces::default());
        }
        // A tiny positive load stays finite and tiny.
        let m = combined_forces(&tire(), 1e-9, 0.2, 0.1, 0.0);
        assert!(m.fx_n.is_finite() && m.fy_n.is_finite());
        assert!(m.fx_n.abs() < 1e-8 && m.fy_n.abs() < 1e-8);
    }

    #[test]
    fn vehicle_convention_helper_opposes_sliding() {
        let c = tire();
        for vx in [0.0, 1.0, 20.0, -15.0] {
            for vy in [-3.0, -0.5, 0.5, 3.0] {
                let f = lateral_force_opposing_slip_n(&c, 4000.0, 0.0, vx, vy);
                assert!(f * vy < 0.0, "vx {vx} vy {vy}: Fy {f}");
            }
        }
        // Sliding to the right at 20 m/s with a 5 deg slip angle: about 0.9 Fz to the left.
        let f =
            lateral_force_opposing_slip_n(&c, 4000.0, 0.0, 20.0, -20.0 * 5f64.to_radians().tan());
        assert!(f > 3000.0 && f < 4200.0, "Fy = {f}");
    }

    #[test]
    fn shift_scale_zero_removes_the_zero_slip_forces() {
        let c = tire();
        let full = combined_forces(&c, 4000.0, 0.0, 0.0, 0.0);
        // Conicity/ply steer and the Fx offset at zero slip, from SHx, SVy and SHy.
        assert!(full.fx_n.abs() > 100.0 && full.fy_n.abs() > 10.0);
        let none = combined_forces_scaled(&c, 4000.0, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(none.fx_n, 0.0);
        assert_eq!(none.fy_n, 0.0);
    }
}
