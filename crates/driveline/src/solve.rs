//! Time stepping of a [`Network`]: accelerations and internal torques solved together.
//!
//! Model: the constrained rigid-body equations in Lagrange-multiplier form (the paper's equation 7 is
//! one instance)
//!
//! ```text
//!     M a + G^T lambda = T,      G a = 0
//! ```
//!
//! discretised at the velocity level with the semi-implicit (symplectic) Euler scheme used by rapier and
//! most game physics: `a = (w+ - w) / h`. Three refinements make it robust:
//! * The constraint rows are imposed on the NEW speeds, `G w+ = 0` (right-hand side `-G w / h`), which
//!   projects any rounding drift away every step: the violation stays at rounding level forever.
//! * Each shaft may carry a linearised external load `T(w) = T0 + D (w - w0)`; the slope `D` (N m s/rad,
//!   negative for a tire near peak slip stiffness) is taken implicitly, `(M - h D)`, so a wheel with a
//!   steep torque-vs-speed slope is stable at any step (backward Euler in that term).
//! * Friction elements that are stuck add a row `w_a+ - w_b+ = 0` whose multiplier is the element
//!   torque; sliding ones apply their kinetic torque. The stick/slip states are found by a few
//!   active-set passes inside the step (a box-constrained velocity-level LCP, solved by
//!   enumeration-free pivoting because an element's state only changes in the consistent direction).

use nalgebra::{DMatrix, DVector};

use super::friction::{SlipState, apply_pass};
use super::lu::{
    STRUCTURED_MAX_DIM, amax, for_each_bit, lu_factor_dense, lu_factor_structured, lu_solve,
    residual_amax, residual_amax_structured, row_bit,
};
use super::network::Network;
use super::schur::{SchurBuffers, solve_reduced, solve_reduced_sparse};
use super::small_step::SmallStep;
use super::sparse::SparseKkt;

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

/// Result of one KKT solve: accelerations and multipliers (ideal constraints, then stuck elements).
/// Its vectors are reused from solve to solve (see [`StepScratch`]).
#[derive(Debug, Clone, Default)]
struct KktSolution {
    accel: Vec<f64>,
    multipliers: Vec<f64>,
    /// No solution was found: `accel` and `multipliers` are zero.
    failed: bool,
}

/// The KKT system of one solve and its LU factors, in column-major order (nalgebra's), kept so a
/// solve allocates nothing once the sizes have been seen.
#[derive(Debug, Clone, Default)]
struct KktBuffers {
    /// `[M - h D, G^T; G, 0]`, `dim x dim`.
    k: Vec<f64>,
    rhs: Vec<f64>,
    /// The LU factors of `k` (L below the diagonal, unit diagonal implied; U on and above it).
    lu: Vec<f64>,
    /// The row swaps of the partial pivoting, in the order they were made.
    swaps: Vec<(usize, usize)>,
    /// The rows of one LU column's nonzero multipliers (the dense port's buffer).
    nonzero_rows: Vec<usize>,
    /// Which entries of `k` the assembly wrote (one row mask per column, see the `lu` module);
    /// empty when `dim > STRUCTURED_MAX_DIM` (then the dense port runs).
    pattern: Vec<u64>,
    /// `pattern` grown by the LU's fill-in.
    lu_pattern: Vec<u64>,
    /// Solve with the dense port only (no pattern): the tests' oracle for the structured LU.
    dense_only: bool,
    /// Solve with the full structured LU, never the reduced system: the tests' oracle for it.
    full_only: bool,
    /// Try the reduced system on the dense matrix (as the solver did before [`SparseKkt`]), not
    /// on the blocks: the tests' oracle for the sparse path.
    dense_schur: bool,
    /// H and G held apart, for the reduced system.
    sparse: SparseKkt,
    /// The reduced (Schur complement) system.
    schur: SchurBuffers,
    /// The last solve's answer came from the reduced system (for the tests).
    reduced: bool,
    /// The solution, then `K x` for the residual check.
    x: Vec<f64>,
    kx: Vec<f64>,
}

