//! Tire contact forces for the simulator: the transient slip model of [`super::slip`] feeding
//! the Magic Formula of [`super::magic_formula`], one wheel per call.
//!
//! Conventions of this API (all in the wheel's own frame, x forward along the wheel heading,
//! y to the wheel's left):
//!
//! * input velocities are those of the contact point (`vx_mps`, `vy_mps`); `omega_radps > 0` is
//!   rolling forward; the longitudinal slip velocity is `Vsx = vx - omega * Re`;
//! * `fx_n > 0` when the wheel spins faster than it rolls (driving), `fy_n > 0` when the contact
//!   point slides to the right (`vy < 0`): the forces act on the wheel (and so on the vehicle) at
//!   the contact point and oppose the sliding;
//! * the reported `kappa` and `alpha_rad` are the practical slips fed to the Magic Formula, in
//!   the ISO sign of [`super::magic_formula`]: kappa > 0 driving, alpha > 0 when sliding to the
//!   left, so alpha > 0 comes with fy < 0. [`TireModel::steady_state`] takes slips in the same
//!   signs.

use serde::{Deserialize, Serialize};

use super::coefficients::MfCoefficients;
#[cfg(test)]
use super::magic_formula::combined_forces_scaled;
use super::magic_formula::{AtSlipAngle, LoadPoint, RoadFriction, combined_forces};
use super::slip::{self, SlipKinematics, SpinFree, TireState};
use super::tir::TirError;

/// Kinematics and load of one wheel for one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactInput {
    /// Normal load, N (<= 0: wheel off the ground).
    pub fz_n: f64,
    /// Contact-point velocity along the wheel heading, m/s.
    pub vx_mps: f64,
    /// Contact-point velocity to the wheel's left, m/s.
    pub vy_mps: f64,
    /// Wheel spin, rad/s, positive when rolling forward.
    pub omega_radps: f64,
    /// Effective rolling radius Re, m (Vsx = vx - omega * Re).
    pub effective_radius_m: f64,
    /// Inclination (camber) angle gamma of the wheel plane against the road normal, rad, in the
    /// tire's own ISO frame (ISO 8855 / TYDEX W-axis, the frame of MF-Tyre property files: x
    /// forward, y left, z up). gamma is the rotation of the wheel about its x axis, so by the
    /// right-hand rule **gamma > 0 when the top of the wheel leans to the tire's right** (seen
    /// from behind): the wheel's own up axis turns from +z towards -y. The Magic Formula's camber
    /// thrust then pushes towards the lean (`PVY3 < 0` in ISO-signed sets such as the default:
    /// Fy < 0 at gamma > 0).
    ///
    /// For a left-hand tire this is minus the vehicle camber of SAE J670 / ISO 8855's "camber
    /// angle" (top leaning *outwards* positive). A right-hand tire evaluated in the mirrored
    /// (left-tire) frame, where `vy` and `fy` change sign, needs its camber negated too: the
    /// mirror y -> -y turns a lean to the right into a lean to the left. So in the mirrored frame
    /// every wheel gets `camber_rad = -(vehicle camber, top outwards positive)`. 0 = upright.
    #[serde(default)]
    pub camber_rad: f64,
    /// The road's friction scale at this contact, relative to the surface the property file was
    /// measured on (1 = that surface, e.g. dry asphalt). It multiplies the tire's own friction
    /// scaling factors LMUX and LMUY, as MF-Tyre's user manual and Pacejka (*Tyre and Vehicle
    /// Dynamics*, 2nd ed., sec. 4.3.2) use them for a change of road: the peaks `Dx`, `Dy` and
    /// the vertical shifts `SVx`, `SVy` scale with it; the slip stiffnesses `Kx`, `Ky` do not
    /// (`B = K / (C D)` rises instead). Exactly 1.0 leaves every result bit for bit what it is
    /// without the field; a value that is not finite and > 0 gives zero forces, like any other
    /// unusable input. The engine's `vehicle::SurfaceSpec` holds the presets and their source.
    #[serde(default = "unit_friction_scale")]
    pub friction_scale: f64,
}

fn unit_friction_scale() -> f64 {
    1.0
}

impl Default for ContactInput {
    fn default() -> Self {
        Self {
            fz_n: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            omega_radps: 0.0,
            effective_radius_m: 0.0,
            camber_rad: 0.0,
            friction_scale: 1.0,
        }
    }
}

/// Forces at the contact point after one step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactForces {
    /// Longitudinal force on the wheel, N, forward positive.
    pub fx_n: f64,
    /// Lateral force on the wheel, N, to the left positive.
    pub fy_n: f64,
    /// Practical slip ratio used (positive when driving).
    pub kappa: f64,
    /// Practical slip angle used, rad (ISO: positive when the contact point slides to the left).
    pub alpha_rad: f64,
    /// d fx / d omega for this step at the fixed old state, N per rad/s. It contains the
    /// backward-Euler factor, so the driveline can use `fx(omega1) ~ fx + dfx_domega * (omega1 -
    /// omega)` and solve the wheel torque `-fx * Re` implicitly.
    ///
    /// Positive in the rising part of the curve, *negative* past its peak (a sliding wheel is
    /// genuinely unstable: that is how wheels lock, on a time scale of ~10 ms). In an implicit
    /// wheel update `omega1 = (omega + dt/J (T - Re fx + Re D omega)) / (1 + dt Re D / J)` use
    /// `D = dfx_domega.max(0.0)`, or the denominator can reach zero at large dt.
    pub dfx_domega: f64,
}

/// A Magic Formula 5.2 tire with transient slip.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TireModel {
    /// The MF 5.2 coefficients (the contents of a .tir property file).
    pub coefficients: MfCoefficients,
}

impl TireModel {
    /// A tire with these coefficients.
    pub fn new(coefficients: MfCoefficients) -> Self {
        Self { coefficients }
    }

    /// Loads the coefficients from an MF-Tyre property file; see [`MfCoefficients::from_tir_file`].
    pub fn from_tir_file(path: impl AsRef<std::path::Path>) -> Result<Self, TirError> {
        MfCoefficients::from_tir_file(path).map(Self::new)
    }

    /// Forces after one backward-Euler step of the slip state with this `omega`; the state is
    /// not changed, so the driveline may call this as often as it likes within a step.
    pub fn predict(&self, state: &TireState, input: &ContactInput, dt_s: f64) -> ContactForces {
        self.prepare(state, input, dt_s).predict(input.omega_radps)
    }

