//! Friction elements: a clutch between two shafts or a brake from a shaft to the housing.
//!
//! Model: dry (Coulomb) friction of a multi-plate element, `T = mu * r_eff * n_faces * F` (the standard
//! disc-clutch torque formula with the uniform-wear effective radius), with an explicit
//! Stuck / Forward / Backward state machine as in the Modelica Standard Library's
//! `Modelica.Mechanics.Rotational.Components.Clutch`. A sliding element applies its kinetic torque
//! against the relative speed; a stuck one applies whatever torque keeps the relative speed zero, up to
//! its static capacity. The states are decided inside the implicit velocity-level step (see
//! [`super::solve`]), so an element at zero relative speed never chatters, at any step size.

use super::network::ShaftId;
use super::params::{ParamError, positive};

/// Coulomb friction law of a multi-plate clutch or brake.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrictionLaw {
    /// Kinetic (sliding) friction coefficient mu in `T = mu r_eff n F` (dimensionless).
    pub mu_kinetic: f64,
    /// Static (breakaway) friction coefficient (dimensionless), >= `mu_kinetic`.
    pub mu_static: f64,
    /// Effective friction radius r_eff (m), the uniform-wear mean radius of the plates.
    pub effective_radius_m: f64,
    /// Number of friction faces n of the plate pack.
    pub friction_faces: u32,
}

impl FrictionLaw {
    /// Maximum press-on force of brakes B1 and B2 (N), the paper's Appendix Table A1.
    pub const PAPER_MAX_FORCE_N: f64 = 7200.0;
    /// Braking torque at that force (N m), the paper's Appendix Table A1.
    pub const PAPER_MAX_TORQUE_NM: f64 = 230.0;

    /// The paper's actuator: 7200 N press-on force gives 230 N m (kinetic). Four faces of a wet
    /// plate pack (mu = 0.10, a typical paper-on-steel value in ATF) at r_eff = 79.9 mm; static
    /// friction 10 % above kinetic, so that breakaway needs slightly more than sliding sustains.
    pub fn paper_default() -> Self {
        let mu_kinetic = 0.10;
        let friction_faces = 4;
        Self {
            mu_kinetic,
            mu_static: 1.1 * mu_kinetic,
            effective_radius_m: Self::PAPER_MAX_TORQUE_NM
                / (Self::PAPER_MAX_FORCE_N * mu_kinetic * f64::from(friction_faces)),
            friction_faces,
        }
    }

    /// Checks every field; errors name it as `{prefix}.field`.
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        positive(&format!("{prefix}.mu_kinetic"), self.mu_kinetic)?;
        positive(
            &format!("{prefix}.effective_radius_m"),
            self.effective_radius_m,
        )?;
        if !(self.mu_static.is_finite() && self.mu_static >= self.mu_kinetic) {
            return Err(ParamError::new(
                &format!("{prefix}.mu_static"),
                self.mu_static,
                "a finite number >= mu_kinetic",
            ));
        }
        if self.friction_faces == 0 {
            return Err(ParamError::new(
                &format!("{prefix}.friction_faces"),
                self.friction_faces,
                "an integer >= 1",
            ));
        }
        Ok(())
    }

    /// Kinetic torque capacity (N m) at press-on force `force_n`.
    pub fn kinetic_torque_nm(&self, force_n: f64) -> f64 {
        self.mu_kinetic
            * self.effective_radius_m
            * f64::from(self.friction_faces)
            * force_n.max(0.0)
    }

    /// Static (breakaway) torque capacity (N m) at press-on force `force_n`.
    pub fn static_torque_nm(&self, force_n: f64) -> f64 {
        self.mu_static * self.effective_radius_m * f64::from(self.friction_faces) * force_n.max(0.0)
    }
}

impl Default for FrictionLaw {
    fn default() -> Self {
        Self::paper_default()
    }
}

/// Slip state of a friction element. `Forward` means the relative speed `w_a - w_b` is positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum SlipState {
    /// No press-on force: the element transmits nothing.
    #[default]
    Open,
    /// Sliding with `w_a - w_b > 0`: kinetic torque `mu_k r_eff n F` opposes the relative speed.
    Forward,
    /// Relative speed held at zero: it passes the torque that keeps it so, up to static capacity.
    Stuck,
    /// Sliding with `w_a - w_b < 0`: kinetic torque opposes the relative speed.
    Backward,
}