impl KktBuffers {
    /// Empties the buffers with capacity for a system of size `max_dim` (which allocates only
    /// the first time).
    fn clear_for(&mut self, max_dim: usize) {
        for v in [&mut self.k, &mut self.lu] {
            v.clear();
            v.reserve(max_dim * max_dim);
        }
        for v in [&mut self.rhs, &mut self.x, &mut self.kx] {
            v.clear();
            v.reserve(max_dim);
        }
        self.swaps.clear();
        self.swaps.reserve(max_dim);
        self.nonzero_rows.clear();
        self.nonzero_rows.reserve(max_dim);
        for v in [&mut self.pattern, &mut self.lu_pattern] {
            v.clear();
            v.reserve(max_dim);
        }
        self.schur.clear_for(max_dim);
    }
}

/// Buffers a [`Network`] keeps between steps so that a step allocates nothing after the first
/// one: the vectors of the stick/slip passes, the KKT system and its solution. They carry no
/// state from one step to the next (every step overwrites what it reads).
#[derive(Debug, Clone, Default)]
pub(super) struct StepScratch {
    loads: Vec<LinearLoad>,
    with_slip: Vec<LinearLoad>,
    stuck: Vec<usize>,
    solved_with: Vec<SlipState>,
    w_new: Vec<f64>,
    w_old: Vec<f64>,
    w_mid: Vec<f64>,
    kkt: KktBuffers,
    sol: KktSolution,
    /// The fixed-size buffers of the small step ([`super::small_step`]), boxed on the first step
    /// (a few kB: a `Network` is moved and cloned whole); taken out for a step and put back.
    small: Option<Box<SmallStep>>,
    /// Step by the general path alone, never the small one: the tests' oracle for it.
    general_only: bool,
    /// Passes of the general step whose solve the reduced system answered (for the tests).
    #[cfg(test)]
    reduced_solves: usize,
}

/// Active-set passes a step may take before it accepts the last one (and flags it unsettled). An
/// element changes state at most once per direction in a consistent search, so a TVD's two
/// actuators settle in two or three passes; 16 leaves a wide margin.
pub(super) const MAX_FRICTION_PASSES: usize = 16;

impl Network {
    /// Accelerations and internal forces for speeds that satisfy the constraints, with the given
    /// external torques and the friction elements in their current states. This is exactly the
    /// paper's equation (7) when the network is the Rav-TVD of the paper's Table 2.
    pub fn solve_accelerations(&self, torques_nm: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.shaft_count();
        let w = vec![0.0; n];
        let loads: Vec<LinearLoad> = torques_nm
            .iter()
            .map(|&t| LinearLoad::constant(t))
            .collect();
        let stuck = self.stuck_elements();
        let mut sol = KktSolution::default();
        self.solve_kkt(
            &mut KktBuffers::default(),
            &mut sol,
            &w,
            &loads,
            &stuck,
            1.0,
            0.0,
        );
        let m = self.constraints.len();
        (sol.accel, sol.multipliers[..m].to_vec())
    }

    /// The effective inertia (kg m^2) seen at `shaft` through the constraints and the currently stuck
    /// friction elements: 1 / (response acceleration to a unit torque there).
    pub fn reduced_inertia_kgm2(&self, shaft: usize) -> f64 {
        let n = self.shaft_count();
        let mut loads = vec![LinearLoad::default(); n];
        loads[shaft].torque_nm = 1.0;
        let stuck = self.stuck_elements();
        let mut sol = KktSolution::default();
        self.solve_kkt(
            &mut KktBuffers::default(),
            &mut sol,
            &vec![0.0; n],
            &loads,
            &stuck,
            1.0,
            0.0,
        );
        let a = sol.accel[shaft];
        if a > 0.0 { 1.0 / a } else { f64::INFINITY }
    }

    /// Indices of the friction elements that are stuck now.
    fn stuck_elements(&self) -> Vec<usize> {
        (0..self.friction.len())
            .filter(|&k| self.friction[k].state == SlipState::Stuck)
            .collect()
    }

