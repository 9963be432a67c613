//! Time stepping of a [`Network`](super::Network): accelerations and internal torques solved together.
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
//!
//! Split by job: `step` is the time step (the active-set search around the solve), `kkt` the KKT
//! system's assembly and solve, `linear` the linear algebra of that solve (reduced system, LU,
//! SVD), `report` what a step takes and gives back. The buffers they share are declared here.

mod kkt;
mod linear;
mod report;
mod step;

pub(crate) use linear::REDUCED_RESIDUAL_TOLERANCE;
pub use report::{LinearLoad, StepReport};

use super::friction::SlipState;
use super::schur::SchurBuffers;
use super::small_step::SmallStep;
use super::sparse::SparseKkt;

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

/// Buffers a [`Network`](super::Network) keeps between steps so that a step allocates nothing after the first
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

#[cfg(test)]
use super::network::Network;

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
