//! What a step takes and gives back: the linearised load on a shaft ([`LinearLoad`]) and the
//! step's report ([`StepReport`]).

/// Linearised external load on one shaft: `T(w) = torque_nm + slope * (w - w_now)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LinearLoad {
    /// Load torque T0 at the current speed `w_now` (N m).
    pub torque_nm: f64,
    /// dT/dw in N m per rad/s. Must be <= 0 (a load that feeds energy back as speed grows is not
    /// implicit-stable and is clamped to 0).
    pub slope_nm_per_radps: f64,
}

impl LinearLoad {
    /// A constant load torque `torque_nm` (N m), slope 0.
    pub fn constant(torque_nm: f64) -> Self {
        Self {
            torque_nm,
            slope_nm_per_radps: 0.0,
        }
    }
}

/// What one step did, for telemetry and for the power-balance checks.
#[derive(Debug, Clone, Default)]
pub struct StepReport {
    /// Shaft accelerations (rad/s^2) over the step.
    pub accel: Vec<f64>,
    /// Multipliers of the ideal constraints, in the order of `Network::constraints`.
    pub constraint_forces: Vec<f64>,
    /// The external torque each shaft actually received (the linearised load at the new speed), N m.
    pub applied_torque_nm: Vec<f64>,
    /// Sum of external torque times mid-step speed (W).
    pub external_power_w: f64,
    /// Rate of change of kinetic energy over the step (W).
    pub kinetic_energy_rate_w: f64,
    /// Power dissipated in the friction elements (W), >= 0.
    pub friction_dissipation_w: f64,
    /// Power each friction element dissipated (W, >= 0, in the order of `Network::friction`):
    /// its torque times its mid-step relative speed, the slip power of a brake or clutch.
    pub friction_power_w: Vec<f64>,
    /// Power each shaft's external load delivered (W, in network order): applied torque times
    /// mid-step speed. Their sum is `external_power_w`.
    pub shaft_power_w: Vec<f64>,
    /// Active-set passes the stick/slip decision needed.
    pub friction_passes: usize,
    /// The stick/slip search hit its pass limit with a state still changing: the step used the
    /// last pass's solution, whose friction states may be inconsistent (a stuck element over its
    /// capacity, or a sliding one whose relative speed reversed).
    pub unsettled: bool,
    /// The KKT system had no solution (a non-finite entry, or singular and inconsistent, so even
    /// the SVD least-squares solution leaves a residual): the step kept the speeds (zero
    /// accelerations) and its numbers mean nothing.
    pub solve_failed: bool,
}

impl StepReport {
    /// external - (kinetic energy rate + dissipation): zero up to rounding when power balances.
    pub fn power_residual_w(&self) -> f64 {
        self.external_power_w - self.kinetic_energy_rate_w - self.friction_dissipation_w
    }
}