    /// Advances the speeds `w` (rad/s) by `dt_s` under the per-shaft loads, deciding stick/slip.
    pub fn step(&mut self, w: &mut [f64], loads: &[LinearLoad], dt_s: f64) -> StepReport {
        let mut report = StepReport::default();
        self.step_into(w, loads, dt_s, &mut report);
        report
    }

    /// [`Network::step`] writing into `report`, whose vectors are reused: once the network has
    /// been stepped, a step allocates nothing (the per-tick path of the simulation).
    pub fn step_into(
        &mut self,
        w: &mut [f64],
        loads: &[LinearLoad],
        dt_s: f64,
        report: &mut StepReport,
    ) {
        self.step_with_pass_limit_into(w, loads, dt_s, MAX_FRICTION_PASSES, report);
    }

    /// [`Network::step`] with at most `max_passes` (>= 1) stick/slip passes.
    #[cfg(test)]
    pub(super) fn step_with_pass_limit(
        &mut self,
        w: &mut [f64],
        loads: &[LinearLoad],
        dt_s: f64,
        max_passes: usize,
    ) -> StepReport {
        let mut report = StepReport::default();
        self.step_with_pass_limit_into(w, loads, dt_s, max_passes, &mut report);
        report
    }

    fn step_with_pass_limit_into(
        &mut self,
        w: &mut [f64],
        loads: &[LinearLoad],
        dt_s: f64,
        max_passes: usize,
        report: &mut StepReport,
    ) {
        let n = self.shaft_count();
        assert_eq!(w.len(), n, "speed vector length must equal the shaft count");
        assert_eq!(
            loads.len(),
            n,
            "load vector length must equal the shaft count"
        );
        let kkt = &self.scratch.kkt;
        let oracle = kkt.dense_only | kkt.full_only | kkt.dense_schur | self.scratch.general_only;
        if !oracle {
            // The first step goes the general way below: it sizes the general solve's buffers
            // (for every stuck set), which the small step falls back on, so that no later step
            // allocates.
            if let Some(mut small) = self.scratch.small.take() {
                let done = self.small_step_into(&mut small, w, loads, dt_s, max_passes, report);
                self.scratch.small = Some(small);
                if done {
                    return;
                }
            } else {
                self.scratch.small = Some(Box::default());
            }
        }
        // Taken out for the step so the buffers and the network can be borrowed apart; put back
        // at the end (moving the vectors, not their contents).
        let mut s = std::mem::take(&mut self.scratch);
        s.stuck.clear();
        s.stuck.reserve(self.friction.len());
        s.loads.clear();
        s.loads.extend(loads.iter().map(|l| LinearLoad {
            torque_nm: l.torque_nm,
            slope_nm_per_radps: l.slope_nm_per_radps.min(0.0),
        }));

        self.guess_friction_states(w);
        let mut passes = 0;
        let mut unsettled = false;
        loop {
            passes += 1;
            s.stuck.clear();
            s.stuck.extend(
                (0..self.friction.len()).filter(|&k| self.friction[k].state == SlipState::Stuck),
            );
            s.with_slip.clear();
            s.with_slip.extend_from_slice(&s.loads);
            for f in &self.friction {
                let t = f.law.kinetic_torque_nm(f.force_n) * f.state.slip_sign();
                s.with_slip[f.a.0].torque_nm -= t;
                if let Some(b) = f.b {
                    s.with_slip[b.0].torque_nm += t;
                }
            }
            self.solve_kkt(&mut s.kkt, &mut s.sol, w, &s.with_slip, &s.stuck, dt_s, 1.0);
            #[cfg(test)]
            {
                s.reduced_solves += usize::from(s.kkt.reduced && !s.sol.failed);
            }
            if s.sol.failed {
                break;
            }
            s.solved_with.clear();
            s.solved_with.extend(self.friction.iter().map(|f| f.state));
            let changed = self.update_friction_states(w, &s.sol, dt_s, &mut s.w_new);
            if changed && passes >= max_passes.max(1) {
                // The accepted solution is the one solved with the states before this pass's
                // change: put them back, so its torques and stuck multipliers line up.
                for (f, &state) in self.friction.iter_mut().zip(&s.solved_with) {
                    f.state = state;
                }
                unsettled = true;
            }
            if !changed || unsettled {
                break;
            }
        }
        self.finish_step(w, &mut s, dt_s, passes, report);
        report.unsettled = unsettled;
        self.scratch = s;
    }