impl SlipState {
    /// Short name for displays and CSV: "open", "slip+", "stuck", "slip-".
    pub fn label(self) -> &'static str {
        match self {
            SlipState::Open => "open",
            SlipState::Forward => "slip+",
            SlipState::Stuck => "stuck",
            SlipState::Backward => "slip-",
        }
    }

    /// Signed direction of the kinetic torque's relative speed (+1, -1), 0 for open or stuck.
    pub fn slip_sign(self) -> f64 {
        match self {
            SlipState::Forward => 1.0,
            SlipState::Backward => -1.0,
            _ => 0.0,
        }
    }
}

/// A clutch (between shafts `a` and `b`) or a brake (`b = None`: to the housing).
/// Positive element torque acts on `a` negatively and on `b` positively, i.e. it opposes a positive
/// relative speed `w_a - w_b`.
#[derive(Debug, Clone)]
pub struct FrictionElement {
    /// Display name (B1, B2, C1, C2).
    pub name: String,
    /// First shaft: the relative speed is `w_a - w_b`.
    pub a: ShaftId,
    /// Second shaft, or `None` for a brake to the housing (`w_b = 0`).
    pub b: Option<ShaftId>,
    /// Its Coulomb friction law.
    pub law: FrictionLaw,
    /// Press-on force command (N), set each tick by the actuator command.
    pub force_n: f64,
    /// Slip state the last step ended in.
    pub state: SlipState,
    /// Torque the element transmitted in the last step (N m), signed as described above.
    pub torque_nm: f64,
}

impl FrictionElement {
    /// An open clutch (no press-on force) between shafts `a` and `b`.
    pub fn clutch(name: &str, a: ShaftId, b: ShaftId, law: FrictionLaw) -> Self {
        Self::new(name, a, Some(b), law)
    }

    /// An open brake (no press-on force) from shaft `a` to the housing.
    pub fn brake(name: &str, a: ShaftId, law: FrictionLaw) -> Self {
        Self::new(name, a, None, law)
    }

    fn new(name: &str, a: ShaftId, b: Option<ShaftId>, law: FrictionLaw) -> Self {
        Self {
            name: name.to_string(),
            a,
            b,
            law,
            force_n: 0.0,
            state: SlipState::Open,
            torque_nm: 0.0,
        }
    }

    /// Relative speed `w_a - w_b` (rad/s).
    pub fn relative_speed(&self, w: &[f64]) -> f64 {
        w[self.a.0] - self.b.map_or(0.0, |b| w[b.0])
    }

    /// Whether it is a brake (no second shaft: grounded to the housing).
    pub fn is_brake(&self) -> bool {
        self.b.is_none()
    }

    /// Its state after one active-set pass of a step: stuck, it breaks away in the direction it
    /// is pushed when its holding torque `holding_nm` (its multiplier; read only when stuck)
    /// exceeds its static capacity; sliding, it sticks when its relative speed at the pass's
    /// end-of-step speeds `w_new` has reversed.
    #[inline]
    fn state_after_pass(&self, holding_nm: f64, w_new: &[f64]) -> SlipState {
        match self.state {
            SlipState::Stuck => {
                if holding_nm.abs() > self.law.static_torque_nm(self.force_n) {
                    if holding_nm > 0.0 {
                        SlipState::Forward
                    } else {
                        SlipState::Backward
                    }
                } else {
                    SlipState::Stuck
                }
            }
            SlipState::Forward if self.relative_speed(w_new) < 0.0 => SlipState::Stuck,
            SlipState::Backward if self.relative_speed(w_new) > 0.0 => SlipState::Stuck,
            s => s,
        }
    }
}

/// One active-set pass over `friction` ([`FrictionElement::state_after_pass`] for each), the
/// stuck elements' holding torques `stuck_holding_nm` in network order (the order of their rows
/// in G): whether any state changed.
pub(super) fn apply_pass(
    friction: &mut [FrictionElement],
    stuck_holding_nm: &[f64],
    w_new: &[f64],
) -> bool {
    let mut changed = false;
    let mut row = 0;
    for f in friction {
        let holding_nm = if f.state == SlipState::Stuck {
            row += 1;
            stuck_holding_nm[row - 1]
        } else {
            0.0
        };
        let next = f.state_after_pass(holding_nm, w_new);
        if next != f.state {
            f.state = next;
            changed = true;
        }
    }
    changed
}