    /// Same as [`Self::predict`], and advances `state`. A wheel without load (`fz_n <= 0`) loses
    /// its carcass deflection; a non-finite input leaves the state as it was and gives zero
    /// forces.
    pub fn commit(&self, state: &mut TireState, input: &ContactInput, dt_s: f64) -> ContactForces {
        self.prepare(state, input, dt_s)
            .commit(input.omega_radps, state)
    }

    /// One wheel's contact for one step with everything worked out that does not depend on the
    /// wheel spin (`input.omega_radps` is not read): the slip angle, the relaxation lengths, the
    /// lateral Magic Formula. A tick predicts a wheel at its old spin for the driveline and then
    /// commits it at the new one; both through one `PreparedContact` give [`Self::predict`] and
    /// [`Self::commit`] bit for bit (those two are this), at about half the work of both.
    pub fn prepare(&self, state: &TireState, input: &ContactInput, dt_s: f64) -> PreparedContact {
        let kind = prepared_kind(state, input);
        if kind != Prepared::Ready {
            return PreparedContact {
                old: *state,
                kind,
                ..PreparedContact::default()
            };
        }
        let c = &self.coefficients;
        let (road, load, kinematics) = road_load_and_kinematics(c, input);
        let slip = SpinFree::at_load(c, state, &load, road, &kinematics, dt_s);
        // One flat struct built in one expression from inlined constructors, so its few hundred
        // bytes are written where the caller keeps them: an enum holding them was built on the
        // stack and copied twice (two memcpy calls of 312 bytes per wheel and tick). (Written
        // field by field instead, as `prepare_into` does, the returned one is cleared first
        // and costs more.)
        PreparedContact {
            old: *state,
            kind,
            mf: AtSlipAngle::at(
                c,
                &load,
                true,
                road,
                slip.alpha_rad(),
                input.camber_rad,
                slip.shift_scale(),
            ),
            slip,
        }
    }

    /// [`Self::prepare`] written into `prepared` (whatever it held): the same contact bit for
    /// bit. A caller that keeps one `PreparedContact` per wheel saves the copy of a returned
    /// one (a memcpy of its few hundred bytes per wheel and tick), and each part is stored
    /// where it is kept as soon as it is known: built whole and stored at the end, every
    /// number worked out before the Magic Formula's libm calls is saved on the stack across
    /// them and copied over afterwards (a load and a store per field and wheel).
    pub fn prepare_into(
        &self,
        state: &TireState,
        input: &ContactInput,
        dt_s: f64,
        prepared: &mut PreparedContact,
    ) {
        let kind = prepared_kind(state, input);
        prepared.old = *state;
        prepared.kind = kind;
        if kind != Prepared::Ready {
            prepared.slip = SpinFree::default();
            prepared.mf = AtSlipAngle::default();
            return;
        }
        let c = &self.coefficients;
        let (road, load, kinematics) = road_load_and_kinematics(c, input);
        prepared.slip = SpinFree::at_load(c, state, &load, road, &kinematics, dt_s);
        let (alpha_rad, shift_scale) = (prepared.slip.alpha_rad(), prepared.slip.shift_scale());
        prepared.mf.set_at(
            c,
            &load,
            true,
            road,
            alpha_rad,
            input.camber_rad,
            shift_scale,
        );
    }

    /// Combined-slip steady-state Magic Formula forces `(fx_n, fy_n)` at zero camber, in the
    /// conventions of this module (`alpha_rad` positive when sliding left gives `fy_n < 0`).
    pub fn steady_state(&self, fz_n: f64, kappa: f64, alpha_rad: f64) -> (f64, f64) {
        let m = combined_forces(&self.coefficients, fz_n, kappa, alpha_rad, 0.0);
        (m.fx_n, m.fy_n)
    }

    /// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)`, floored at
    /// `slip::MIN_RELAXATION_LENGTH_M`.
    pub fn relaxation_lengths_m(&self, fz_n: f64) -> (f64, f64) {
        slip::relaxation_lengths_m(&self.coefficients, fz_n)
    }

    /// MF 5.2 relaxation lengths `(sigma_kappa_m, sigma_alpha_m)` at a camber `gamma_rad` (which
    /// shortens sigma_alpha by `1 - PKY3 |gamma|`), floored as [`Self::relaxation_lengths_m`].
    pub fn relaxation_lengths_cambered_m(&self, fz_n: f64, gamma_rad: f64) -> (f64, f64) {
        slip::relaxation_lengths_cambered_m(&self.coefficients, fz_n, gamma_rad)
    }

    /// The speed below which the low-speed damping, wind-up cap and shift fade act, m/s: the
    /// file's `VXLOW`, else `slip::DEFAULT_VXLOW_MPS` (see the `slip` module).
    pub fn low_speed_threshold_mps(&self) -> f64 {
        slip::low_speed_threshold_mps(&self.coefficients)
    }
}

/// What a contact does with these inputs (see [`TireModel::prepare`]).
#[inline(always)]
fn prepared_kind(state: &TireState, input: &ContactInput) -> Prepared {
    // `x - x` is +0 for every finite x and NaN for an infinity or a NaN, and a sum with a NaN
    // in it is NaN: the sum is zero exactly when all eight are finite. One comparison instead
    // of eight classifications (about 25 instructions less per wheel and tick).
    #[allow(clippy::eq_op)] // `x - x` is the point
    let finite = (input.fz_n - input.fz_n)
        + (input.vx_mps - input.vx_mps)
        + (input.vy_mps - input.vy_mps)
        + (input.effective_radius_m - input.effective_radius_m)
        + (input.camber_rad - input.camber_rad)
        + (input.friction_scale - input.friction_scale)
        + (state.deflection_x_m - state.deflection_x_m)
        + (state.deflection_y_m - state.deflection_y_m)
        == 0.0;
    if !finite {
        Prepared::Keep
    } else if input.fz_n <= 0.0 {
        Prepared::Reset
    } else if input.friction_scale <= 0.0 {
        // no friction at all is not a road; the force it would give is none
        Prepared::Keep
    } else {
        Prepared::Ready
    }
}