    /// Starting guess for the active set: an element that was stuck stays stuck, a sliding one keeps
    /// its direction, one with no force is open.
    pub(super) fn guess_friction_states(&mut self, w: &[f64]) {
        for f in &mut self.friction {
            let capacity = f.law.static_torque_nm(f.force_n);
            let v = f.relative_speed(w);
            f.state = if capacity <= 0.0 {
                SlipState::Open
            } else if f.state == SlipState::Stuck || v == 0.0 {
                SlipState::Stuck
            } else if v > 0.0 {
                SlipState::Forward
            } else {
                SlipState::Backward
            };
        }
    }

    /// One active-set pass: a stuck element whose holding torque exceeds its static capacity breaks
    /// away in the direction it is pushed; a sliding element whose relative speed would reverse
    /// within the step sticks. Returns whether any state changed. `w_new` is a buffer.
    fn update_friction_states(
        &mut self,
        w: &[f64],
        sol: &KktSolution,
        dt_s: f64,
        w_new: &mut Vec<f64>,
    ) -> bool {
        let m = self.constraints.len();
        w_new.clear();
        w_new.extend(w.iter().zip(&sol.accel).map(|(wi, ai)| wi + dt_s * ai));
        // the pass's stuck rows follow the network's order of its elements
        apply_pass(&mut self.friction, &sol.multipliers[m..], w_new)
    }

    /// Applies the accepted solution `s.sol` (under the clamped loads `s.loads`) to the speeds
    /// and writes the step's torques and powers into `report`.
    fn finish_step(
        &mut self,
        w: &mut [f64],
        s: &mut StepScratch,
        dt_s: f64,
        passes: usize,
        report: &mut StepReport,
    ) {
        let n = self.shaft_count();
        let m = self.constraints.len();
        let (loads, sol) = (&s.loads, &s.sol);
        s.w_old.clear();
        s.w_old.extend_from_slice(w);
        let w_old = &s.w_old;
        for (wi, ai) in w.iter_mut().zip(&sol.accel) {
            *wi += dt_s * ai;
        }
        s.w_mid.clear();
        s.w_mid.extend((0..n).map(|i| 0.5 * (w_old[i] + w[i])));
        let w_mid = &s.w_mid;

        let applied = &mut report.applied_torque_nm;
        applied.clear();
        applied.extend(
            (0..n).map(|i| loads[i].torque_nm + loads[i].slope_nm_per_radps * (w[i] - w_old[i])),
        );
        let mut stuck_row = m;
        let friction_power_w = &mut report.friction_power_w;
        friction_power_w.clear();
        for f in &mut self.friction {
            f.torque_nm = match f.state {
                SlipState::Stuck => {
                    let t = sol.multipliers[stuck_row];
                    stuck_row += 1;
                    t
                }
                state => f.law.kinetic_torque_nm(f.force_n) * state.slip_sign(),
            };
            friction_power_w.push(f.torque_nm * f.relative_speed(w_mid));
        }
        let dissipation = friction_power_w.iter().sum();
        let shaft_power_w = &mut report.shaft_power_w;
        shaft_power_w.clear();
        shaft_power_w.extend((0..n).map(|i| applied[i] * w_mid[i]));
        let external: f64 = shaft_power_w.iter().sum();
        let ke_rate: f64 = (0..n)
            .map(|i| self.shafts[i].inertia_kgm2 * sol.accel[i] * w_mid[i])
            .sum();
        report.accel.clear();
        report.accel.extend_from_slice(&sol.accel);
        report.constraint_forces.clear();
        report
            .constraint_forces
            .extend_from_slice(&sol.multipliers[..m]);
        report.external_power_w = external;
        report.kinetic_energy_rate_w = ke_rate;
        report.friction_dissipation_w = dissipation;
        report.friction_passes = passes;
        report.unsettled = false;
        report.solve_failed = sol.failed;
    }

