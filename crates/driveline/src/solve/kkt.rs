//! The KKT system of one solve: its right-hand side, H and G as blocks and the dense matrix,
//! assembled from the network, its loads and its stuck elements, and solved into a
//! [`KktSolution`]; with the network's queries that are one such solve.

use super::super::friction::SlipState;
use super::super::lu::{STRUCTURED_MAX_DIM, row_bit};
use super::super::network::Network;
use super::super::sparse::SparseKkt;
use super::linear::{solve_full, solve_reduced_first, solve_symmetric_indefinite};
use super::{KktBuffers, KktSolution, LinearLoad};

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

    /// [`Network::solve_kkt`] on the network's general buffers into `x` (`[accel;
    /// multipliers]`, of length `n + m`): whether it failed (then `x` is zero). The fallback of
    /// the small step.
    pub(crate) fn general_kkt_into(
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
    /// The reduced system is tried first on H and G held apart ([`super::super::sparse`]); the dense
    /// matrix is assembled only when the full LU has to answer (or a test asks for a dense path).
    /// Both hold the same entries, so the answer is the same bit for bit either way.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve_kkt(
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