/// The road's friction factors, the load point and the slip step's kinematics of a usable
/// input. The road's friction scale multiplies LMUX and LMUY (MF-Tyre's scaling factors for a
/// change of surface); the two products are carried to where they are read instead of a
/// scaled copy of the whole set. The load point is shared by the relaxation lengths and the
/// Magic Formula (the load is finite and positive here, the camber finite).
#[inline(always)]
fn road_load_and_kinematics(
    c: &MfCoefficients,
    input: &ContactInput,
) -> (RoadFriction, LoadPoint, SlipKinematics) {
    let kinematics = SlipKinematics {
        vx_mps: input.vx_mps,
        vy_mps: input.vy_mps,
        omega_radps: f64::NAN, // not read by `SpinFree`
        effective_radius_m: input.effective_radius_m,
        camber_rad: input.camber_rad,
    };
    (
        RoadFriction::of(c, input.friction_scale),
        LoadPoint::new(c, input.fz_n),
        kinematics,
    )
}

/// The spin-free part of one wheel's step (see [`TireModel::prepare`]), a tick's state: it
/// holds the state it was made from, so [`Self::commit`] writes what `TireModel::commit` would.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedContact {
    old: TireState,
    kind: Prepared,
    /// The slip step's spin-free part; read only when `kind` is `Ready` (else a default).
    slip: SpinFree,
    /// The Magic Formula's kappa-free part; read only when `kind` is `Ready` (else a default).
    mf: AtSlipAngle,
}

impl Default for PreparedContact {
    /// A contact that transmits nothing and keeps a default state, for callers that prepare
    /// into a kept one ([`TireModel::prepare_into`]).
    fn default() -> Self {
        Self {
            old: TireState::default(),
            kind: Prepared::Keep,
            slip: SpinFree::default(),
            mf: AtSlipAngle::default(),
        }
    }
}

/// What a prepared wheel does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Prepared {
    /// An input is unusable: zero forces, the state kept.
    Keep,
    /// No load: zero forces, the deflection lost.
    Reset,
    /// A wheel on the road.
    Ready,
}

impl PreparedContact {
    /// [`TireModel::predict`] at wheel spin `omega_radps`: the forces and the implicit slope.
    pub fn predict(&self, omega_radps: f64) -> ContactForces {
        self.at_spin(omega_radps, true).0
    }

    /// `self.predict(omega_radps)`'s `(fx_n, dfx_domega)` alone, the same numbers bit for bit,
    /// without the lateral force the driveline does not need.
    pub fn predict_longitudinal(&self, omega_radps: f64) -> (f64, f64) {
        let Some(s) = self.slips(omega_radps) else {
            return (0.0, 0.0);
        };
        self.fx_and_slope(&s)
    }

    /// [`TireModel::commit`] at wheel spin `omega_radps`: the forces, and `state` advanced.
    pub fn commit(&self, omega_radps: f64, state: &mut TireState) -> ContactForces {
        // The state update does not need the implicit slope: skip its extra work.
        let (forces, next) = self.at_spin(omega_radps, false);
        *state = next;
        forces
    }

    /// The wheel's slips at this spin, `None` (zero forces) when the contact transmits nothing.
    fn slips(&self, omega_radps: f64) -> Option<slip::SlipStep> {
        (self.kind == Prepared::Ready && omega_radps.is_finite())
            .then(|| self.slip.at_spin(omega_radps))
    }

    /// `(fx_n, dfx/domega)` at the slips `s`: the Magic Formula's dFx/dkappa in closed form
    /// (see `AtSlipAngle::fx_and_slope`) times the slip step's dkappa/domega. A one-sided
    /// difference did this before: a second evaluation of Fx per wheel and tick, and ~1e-6
    /// relative off the derivative.
    fn fx_and_slope(&self, s: &slip::SlipStep) -> (f64, f64) {
        if s.dkappa_domega == 0.0 {
            return (self.mf.fx_n(s.kappa), 0.0);
        }
        let (fx_n, dfx_dkappa) = self.mf.fx_and_slope(s.kappa);
        (fx_n, dfx_dkappa * s.dkappa_domega)
    }

    fn at_spin(&self, omega_radps: f64, with_derivative: bool) -> (ContactForces, TireState) {
        let Some(s) = self.slips(omega_radps) else {
            let state = match self.kind {
                // a non-finite spin is an unusable input, whatever the load
                Prepared::Reset if omega_radps.is_finite() => TireState::default(),
                _ => self.old,
            };
            return (ContactForces::default(), state);
        };
        let (fx_n, fy_n) = self.mf.fx_fy(s.kappa);
        let dfx_domega = if with_derivative {
            self.fx_and_slope(&s).1
        } else {
            0.0
        };
        let forces = ContactForces {
            fx_n,
            fy_n,
            kappa: s.kappa,
            alpha_rad: s.alpha_rad,
            dfx_domega,
        };
        (forces, s.next)
    }
}

#[cfg(test)]
mod golden;

#[cfg(test)]
mod tests {
    use super::*;

    const RE: f64 = 0.3;

    fn model() -> TireModel {
        TireModel::default()
    }

    fn input(fz: f64, vx: f64, vy: f64, omega: f64) -> ContactInput {
        ContactInput {
            fz_n: fz,
            vx_mps: vx,
            vy_mps: vy,
            omega_radps: omega,
            effective_radius_m: RE,
            camber_rad: 0.0,
            friction_scale: 1.0,
        }
    }

    #[test]
    fn sign_conventions() {
        let m = model();
        let s = TireState::default();
        let dt = 0.01;
        // Driving: the wheel turns faster than it rolls.
        let drive = m.predict(&s, &input(4000.0, 20.0, 0.0, 75.0), dt);
        assert!(drive.fx_n > 0.0 && drive.kappa > 0.0);
        let brake = m.predict(&s, &input(4000.0, 20.0, 0.0, 60.0), dt);
        assert!(brake.fx_n < 0.0 && brake.kappa < 0.0);
        // Contact point sliding to the right: force to the left, ISO alpha negative.
        let right = m.predict(&s, &input(4000.0, 20.0, -1.0, 20.0 / RE), dt);
        assert!(right.fy_n > 0.0 && right.alpha_rad < 0.0);
        let left = m.predict(&s, &input(4000.0, 20.0, 1.0, 20.0 / RE), dt);
        assert!(left.fy_n < 0.0 && left.alpha_rad > 0.0);
        // steady_state uses the same signs.
        let (fx, fy) = m.steady_state(4000.0, 0.05, -0.05);
        assert!(fx > 0.0 && fy > 0.0);
    }