    /// [`Network::solve_kkt`] on the network's general buffers into `x` (`[accel;
    /// multipliers]`, of length `n + m`): whether it failed (then `x` is zero). The fallback of
    /// the small step.
    pub(super) fn general_kkt_into(
        &mut self,
        w: &[f64],
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
        x: &mut [f64],
    ) -> bool {
        let mut s = std::mem::take(&mut self.scratch);
        self.solve_kkt(&mut s.kkt, &mut s.sol, w, loads, stuck, dt_s, 1.0);
        let (xa, xl) = x.split_at_mut(s.sol.accel.len());
        xa.copy_from_slice(&s.sol.accel);
        xl.copy_from_slice(&s.sol.multipliers);
        let failed = s.sol.failed;
        self.scratch = s;
        failed
    }

    /// Assembles and solves the KKT system
    /// `[M - h D, G^T; G, 0] [a; lambda] = [T; -projection * G w / h]`
    /// with the rows of the stuck friction elements appended to G, into `sol`.
    ///
    /// The reduced system is tried first on H and G held apart ([`super::sparse`]); the dense
    /// matrix is assembled only when the full LU has to answer (or a test asks for a dense path).
    /// Both hold the same entries, so the answer is the same bit for bit either way.
    #[allow(clippy::too_many_arguments)]
    fn solve_kkt(
        &self,
        buf: &mut KktBuffers,
        sol: &mut KktSolution,
        w: &[f64],
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
        projection: f64,
    ) {
        let n = self.shaft_count();
        let m = self.constraints.len() + stuck.len();
        let dim = n + m;
        // Room for the largest system (every friction element stuck) from the first solve on,
        // so the first tick on which more elements stick than before allocates nothing either.
        let max_dim = n + self.constraints.len() + self.friction.len();
        buf.clear_for(max_dim);
        self.assemble_rhs(&mut buf.rhs, w, loads, stuck, dt_s, projection);
        let structured = dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
        let solved = if structured && !buf.full_only && !buf.dense_schur {
            buf.sparse.clear_for(n, m, max_dim - n);
            self.assemble_sparse(&mut buf.sparse, loads, stuck, dt_s);
            match solve_reduced_first(buf, dim) {
                Some(solved) => solved,
                None => {
                    self.assemble_dense(buf, loads, stuck, dt_s);
                    solve_full(buf, dim)
                }
            }
        } else {
            self.assemble_dense(buf, loads, stuck, dt_s);
            solve_symmetric_indefinite(buf, dim, n)
        };
        sol.failed = !solved;
        if sol.failed {
            buf.x.clear();
            buf.x.resize(dim, 0.0);
        }
        sol.accel.clear();
        sol.accel.extend_from_slice(&buf.x[..n]);
        sol.multipliers.clear();
        sol.multipliers.reserve(max_dim - n);
        sol.multipliers.extend_from_slice(&buf.x[n..dim]);
    }

    /// The right-hand side `[T; -projection * G w / h]` into `rhs` (emptied, with its room
    /// reserved), each row's `G w` summed from +0 over its terms in their order.
    fn assemble_rhs(
        &self,
        rhs: &mut Vec<f64>,
        w: &[f64],
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
        projection: f64,
    ) {
        rhs.extend(loads.iter().map(|l| l.torque_nm));
        for c in &self.constraints {
            let mut gw = 0.0;
            for &(shaft, coeff) in &c.terms {
                gw += coeff * w[shaft.0];
            }
            rhs.push(-projection * gw / dt_s);
        }
        for &e in stuck {
            let f = &self.friction[e];
            // the dense assembly's terms (a, 1.0) and (b, -1.0): 1.0 * w and -1.0 * w are
            // exactly w and -w
            let mut gw = 0.0;
            gw += w[f.a.0];
            if let Some(b) = f.b {
                gw += -w[b.0];
            }
            rhs.push(-projection * gw / dt_s);
        }
    }

    /// H's diagonal and G's rows (ideal constraints, then the stuck elements' `w_a - w_b`) into
    /// `kkt` (cleared for this system), each entry as [`Network::assemble_dense`] writes it.
    fn assemble_sparse(
        &self,
        kkt: &mut SparseKkt,
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
    ) {
        kkt.h.extend(
            self.shafts
                .iter()
                .zip(loads)
                .map(|(s, l)| s.inertia_kgm2 - dt_s * l.slope_nm_per_radps),
        );
        for (r, c) in self.constraints.iter().enumerate() {
            for &(shaft, coeff) in &c.terms {
                kkt.add(r, shaft.0, coeff);
            }
        }
        for (j, &e) in stuck.iter().enumerate() {
            let f = &self.friction[e];
            let r = self.constraints.len() + j;
            kkt.add(r, f.a.0, 1.0);
            if let Some(b) = f.b {
                kkt.add(r, b.0, -1.0);
            }
        }
    }

    /// The dense matrix `[M - h D, G^T; G, 0]` into `buf.k` (column-major, as nalgebra stores
    /// it), and, when the structured LU will run, the pattern of the entries written.
    fn assemble_dense(
        &self,
        buf: &mut KktBuffers,
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
    ) {
        let n = self.shaft_count();
        let dim = buf.rhs.len();
        buf.k.clear();
        buf.k.resize(dim * dim, 0.0);
        buf.pattern.clear();
        let structured = dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
        if structured {
            buf.pattern.resize(dim, 0);
        }
        // column-major, as nalgebra stores it: entry (row, col) at row + col * dim
        let k = &mut buf.k;
        // every entry written is recorded in the pattern (a no-op slice when not structured)
        let pattern = &mut buf.pattern[..];
        for i in 0..n {
            k[i + i * dim] = self.shafts[i].inertia_kgm2 - dt_s * loads[i].slope_nm_per_radps;
            if structured {
                pattern[i] |= row_bit(i);
            }
        }
        let mut add = |r: usize, shaft: usize, coeff: f64| {
            k[(n + r) + shaft * dim] += coeff;
            k[shaft + (n + r) * dim] += coeff;
            if structured {
                pattern[shaft] |= row_bit(n + r);
                pattern[n + r] |= row_bit(shaft);
            }
        };
        for (r, c) in self.constraints.iter().enumerate() {
            for &(shaft, coeff) in &c.terms {
                add(r, shaft.0, coeff);
            }
        }
        for (j, &e) in stuck.iter().enumerate() {
            let f = &self.friction[e];
            let r = self.constraints.len() + j;
            add(r, f.a.0, 1.0);
            if let Some(b) = f.b {
                add(r, b.0, -1.0);
            }
        }
    }
}

/// Relative residual `|K x - rhs|_inf <= tol (1 + |rhs|_inf)` a solution must meet: far above the
/// rounding of a well-posed system of this size (1e-13 here), far below any physical torque.
const KKT_RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Relative residual the reduced system's answer must meet to be taken (else the full LU
/// solves): rounding level, about 50 ulp, so that it is as accurate as the LU's. Measured on every
/// driveline and stuck set (test `the_reduced_kkt_solve_matches_the_dense_lu_for_every_driveline_and_stuck_set`):
/// with no element stuck the reduced residual is 1e-16..1e-15, as the LU's; with elements stuck
/// it can reach 1e-12..1e-11 (the stuck rows tie a 0.01 kg m^2 member to a 2.7 kg m^2 wheel and
/// the elimination loses digits), and those cases go to the full LU.
pub(super) const REDUCED_RESIDUAL_TOLERANCE: f64 = 1e-14;

/// SVD iteration cap: a few hundred sweeps converge any matrix of this size; a cap makes a
/// pathological one fail (and be reported) instead of looping.
const SVD_MAX_ITERATIONS: usize = 1000;