    /// Drives the state at constant kinematics for `distance_m` of travel.
    fn run(
        m: &TireModel,
        inp: &ContactInput,
        dt: f64,
        distance_m: f64,
    ) -> (TireState, ContactForces) {
        let mut state = TireState::default();
        let steps = (distance_m / (inp.vx_mps.abs() * dt)).ceil() as usize;
        let mut f = ContactForces::default();
        for _ in 0..steps {
            f = m.commit(&mut state, inp, dt);
        }
        (state, f)
    }

    #[test]
    fn transient_converges_to_steady_state() {
        let m = model();
        let fz = 4000.0;
        let vx = 20.0;
        let kappa = 0.05;
        let alpha = 3f64.to_radians();
        let inp = input(fz, vx, vx * alpha.tan(), vx * (1.0 + kappa) / RE);
        let (sigma_kappa, sigma_alpha) = m.relaxation_lengths_m(fz);
        let (fx_ss, fy_ss) = m.steady_state(fz, kappa, alpha);
        for dt in [1e-3, 1e-2] {
            // First order: after one relaxation length a slip has covered 63 % (MF 5.2: at any
            // slip level; the step-response test in `slip` checks this tightly).
            let small = input(fz, vx, 0.0, vx * 1.005 / RE);
            let (_, f1) = run(&m, &small, dt, sigma_kappa);
            let progress = f1.kappa / 0.005;
            assert!(
                (progress - 0.632).abs() < 0.03,
                "dt {dt}: progress after sigma {progress}"
            );
            // Within five relaxation lengths the forces are within 1 % of the Magic Formula's,
            let (_, f) = run(&m, &inp, dt, 5.0 * sigma_kappa.max(sigma_alpha));
            assert!(
                (f.fx_n - fx_ss).abs() < 1e-2 * fx_ss.abs(),
                "dt {dt}: {} vs {fx_ss}",
                f.fx_n
            );
            assert!(
                (f.fy_n - fy_ss).abs() < 1e-2 * fy_ss.abs(),
                "dt {dt}: {} vs {fy_ss}",
                f.fy_n
            );
            // and after twelve the slips are the kinematic ones.
            let (_, f) = run(&m, &inp, dt, 12.0 * sigma_kappa.max(sigma_alpha));
            assert!(
                (f.kappa - kappa).abs() < 1e-4 * kappa,
                "dt {dt}: kappa {}",
                f.kappa
            );
            assert!(
                (f.alpha_rad - alpha).abs() < 1e-4 * alpha,
                "dt {dt}: alpha {}",
                f.alpha_rad
            );
            assert!(
                (f.fx_n - fx_ss).abs() < 1e-4 * fx_ss.abs(),
                "dt {dt}: {} vs {fx_ss}",
                f.fx_n
            );
            assert!(
                (f.fy_n - fy_ss).abs() < 1e-4 * fy_ss.abs(),
                "dt {dt}: {} vs {fy_ss}",
                f.fy_n
            );
        }
        // Combined slip at these slips: about 2.7 kN of drive and 1.9 kN of side force to the right.
        assert!(fx_ss > 2500.0 && fx_ss < 3200.0, "fx {fx_ss}");
        assert!(fy_ss < -1700.0 && fy_ss > -2200.0, "fy {fy_ss}");
    }

    #[test]
    fn low_speed_damping_does_not_bias_the_steady_state() {
        // At half VXLOW the damping, the cap and the shift fade are active; the converged
        // practical slip must still equal the kinematic slip, and the forces the faded Magic
        // Formula at that slip.
        let m = model();
        let fz = 4000.0;
        let vx = 0.5 * m.low_speed_threshold_mps();
        let kappa = -0.04;
        let alpha = -2f64.to_radians();
        let inp = input(fz, vx, vx * alpha.tan(), vx * (1.0 + kappa) / RE);
        let (_, f) = run(&m, &inp, 1e-3, 12.0);
        assert!((f.kappa - kappa).abs() < 1e-6, "kappa {}", f.kappa);
        assert!((f.alpha_rad - alpha).abs() < 1e-6, "alpha {}", f.alpha_rad);
        let scale =
            1.0 - slip::low_speed_weight(vx, slip::low_speed_threshold_mps(&m.coefficients));
        let expected = combined_forces_scaled(&m.coefficients, fz, kappa, alpha, 0.0, scale);
        assert!((f.fx_n - expected.fx_n).abs() < 1e-3 * expected.fx_n.abs());
        assert!((f.fy_n - expected.fy_n).abs() < 1e-3 * expected.fy_n.abs());
    }