/// Solves the KKT system `buf.k x = buf.rhs` (of size `dim`) into `buf.x`. Redundant
/// constraint rows (for example every element of a TVD locked at standstill) make it singular;
/// then the minimum-norm multipliers are taken from an SVD, which still gives the unique
/// accelerations. `false` when there is no solution: a non-finite entry, or a singular system
/// that is also inconsistent (say a massless, unconstrained shaft under a torque), which the
/// least-squares solution does not satisfy.
///
/// The first try is the reduced system of [`super::schur`] (the shafts with inertia eliminated;
/// `n` is the number of shaft rows), taken when its answer meets the residual test below. The
/// second is nalgebra's LU with partial pivoting (`DMatrix::lu().solve()`), done here on the
/// reused buffers, operation for operation as nalgebra 0.34 does it (so results are the same bit
/// for bit, which `lu_matches_nalgebra_bit_for_bit` checks), on the matrix's pattern
/// (`structured_lu_matches_the_dense_port_bit_for_bit`): a solve allocates nothing. The SVD
/// fallback is rare and uses nalgebra directly.
fn solve_symmetric_indefinite(buf: &mut KktBuffers, dim: usize, n: usize) -> bool {
    let structured = buf.pattern.len() == dim && dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
    // Outside the pattern every entry is +0: only the written ones need the check.
    let k_finite = if structured {
        let mut finite = true;
        for (c, &rows) in buf.pattern.iter().enumerate() {
            let col = &buf.k[c * dim..(c + 1) * dim];
            for_each_bit(rows, |r| finite &= col[r].is_finite());
        }
        finite
    } else {
        buf.k.iter().all(|v| v.is_finite())
    };
    if !(k_finite && buf.rhs.iter().all(|v| v.is_finite())) {
        return false;
    }
    buf.reduced = false;
    if structured
        && !buf.full_only
        && solve_reduced(
            &buf.k,
            &buf.rhs,
            dim,
            n,
            &buf.pattern,
            &mut buf.schur,
            &mut buf.x,
        )
        && residual_amax_structured(&buf.k, dim, &buf.pattern, &buf.x, &buf.rhs, &mut buf.kx)
            <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs))
    {
        buf.reduced = true;
        return true;
    }
    solve_full(buf, dim)
}

/// The first try of [`solve_symmetric_indefinite`] on the blocks of `buf.sparse` (which the
/// caller filled for the system of `buf.rhs`), without the dense matrix: the same finiteness
/// check, the same reduced solve and the same residual test, bit for bit. `Some(false)` when an
/// entry is not finite, `Some(true)` when the reduced answer is taken (in `buf.x`), `None` when
/// the full system must be solved: the caller assembles it and calls [`solve_full`].
fn solve_reduced_first(buf: &mut KktBuffers, dim: usize) -> Option<bool> {
    if !(buf.sparse.is_finite() & buf.rhs.iter().fold(true, |a, v| a & v.is_finite())) {
        return Some(false);
    }
    debug_assert_eq!(buf.rhs.len(), dim);
    buf.reduced = solve_reduced_sparse(&buf.sparse, &buf.rhs, &mut buf.schur, &mut buf.x)
        && buf.sparse.residual_amax(&buf.x, &buf.rhs)
            <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs));
    buf.reduced.then_some(true)
}

/// The full system `buf.k x = buf.rhs` (finite, of size `dim`; with its pattern in
/// `buf.pattern` when the structured LU runs) by the LU, then the SVD: see
/// [`solve_symmetric_indefinite`].
fn solve_full(buf: &mut KktBuffers, dim: usize) -> bool {
    let structured = buf.pattern.len() == dim && dim <= STRUCTURED_MAX_DIM && !buf.dense_only;
    let tolerance = KKT_RESIDUAL_TOLERANCE * (1.0 + amax(&buf.rhs));
    buf.lu.clear();
    buf.lu.extend_from_slice(&buf.k);
    if structured {
        buf.lu_pattern.clear();
        buf.lu_pattern.extend_from_slice(&buf.pattern);
        lu_factor_structured(
            &mut buf.lu,
            &buf.k,
            dim,
            &mut buf.lu_pattern,
            &mut buf.swaps,
            &mut buf.nonzero_rows,
        );
    } else {
        lu_factor_dense(&mut buf.lu, dim, &mut buf.swaps, &mut buf.nonzero_rows);
    }
    buf.x.clear();
    buf.x.extend_from_slice(&buf.rhs);
    if lu_solve(&buf.lu, dim, &buf.swaps, &mut buf.x) && buf.x.iter().all(|v| v.is_finite()) {
        let residual = if structured {
            residual_amax_structured(&buf.k, dim, &buf.pattern, &buf.x, &buf.rhs, &mut buf.kx)
        } else {
            residual_amax(&buf.k, dim, &buf.x, &buf.rhs, &mut buf.kx)
        };
        if residual <= tolerance {
            return true;
        }
    }
    let k = DMatrix::from_column_slice(dim, dim, &buf.k);
    let rhs = DVector::from_column_slice(&buf.rhs);
    let solves = |x: &DVector<f64>| {
        x.iter().all(|v| v.is_finite())
            && (&k * x - &rhs).amax() <= KKT_RESIDUAL_TOLERANCE * (1.0 + rhs.amax())
    };
    let Some(svd) = nalgebra::SVD::try_new(k.clone(), true, true, f64::EPSILON, SVD_MAX_ITERATIONS)
    else {
        return false;
    };
    match svd.solve(&rhs, 1e-12) {
        Ok(x) if solves(&x) => {
            buf.x.clear();
            buf.x.extend(x.iter().copied());
            true
        }
        _ => false,
    }
}

#[cfg(test)]
impl Network {
    /// Makes every later step of this network solve with the dense LU port alone, as the code
    /// did before the structured LU: the oracle the structured solve is compared with.
    pub(super) fn use_dense_lu_only(&mut self) {
        self.scratch.kkt.dense_only = true;
    }

    /// Makes every later step try the reduced system on the dense matrix, as the solver did
    /// before it held H and G apart: the oracle the sparse path is compared with.
    pub(super) fn use_dense_schur(&mut self) {
        self.scratch.kkt.dense_schur = true;
    }

    /// Makes every later step take the general path (vectors sized per solve), never the small
    /// step on fixed-size buffers: the oracle the small step is compared with.
    pub(super) fn use_general_step(&mut self) {
        self.scratch.general_only = true;
    }

    /// Passes of the general step (not the small step's fallback) whose solve the reduced
    /// system answered, over every step so far.
    pub(super) fn general_reduced_solves(&self) -> usize {
        self.scratch.reduced_solves
    }

    /// The small step's buffers, once a step has made them.
    pub(super) fn scratch_small(&self) -> Option<&super::small_step::SmallStep> {
        self.scratch.small.as_deref()
    }

    /// Makes every later step solve by the full structured LU, never by the reduced system.
    pub(super) fn use_full_lu_only(&mut self) {
        self.scratch.kkt.full_only = true;
    }

    /// One KKT solve (`[accel; multipliers]`, and whether it failed) of the speeds `w` under
    /// `loads` with the elements `stuck` held, into the network's own reused buffers, by the
    /// path `how`; and whether the answer came from the reduced system.
    pub(super) fn kkt_solution(
        &mut self,
        w: &[f64],
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
        how: KktPath,
    ) -> (Vec<f64>, bool, bool) {
        let mut s = std::mem::take(&mut self.scratch);
        let saved = (s.kkt.dense_only, s.kkt.full_only, s.kkt.dense_schur);
        s.kkt.dense_only = how == KktPath::DenseLu;
        s.kkt.full_only = how == KktPath::FullLu;
        s.kkt.dense_schur = how == KktPath::DenseSchur;
        self.solve_kkt(&mut s.kkt, &mut s.sol, w, loads, stuck, dt_s, 1.0);
        let x = s
            .sol
            .accel
            .iter()
            .chain(&s.sol.multipliers)
            .copied()
            .collect();
        let (failed, reduced) = (s.sol.failed, s.kkt.reduced);
        (s.kkt.dense_only, s.kkt.full_only, s.kkt.dense_schur) = saved;
        self.scratch = s;
        (x, failed, reduced)
    }
}

/// Which way a test's KKT solve goes.
#[cfg(test)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum KktPath {
    /// As a step does: the reduced system first, on H and G held apart.
    Default,
    /// The reduced system first, on the dense matrix (the solver before the sparse path).
    DenseSchur,
    /// The full structured LU.
    FullLu,
    /// The dense LU port (the solver as it was).
    DenseLu,
}