    /// The worst error of the implicit slope against a central difference of the committed Fx,
    /// relative to the slope's own scale at that wheel, `Kx dkappa/domega` (the slip stiffness
    /// through the slip step: the slope at zero slip), over loads, speeds, slip ratios (both
    /// sides of the peak, driving and braking), slip angles, cambers and road friction scales;
    /// `slope` gives the slope to test from the prepared contact and the spin. Also the force
    /// at the predicted spin must be the commit's, bit for bit. The central difference steps
    /// omega by 1e-6 relative (kappa by about 1e-7): its truncation error, about
    /// `(B dkappa)^2 / 6` with B up to ~50 on ice, and its rounding, about `eps Fx / (Kx
    /// dkappa)`, are both below 1e-9 of that scale.
    fn worst_slope_error(slope: impl Fn(&PreparedContact, f64) -> f64) -> (f64, String) {
        let m = model();
        let dt = 0.005;
        let mut worst = (0.0, String::new());
        let mut compared = 0;
        for fz in [1500.0, 4000.0, 7000.0] {
            for vx in [3.0, 12.0, 25.0] {
                for kappa in [-0.5, -0.1, -0.03, 0.01, 0.06, 0.15, 0.4] {
                    for alpha_deg in [-6.0f64, 0.0, 2.0, 9.0] {
                        for (camber, mu) in [(0.0, 1.0), (0.03, 1.0), (0.0, 0.5), (-0.02, 0.2)] {
                            let state = TireState {
                                deflection_x_m: 0.01 * kappa,
                                deflection_y_m: -0.001,
                            };
                            let omega = vx * (1.0 + kappa) / RE;
                            let inp = ContactInput {
                                camber_rad: camber,
                                friction_scale: mu,
                                ..input(fz, vx, vx * alpha_deg.to_radians().tan(), omega)
                            };
                            let prepared = m.prepare(&state, &inp, dt);
                            assert_eq!(prepared.kind, Prepared::Ready, "a wheel on the road");
                            let dkappa_domega = prepared.slip.at_spin(omega).dkappa_domega;
                            let kx = combined_forces(&m.coefficients, fz, 0.0, 0.0, 0.0).kx_n;
                            let scale = kx * dkappa_domega.abs();
                            let fx_at = |w: f64| {
                                let mut s = state;
                                let at = ContactInput {
                                    omega_radps: w,
                                    ..inp
                                };
                                m.commit(&mut s, &at, dt).fx_n
                            };
                            assert_eq!(prepared.predict_longitudinal(omega).0, fx_at(omega));
                            let h = 1e-6 * omega.abs();
                            let central = (fx_at(omega + h) - fx_at(omega - h)) / (2.0 * h);
                            let err = (slope(&prepared, omega) - central).abs() / scale;
                            if err > worst.0 {
                                worst = (
                                    err,
                                    format!(
                                        "Fz {fz} vx {vx} kappa {kappa} alpha {alpha_deg} deg \
                                         camber {camber} mu {mu}: slope vs central {central}"
                                    ),
                                );
                            }
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, 1008);
        worst
    }

    /// Regression: the slope was a one-sided difference of step 1e-7 in kappa, off by about
    /// `h/2` times the curve's curvature over the stiffness, 1e-7 to 1e-6 of the slope's scale
    /// (more on ice, where B is larger); the closed form is the derivative to rounding.
    #[test]
    fn implicit_slope_is_the_derivative_of_the_committed_force() {
        let (worst, at) = worst_slope_error(|p, omega| p.predict(omega).dfx_domega);
        assert!(worst < 1e-8, "largest error of the slope {worst:e} at {at}");
    }

    #[test]
    fn parked_wheel_transmits_nothing_and_stays_finite() {
        let m = model();
        for dt in [1e-3, 1e-2] {
            let mut state = TireState::default();
            let inp = input(4000.0, 0.0, 0.0, 0.0);
            for _ in 0..(10.0 / dt) as usize {
                let p = m.predict(&state, &inp, dt);
                assert!(p.dfx_domega.is_finite() && p.dfx_domega > 0.0);
                let f = m.commit(&mut state, &inp, dt);
                assert_eq!((f.fx_n, f.fy_n, f.kappa, f.alpha_rad), (0.0, 0.0, 0.0, 0.0));
            }
            assert_eq!(state, TireState::default());
            // A deflected tire on a held wheel keeps its (static friction) force; nothing grows.
            let mut state = TireState {
                deflection_x_m: 0.004,
                deflection_y_m: -0.004,
            };
            let first = m.commit(&mut state, &inp, dt);
            for _ in 0..(10.0 / dt) as usize {
                let f = m.commit(&mut state, &inp, dt);
                assert_eq!((f.fx_n, f.fy_n), (first.fx_n, first.fy_n));
            }
            assert!(first.fx_n > 400.0 && first.fy_n < -300.0, "{first:?}");
        }
    }

    /// Quarter car at rest: a wheel (J, Re) on a corner mass, both free, the tire starting wound
    /// up. The wheel is integrated implicitly through `dfx_domega` (as the driveline will), the
    /// mass explicitly. Returns the wound-up force `(fx, fy)` and per step `(fx, fy, u, v)`.
    fn settle_from_wound_up_tire(dt: f64) -> ((f64, f64), Vec<[f64; 4]>) {
        let m = model();
        let (j, mass) = (1.2, 400.0);
        let (mut vx, mut vy, mut omega) = (0.0, 0.0, 0.0);
        let mut state = TireState {
            deflection_x_m: 0.006,
            deflection_y_m: 0.006,
        };
        let wound = m.predict(&state, &input(4000.0, 0.0, 0.0, 0.0), 0.0);
        let mut trace = Vec::new();
        for _ in 0..(10.0 / dt).round() as usize {
            let p = m.predict(&state, &input(4000.0, vx, vy, omega), dt);
            // J (omega1 - omega)/dt = -Re (fx + dfx_domega (omega1 - omega))
            let omega1 = omega - dt * RE * p.fx_n / (j + dt * RE * p.dfx_domega);
            let f = m.commit(&mut state, &input(4000.0, vx, vy, omega1), dt);
            omega = omega1;
            vx += dt * f.fx_n / mass;
            vy += dt * f.fy_n / mass;
            assert!(
                f.fx_n.is_finite() && f.fy_n.is_finite() && omega.is_finite() && vx.is_finite()
            );
            trace.push([f.fx_n, f.fy_n, state.deflection_x_m, state.deflection_y_m]);
        }
        ((wound.fx_n, wound.fy_n), trace)
    }

    fn sign_flips(xs: impl Iterator<Item = f64>, floor: f64) -> usize {
        let signs: Vec<f64> = xs.filter(|x| x.abs() > floor).map(f64::signum).collect();
        signs.windows(2).filter(|w| w[0] != w[1]).count()
    }

    #[test]
    fn wound_up_tire_at_standstill_settles_without_oscillation() {
        for dt in [1e-3, 1e-2] {
            let ((fx0, fy0), trace) = settle_from_wound_up_tire(dt);
            // 6 mm of carcass deflection each way: about 700 N and 550 N.
            assert!(fx0 > 600.0 && fy0 > 450.0, "wound-up {fx0} {fy0}");
            let col = |i: usize| trace.iter().map(move |r| r[i]);
            // Decay: after 1 s below 1 % of the wound-up force, at 10 s negligible.
            let one_second = (1.0 / dt).round() as usize;
            assert!(
                trace[one_second..]
                    .iter()
                    .all(|r| r[0].abs() < 0.01 * fx0 && r[1].abs() < 0.01 * fy0),
                "dt {dt}"
            );
            let last = trace.last().unwrap();
            assert!(
                last[0].abs() < 1e-3 && last[1].abs() < 1e-3,
                "dt {dt}: {last:?}"
            );
            // The deflections die out monotonically, without crossing zero (no ringing)...
            for (i, start) in [(2, 0.006), (3, 0.006)] {
                let xs: Vec<f64> = col(i).collect();
                // Checked while the deflection is above 1e-6 of its start: below that the last
                // steps cross zero at the 1e-11 m level (the earlier model did too, at 1e-12 m),
                // which is rounding, not ringing.
                assert!(
                    xs.windows(2)
                        .filter(|w| w[0].abs() > 1e-6 * start)
                        .all(|w| w[1].abs() <= w[0].abs() + 1e-12),
                    "dt {dt}: column {i} grows"
                );
                assert_eq!(
                    sign_flips(xs.into_iter(), 1e-3 * start),
                    0,
                    "dt {dt}: column {i} rings"
                );
            }
            // ...and each force reverses at most once: the damper part c*T*du/dt of the carcass
            // force outlasts the spring part near the end, as in any overdamped spring-damper.
            assert!(sign_flips(col(0), 1e-3 * fx0) <= 1, "dt {dt}: fx rings");
            assert!(sign_flips(col(1), 1e-3 * fy0) <= 1, "dt {dt}: fy rings");
        }
    }

    /// A wheel spinning at twice the road speed `vx0` for 2 s, then without drive torque: a 1.2 kg
    /// m^2 wheel on a 400 kg corner mass, integrated as the driveline does. Returns the stored
    /// deflection at the release and the time until |Fx| < 5 % of Fz.
    fn release_after_wheelspin(vx0: f64, dt: f64) -> (f64, f64) {
        let m = model();
        let (j, mass) = (1.2, 400.0);
        let (mut vx, mut omega) = (vx0, 2.0 * vx0 / RE);
        let mut state = TireState::default();
        for _ in 0..(2.0 / dt) as usize {
            m.commit(&mut state, &input(4000.0, vx, 0.0, omega), dt);
        }
        let stored = state.deflection_x_m;
        let mut let_go_s = f64::NAN;
        for i in 1..=(2.0 / dt) as usize {
            let p = m.predict(&state, &input(4000.0, vx, 0.0, omega), dt);
            let omega1 = omega - dt * RE * p.fx_n / (j + dt * RE * p.dfx_domega);
            let f = m.commit(&mut state, &input(4000.0, vx, 0.0, omega1), dt);
            omega = omega1;
            vx += dt * f.fx_n / mass;
            if let_go_s.is_nan() && f.fx_n.abs() < 200.0 {
                let_go_s = i as f64 * dt;
            }
        }
        (stored, let_go_s)
    }

    #[test]
    fn force_lets_go_quickly_after_wheelspin_below_vxlow() {
        // Below VXLOW the wind-up cap holds the stored slip near the friction limit (at a quarter
        // of VXLOW, w = 0.85: 0.066 instead of the kinematic 1), so the tire stops pushing within
        // tens of milliseconds. (The earlier version of this test ran at 5 m/s, where MF 5.2 now
        // applies unchanged: see the next test. Its bound on the kinematic slip the wheel is
        // driven to is left out here: at 0.25 m/s of road speed any wheel oscillation is a large
        // kinematic slip, the earlier model's -2.6 included.)
        let m = model();
        let vx0 = 0.25 * m.low_speed_threshold_mps();
        let (sk, _) = m.relaxation_lengths_m(4000.0);
        for dt in [1e-3, 1e-2] {
            let (stored, let_go_s) = release_after_wheelspin(vx0, dt);
            assert!(stored < 0.1 * sk, "dt {dt}: stored {stored} m");
            assert!(
                let_go_s < 0.06,
                "dt {dt}: force below 5 % of Fz after {let_go_s} s"
            );
        }
    }

    #[test]
    fn above_vxlow_wheelspin_winds_up_the_full_mf52_slip() {
        // MF 5.2's relaxation length does not shrink with slip, so at 5 m/s a wheel spinning at
        // twice the road speed stores sigma_kappa * kappa = 0.74 m, and after the drive is cut the
        // tire keeps pushing while that unwinds (the earlier, slope-dependent model let go within
        // 60 ms; this one takes longer: that is MF 5.2's behaviour, documented in `slip`).
        let m = model();
        let (sk, _) = m.relaxation_lengths_m(4000.0);
        for dt in [1e-3, 1e-2] {
            let (stored, let_go_s) = release_after_wheelspin(5.0, dt);
            assert!(
                (stored - sk).abs() < 1e-4 * sk,
                "dt {dt}: stored {stored} m vs {sk}"
            );
            assert!(let_go_s.is_finite(), "dt {dt}: never lets go");
        }
    }

    #[test]
    fn dfx_domega_matches_finite_difference_of_predict() {
        let m = model();
        let cases = [
            // (state u, v, vx, vy, omega): rolling, driving, braking, low speed, standstill, reversing
            (0.0, 0.0, 20.0, 0.0, 20.0 / RE),
            (0.02, -0.01, 20.0, 0.8, 21.0 / RE),
            (-0.03, 0.0, 15.0, -0.5, 14.0 / RE),
            (0.005, 0.002, 1.5, 0.1, 1.6 / RE),
            (0.001, 0.0, 0.0, 0.0, 0.5),
            (0.0, 0.0, -3.0, 0.0, -3.1 / RE),
            // past the peak: locked-ish braking and wheelspin
            (-0.5, 0.0, 20.0, 0.0, 10.0 / RE),
            (0.4, 0.1, 10.0, 0.3, 16.0 / RE),
        ];
        for dt in [1e-3, 1e-2] {
            for &(u, v, vx, vy, omega) in &cases {
                let state = TireState {
                    deflection_x_m: u,
                    deflection_y_m: v,
                };
                let f = m.predict(&state, &input(4000.0, vx, vy, omega), dt);
                let h = 1e-4;
                let fp = m
                    .predict(&state, &input(4000.0, vx, vy, omega + h), dt)
                    .fx_n;
                let fm = m
                    .predict(&state, &input(4000.0, vx, vy, omega - h), dt)
                    .fx_n;
                let fd = (fp - fm) / (2.0 * h);
                assert!(
                    (f.dfx_domega - fd).abs() <= 1e-5 * fd.abs().max(1.0),
                    "dt {dt} case {:?}: analytic {} vs fd {fd}",
                    (u, v, vx, vy, omega),
                    f.dfx_domega
                );
                // The sign follows the slope of the curve at the practical slip.
                let slope_sign = (m.steady_state(4000.0, f.kappa + 1e-6, f.alpha_rad).0
                    - m.steady_state(4000.0, f.kappa - 1e-6, f.alpha_rad).0)
                    .signum();
                assert!(
                    f.dfx_domega == 0.0 || f.dfx_domega.signum() == slope_sign || vx.abs() < 5.0
                );
            }
        }
        // Deep in the slide the derivative is negative.
        let state = TireState {
            deflection_x_m: -0.5,
            deflection_y_m: 0.0,
        };
        assert!(
            m.predict(&state, &input(4000.0, 20.0, 0.0, 10.0 / RE), 0.01)
                .dfx_domega
                < 0.0
        );
        // Magnitude check in the linear range at 20 m/s, dt = 10 ms: Kx dt Re / (sigma + dt |Vx|).
        let f = m.predict(
            &TireState::default(),
            &input(4000.0, 20.0, 0.0, 20.0 / RE),
            0.01,
        );
        let (sk, _) = m.relaxation_lengths_m(4000.0);
        let kx = combined_forces(&m.coefficients, 4000.0, f.kappa, 0.0, 0.0).kx_n;
        let expected = kx * 0.01 * RE / (sk + 0.01 * 20.0);
        assert!(
            (f.dfx_domega - expected).abs() < 0.01 * expected,
            "{} vs {expected}",
            f.dfx_domega
        );
    }

    #[test]
    fn camber_reaches_the_magic_formula_and_thrusts_towards_the_lean() {
        // Rolling straight at 20 m/s, no slip, the wheel top leaning 3 deg to the tire's right
        // (gamma > 0, ISO): after the transient the forces are the Magic Formula's at that camber,
        // and the camber thrust points right (Fy below the upright tire's). PVY3 = -0.532 gives
        // about PVY3 * Fz * gamma = -111 N of it at Fz0 (plus the PHY3/PKY3/PEY4 terms).
        let m = model();
        let gamma = 3f64.to_radians();
        let upright = input(4000.0, 20.0, 0.0, 20.0 / RE);
        let leaning = ContactInput {
            camber_rad: gamma,
            ..upright
        };
        let (_, f0) = run(&m, &upright, 1e-3, 10.0);
        let (_, f) = run(&m, &leaning, 1e-3, 10.0);
        let expected = combined_forces(&m.coefficients, 4000.0, f.kappa, f.alpha_rad, gamma);
        assert_eq!((f.fx_n, f.fy_n), (expected.fx_n, expected.fy_n));
        let thrust = f.fy_n - f0.fy_n;
        assert!(
            thrust < -80.0 && thrust > -140.0,
            "camber thrust {thrust} N"
        );
        // Zero camber is the upright tire exactly.
        let f00 = m.predict(&TireState::default(), &upright, 1e-3);
        let f0c = m.predict(
            &TireState::default(),
            &ContactInput {
                camber_rad: 0.0,
                ..upright
            },
            1e-3,
        );
        assert_eq!(f00, f0c);
    }

    #[test]
    fn a_mirrored_tire_needs_its_camber_negated() {
        // The vehicle evaluates a right-hand tire in the mirrored (left-tire) frame: vy -> -vy,
        // fy -> -fy. For a tire without left/right asymmetry (conicity, ply steer and the other
        // odd terms zeroed) the mirrored evaluation must give the mirror image of the forces, and
        // it does only if the camber is negated as well: the mirror turns a lean to the right
        // into a lean to the left.
        let mut c = MfCoefficients::default();
        for odd in [
            &mut c.phy1,
            &mut c.phy2,
            &mut c.pvy1,
            &mut c.pvy2,
            &mut c.pey3,
            &mut c.rby3,
            &mut c.rhx1,
            &mut c.rvy1,
            &mut c.rvy2,
        ] {
            *odd = 0.0;
        }
        let m = TireModel::new(c);
        for (vy, omega, gamma_deg) in [(0.0, 20.0 / RE, 2.0), (0.7, 66.0, -3.0), (-1.2, 67.0, 4.0)]
        {
            let real = ContactInput {
                camber_rad: f64::to_radians(gamma_deg),
                ..input(4000.0, 20.0, vy, omega)
            };
            let mirrored = ContactInput {
                vy_mps: -vy,
                camber_rad: -real.camber_rad,
                ..real
            };
            let same_camber = ContactInput {
                camber_rad: real.camber_rad,
                ..mirrored
            };
            let (_, f) = run(&m, &real, 1e-3, 10.0);
            let (_, g) = run(&m, &mirrored, 1e-3, 10.0);
            let (_, h) = run(&m, &same_camber, 1e-3, 10.0);
            assert!(
                (g.fy_n + f.fy_n).abs() < 1e-9 * f.fy_n.abs().max(1.0),
                "{f:?} {g:?}"
            );
            assert!((g.fx_n - f.fx_n).abs() < 1e-9 * f.fx_n.abs().max(1.0));
            // Keeping the camber's sign in the mirrored frame would be wrong by twice the camber
            // thrust (2 |PVY3| Fz gamma = 149 N at 2 deg, less the kappa-induced RVY3 part).
            assert!((h.fy_n + f.fy_n).abs() > 100.0, "{f:?} {h:?}");
        }
    }

    #[test]
    fn no_load_and_bad_input_give_zero_forces() {
        let m = model();
        let mut state = TireState {
            deflection_x_m: 0.01,
            deflection_y_m: 0.01,
        };
        for fz in [0.0, -50.0] {
            let f = m.predict(&state, &input(fz, 0.0, 0.0, 0.0), 0.01);
            assert_eq!(f, ContactForces::default());
        }
        // Airborne: the carcass springs back.
        m.commit(&mut state, &input(0.0, 10.0, 1.0, 40.0), 0.01);
        assert_eq!(state, TireState::default());
        // NaN input: nothing happens to the state.
        let mut state = TireState {
            deflection_x_m: 0.01,
            deflection_y_m: 0.0,
        };
        let f = m.commit(&mut state, &input(4000.0, f64::NAN, 0.0, 0.0), 0.01);
        assert_eq!(f, ContactForces::default());
        assert_eq!(state.deflection_x_m, 0.01);
        // Tiny load and zero speed: finite.
        let f = m.predict(&state, &input(1e-6, 0.0, 0.0, 3.0), 0.01);
        assert!(f.fx_n.is_finite() && f.fy_n.is_finite() && f.dfx_domega.is_finite());
        // dt = 0: the forces of the current state, no motion.
        let mut s0 = state;
        m.commit(&mut s0, &input(4000.0, 10.0, 0.0, 40.0), 0.0);
        assert_eq!(s0, state);
    }

    #[test]
    fn predict_equals_commit_and_leaves_state() {
        let m = model();
        let state = TireState {
            deflection_x_m: 0.01,
            deflection_y_m: -0.02,
        };
        let inp = input(3500.0, 12.0, 0.3, 41.0);
        let p = m.predict(&state, &inp, 0.005);
        let mut s = state;
        let c = m.commit(&mut s, &inp, 0.005);
        // commit skips the implicit slope (nobody needs it after the step)
        assert_eq!(
            ContactForces {
                dfx_domega: 0.0,
                ..p
            },
            c
        );
        assert!(p.dfx_domega > 0.0);
        assert_ne!(s, state);
    }

    /// Steady forces at these practical slips on a road of friction scale `s`: the transient
    /// state driven for twelve relaxation lengths at constant kinematics.
    fn steady_on(m: &TireModel, s: f64, kappa: f64, alpha_rad: f64) -> ContactForces {
        let vx = 20.0;
        let inp = ContactInput {
            friction_scale: s,
            ..input(4000.0, vx, vx * alpha_rad.tan(), vx * (1.0 + kappa) / RE)
        };
        let (sk, sa) = m.relaxation_lengths_m(4000.0);
        run(m, &inp, 1e-3, 12.0 * sk.max(sa)).1
    }

    #[test]
    fn the_road_friction_scale_scales_the_peaks_and_keeps_the_slip_stiffness() {
        // MF 5.2 with LMUX, LMUY times s: Dx, Dy and SVx, SVy scale with s, Kx, Ky do not. The
        // default set has SVx = 0, so the Fx peak is s Dx; the Fy peak is s (Dy + SVy): both are
        // s times the dry peak, found here on a fine slip sweep through the contact API.
        let m = model();
        let peak = |s: f64, f: &dyn Fn(f64) -> f64, hi: f64| {
            // the grid's best point, then a golden-section search between its neighbours
            let at = |k: usize| s * hi * k as f64 / 200.0;
            let k = (1..=200)
                .max_by(|&a, &b| f(at(a)).abs().total_cmp(&f(at(b)).abs()))
                .unwrap();
            let (mut lo, mut up) = (at(k - 1), at(k + 1));
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..40 {
                let (a, b) = (up - g * (up - lo), lo + g * (up - lo));
                if f(a).abs() > f(b).abs() {
                    up = b;
                } else {
                    lo = a;
                }
            }
            f(0.5 * (lo + up)).abs()
        };
        let fx = |s: f64| move |kappa: f64| steady_on(&model(), s, kappa, 0.0).fx_n;
        let fy = |s: f64| move |alpha: f64| steady_on(&model(), s, 0.0, -alpha).fy_n;
        // the dry peaks lie below kappa 0.2 and alpha 16 degrees; on a road of scale s about s
        // times as far out (B = K / (C D) grows as D falls), so the sweep is scaled alike
        let dry_x = peak(1.0, &fx(1.0), 0.25);
        let dry_y = peak(1.0, &fy(1.0), 25f64.to_radians());
        assert!(dry_x > 4000.0 && dry_y > 3500.0, "{dry_x} {dry_y}");
        for s in [0.7, 0.25, 0.1] {
            let rx = peak(s, &fx(s), 0.25) / dry_x;
            let ry = peak(s, &fy(s), 25f64.to_radians()) / dry_y;
            assert!((rx - s).abs() < 1e-3 * s, "scale {s}: Fx peak ratio {rx}");
            assert!((ry - s).abs() < 1e-3 * s, "scale {s}: Fy peak ratio {ry}");
        }
        // The slip stiffnesses (the slopes at zero slip) are the same on ice as on dry asphalt.
        // The shifts SHx, SHy (unscaled) would put the ice curve's origin a third of its linear
        // range away from zero slip, so this part zeroes them (and SVx, SVy) to see the slope
        // itself, by central differences at +-1e-5.
        let mut c = MfCoefficients::default();
        for shift in [
            &mut c.phx1,
            &mut c.phx2,
            &mut c.pvx1,
            &mut c.pvx2,
            &mut c.phy1,
            &mut c.phy2,
            &mut c.pvy1,
            &mut c.pvy2,
            &mut c.rhx1,
            &mut c.rhy1,
            &mut c.rhy2,
            &mut c.rvy1,
            &mut c.rvy2,
        ] {
            *shift = 0.0;
        }
        let plain_tire = TireModel::new(c);
        let h = 1e-5;
        let slopes = |s: f64| {
            let (p, n) = (
                steady_on(&plain_tire, s, h, h),
                steady_on(&plain_tire, s, -h, -h),
            );
            ((p.fx_n - n.fx_n) / (2.0 * h), (p.fy_n - n.fy_n) / (2.0 * h))
        };
        let (dry, ice) = (slopes(1.0), slopes(0.1));
        assert!(dry.0 > 5e4 && dry.1.abs() > 3e4, "{dry:?}");
        assert!((ice.0 / dry.0 - 1.0).abs() < 0.01, "Kx {ice:?} {dry:?}");
        assert!((ice.1 / dry.1 - 1.0).abs() < 0.01, "Ky {ice:?} {dry:?}");
        // exactly 1 is the tire as it was; no friction gives no force and keeps the state
        let unit = steady_on(&m, 1.0, 0.05, 0.02);
        let plain = {
            let vx = 20.0;
            let inp = input(4000.0, vx, vx * 0.02f64.tan(), vx * 1.05 / RE);
            let (sk, sa) = m.relaxation_lengths_m(4000.0);
            run(&m, &inp, 1e-3, 12.0 * sk.max(sa)).1
        };
        assert_eq!(unit, plain);
        let none = m.predict(
            &TireState::default(),
            &ContactInput {
                friction_scale: 0.0,
                ..input(4000.0, 20.0, 1.0, 70.0)
            },
            1e-3,
        );
        assert_eq!(none, ContactForces::default());
    }
}
