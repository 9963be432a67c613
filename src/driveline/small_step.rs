//! The time step of [`super::solve`] for a network small enough for fixed-size buffers (the
//! car's drivelines all are): the same model, the same operations on the same values in the same
//! order, so the same speeds and report bit for bit, with less bookkeeping around the arithmetic.
//!
//! The general step ([`Network::step_into`] on its vectors) pays for its generality on every tick:
//! a dozen vectors cleared, reserved and refilled per KKT solve, the whole scratch moved out of
//! the network and back, about eleven `memcpy` calls for copies of a few doubles, the dense
//! matrix's pattern kept beside the blocks. For the Rav-TVD that was about 6.8 k instructions a
//! step, for a system of 9 to 13 shafts and 5 to 7 rows whose arithmetic is a few hundred
//! floating-point operations. Here every buffer is a fixed-size array, held in one box the network
//! allocates on its first step; a system too large for them (more than [`MAX_SHAFTS`] shafts,
//! [`MAX_ROWS`] rows of G or [`MAX_FRICTION`] friction elements) takes the general step.
//!
//! What the KKT solve depends on through the network's structure (the entries of G and which
//! shaft each row of G names) is rebuilt on each solve rather than cached per stuck set: writing
//! the few entries of G costs about what checking a cached copy against the network's public
//! fields would, and a rebuilt structure cannot go stale when a caller edits the network.
//!
//! The reduced (Schur complement) solve and its acceptance test are those of [`super::schur`] and
//! [`super::sparse`] ([`super::solve`] names the model and its source), written on these buffers.
//! Whenever that path would not answer (an entry not finite, a singular or inaccurate reduced
//! system, a reduced system larger than [`MAX_Q`]), the pass's solve is done again by the
//! general solve, which takes the same decision and goes on to the full LU and the SVD: the
//! fallback runs on exactly the ticks it ran on before.

use super::friction::SlipState;
use super::lu::{amax, for_each_bit};
use super::network::Network;
use super::solve::{LinearLoad, REDUCED_RESIDUAL_TOLERANCE, StepReport};

/// Most shafts a network may have for this step: the car's largest driveline (a TVD with the
/// powertrain behind a propshaft and both front wheels) has 13.
pub(super) const MAX_SHAFTS: usize = 16;
/// Most rows of G (ideal constraints plus every friction element stuck): the car's largest has
/// 5 + 2 = 7.
pub(super) const MAX_ROWS: usize = 16;
/// Most friction elements: the TVDs have 2.
pub(super) const MAX_FRICTION: usize = 8;
/// Most unknowns of the reduced system (rows of G plus massless shafts).
const MAX_Q: usize = 16;

/// The fixed-size buffers of one step. They carry no state from one step to the next (every
/// step overwrites what it reads).
#[derive(Debug, Clone)]
pub(super) struct SmallStep {
    /// The step's loads with their slopes clamped to <= 0.
    loads: [LinearLoad; MAX_SHAFTS],
    /// `loads` with the sliding elements' kinetic torques added: what a pass solves with.
    with_slip: [LinearLoad; MAX_SHAFTS],
    /// The stuck elements of the pass, in network order, and their count.
    stuck: [usize; MAX_FRICTION],
    stuck_len: usize,
    /// The states a pass solved with.
    solved_with: [SlipState; MAX_FRICTION],
    /// H's diagonal `I_i - h D_i` (kg m^2).
    h: [f64; MAX_SHAFTS],
    /// The right-hand side `[T; -G w / h]`.
    rhs: [f64; MAX_SHAFTS + MAX_ROWS],
    /// G by shaft: entry (row `r`, shaft `i`) at `r + i * MAX_ROWS`. Only the entries a row
    /// names are written (and read): the others are never looked at.
    g: [f64; MAX_SHAFTS * MAX_ROWS],
    /// Per shaft, the rows of G that name it (bit `r`).
    rows_of: [u64; MAX_SHAFTS],
    /// The massless shafts (`H_ii == 0`), in network order, and their count.
    massless: [usize; MAX_SHAFTS],
    massless_len: usize,
    /// The reduced matrix, column-major with column stride [`MAX_Q`], then its LU factors.
    s: [f64; MAX_Q * MAX_Q],
    /// Its right-hand side, then its solution `[lambda; a_Z]`.
    y: [f64; MAX_Q],
    /// The solution `[accel; multipliers]`.
    x: [f64; MAX_SHAFTS + MAX_ROWS],
    /// `(G x_a)_r` of the residual.
    g_x: [f64; MAX_ROWS],
    /// Speeds at the end of a pass (for the stick test), before the step, and mid-step.
    w_new: [f64; MAX_SHAFTS],
    w_old: [f64; MAX_SHAFTS],
    w_mid: [f64; MAX_SHAFTS],
    /// Passes whose solve the small path answered (for the tests).
    #[cfg(test)]
    small_solves: usize,
}

impl Default for SmallStep {
    fn default() -> Self {
        Self {
            loads: [LinearLoad::default(); MAX_SHAFTS],
            with_slip: [LinearLoad::default(); MAX_SHAFTS],
            stuck: [0; MAX_FRICTION],
            stuck_len: 0,
            solved_with: [SlipState::Open; MAX_FRICTION],
            h: [0.0; MAX_SHAFTS],
            rhs: [0.0; MAX_SHAFTS + MAX_ROWS],
            g: [0.0; MAX_SHAFTS * MAX_ROWS],
            rows_of: [0; MAX_SHAFTS],
            massless: [0; MAX_SHAFTS],
            massless_len: 0,
            s: [0.0; MAX_Q * MAX_Q],
            y: [0.0; MAX_Q],
            x: [0.0; MAX_SHAFTS + MAX_ROWS],
            g_x: [0.0; MAX_ROWS],
            w_new: [0.0; MAX_SHAFTS],
            w_old: [0.0; MAX_SHAFTS],
            w_mid: [0.0; MAX_SHAFTS],
            #[cfg(test)]
            small_solves: 0,
        }
    }
}

/// Whether `net` fits the fixed-size buffers.
pub(super) fn fits(net: &Network) -> bool {
    net.shafts.len() <= MAX_SHAFTS
        && net.friction.len() <= MAX_FRICTION
        && net.constraints.len() + net.friction.len() <= MAX_ROWS
}

/// `v` at length `n` (its contents are overwritten next): allocates only when it grows past its
/// capacity, which after the first step it does not.
fn at_len(v: &mut Vec<f64>, n: usize) -> &mut [f64] {
    if v.len() != n {
        v.clear();
        v.resize(n, 0.0);
    }
    &mut v[..]
}

impl Network {
    /// The step of [`Network::step_into`] with at most `max_passes` passes, on the fixed-size
    /// buffers `b` (the network must [`fits`]; `w` and `loads` have the shaft count's length).
    pub(super) fn small_step_into(
        &mut self,
        b: &mut SmallStep,
        w: &mut [f64],
        loads: &[LinearLoad],
        dt_s: f64,
        max_passes: usize,
        report: &mut StepReport,
    ) {
        let n = self.shaft_count();
        for (c, l) in b.loads[..n].iter_mut().zip(loads) {
            *c = LinearLoad {
                torque_nm: l.torque_nm,
                slope_nm_per_radps: l.slope_nm_per_radps.min(0.0),
            };
        }
        self.guess_friction_states(w);
        let mut passes = 0;
        let mut unsettled = false;
        let mut failed;
        loop {
            passes += 1;
            b.stuck_len = 0;
            for (k, f) in self.friction.iter().enumerate() {
                if f.state == SlipState::Stuck {
                    b.stuck[b.stuck_len] = k;
                    b.stuck_len += 1;
                }
            }
            for (s, l) in b.with_slip[..n].iter_mut().zip(&b.loads[..n]) {
                // a field at a time: a whole-array copy would be a memcpy call
                s.torque_nm = l.torque_nm;
                s.slope_nm_per_radps = l.slope_nm_per_radps;
            }
            for f in &self.friction {
                let t = f.law.kinetic_torque_nm(f.force_n) * f.state.slip_sign();
                b.with_slip[f.a.0].torque_nm -= t;
                if let Some(s) = f.b {
                    b.with_slip[s.0].torque_nm += t;
                }
            }
            failed = if self.small_kkt(b, w, dt_s) {
                #[cfg(test)]
                {
                    b.small_solves += 1;
                }
                false
            } else {
                let m = self.constraints.len() + b.stuck_len;
                self.general_kkt_into(
                    w,
                    &b.with_slip[..n],
                    &b.stuck[..b.stuck_len],
                    dt_s,
                    &mut b.x[..n + m],
                )
            };
            if failed {
                break;
            }
            for (s, f) in b.solved_with.iter_mut().zip(&self.friction) {
                *s = f.state;
            }
            let changed = self.small_update_friction_states(b, w, dt_s);
            if changed && passes >= max_passes.max(1) {
                // as the general step: the accepted solution is the one solved with the states
                // before this pass's change
                for (f, &state) in self.friction.iter_mut().zip(&b.solved_with) {
                    f.state = state;
                }
                unsettled = true;
            }
            if !changed || unsettled {
                break;
            }
        }
        self.small_finish_step(b, w, dt_s, passes, failed, report);
        report.unsettled = unsettled;
    }

    /// [`Network::update_friction_states`] on the solution in `b.x`.
    fn small_update_friction_states(&mut self, b: &mut SmallStep, w: &[f64], dt_s: f64) -> bool {
        let n = self.shaft_count();
        let m = self.constraints.len();
        let (accel, multipliers) = b.x.split_at(n);
        for ((wn, wi), ai) in b.w_new[..n].iter_mut().zip(w).zip(accel) {
            *wn = wi + dt_s * ai;
        }
        let w_new = &b.w_new[..n];
        let mut changed = false;
        // the stuck elements are met in the order of their rows
        let mut row = 0;
        for f in &mut self.friction {
            let next = match f.state {
                SlipState::Stuck => {
                    let holding = multipliers[m + row];
                    row += 1;
                    if holding.abs() > f.law.static_torque_nm(f.force_n) {
                        if holding > 0.0 {
                            SlipState::Forward
                        } else {
                            SlipState::Backward
                        }
                    } else {
                        SlipState::Stuck
                    }
                }
                SlipState::Forward if f.relative_speed(w_new) < 0.0 => SlipState::Stuck,
                SlipState::Backward if f.relative_speed(w_new) > 0.0 => SlipState::Stuck,
                s => s,
            };
            if next != f.state {
                f.state = next;
                changed = true;
            }
        }
        changed
    }

    /// [`Network::finish_step`] on the solution in `b.x` (zero when the solve `failed`).
    fn small_finish_step(
        &mut self,
        b: &mut SmallStep,
        w: &mut [f64],
        dt_s: f64,
        passes: usize,
        failed: bool,
        report: &mut StepReport,
    ) {
        let n = self.shaft_count();
        let m = self.constraints.len();
        let (accel, multipliers) = b.x.split_at(n);
        let accel = &accel[..n];
        let out_accel = at_len(&mut report.accel, n);
        for i in 0..n {
            let w_old = w[i];
            w[i] += dt_s * accel[i];
            b.w_old[i] = w_old;
            b.w_mid[i] = 0.5 * (w_old + w[i]);
            out_accel[i] = accel[i];
        }
        let (w_old, w_mid, loads) = (&b.w_old[..n], &b.w_mid[..n], &b.loads[..n]);
        let applied = at_len(&mut report.applied_torque_nm, n);
        for i in 0..n {
            applied[i] = loads[i].torque_nm + loads[i].slope_nm_per_radps * (w[i] - w_old[i]);
        }
        let friction_power_w = at_len(&mut report.friction_power_w, self.friction.len());
        let mut stuck_row = m;
        for (f, p) in self.friction.iter_mut().zip(friction_power_w.iter_mut()) {
            f.torque_nm = match f.state {
                SlipState::Stuck => {
                    let t = multipliers[stuck_row];
                    stuck_row += 1;
                    t
                }
                state => f.law.kinetic_torque_nm(f.force_n) * state.slip_sign(),
            };
            *p = f.torque_nm * f.relative_speed(w_mid);
        }
        let dissipation = friction_power_w.iter().sum();
        let shaft_power_w = at_len(&mut report.shaft_power_w, n);
        for i in 0..n {
            shaft_power_w[i] = applied[i] * w_mid[i];
        }
        let external: f64 = shaft_power_w.iter().sum();
        let ke_rate: f64 = (0..n)
            .map(|i| self.shafts[i].inertia_kgm2 * accel[i] * w_mid[i])
            .sum();
        let forces = at_len(&mut report.constraint_forces, m);
        for (o, &v) in forces.iter_mut().zip(&multipliers[..m]) {
            // with the sum below, not a bare copy (a memcpy call for five doubles)
            *o = v;
        }
        report.external_power_w = external;
        report.kinetic_energy_rate_w = ke_rate;
        report.friction_dissipation_w = dissipation;
        report.friction_passes = passes;
        report.unsettled = false;
        report.solve_failed = failed;
    }

    /// The reduced KKT solve of one pass (loads `b.with_slip`, the elements `b.stuck` held) into
    /// `b.x`, as [`Network::solve_kkt`] does it when the reduced system answers: `true` when it
    /// does. `false` whenever the general solve would not take the reduced answer (a non-finite
    /// entry, a singular or inaccurate reduced system) or the reduced system is too large here:
    /// the general solve must answer.
    fn small_kkt(&self, b: &mut SmallStep, w: &[f64], dt_s: f64) -> bool {
        let n = self.shaft_count();
        let mc = self.constraints.len();
        let m = mc + b.stuck_len;
        let projection = 1.0;
        // The right-hand side and H, as `assemble_rhs` and `assemble_sparse` write them.
        for i in 0..n {
            b.rhs[i] = b.with_slip[i].torque_nm;
            b.h[i] = self.shafts[i].inertia_kgm2 - dt_s * b.with_slip[i].slope_nm_per_radps;
            b.rows_of[i] = 0;
        }
        for (r, c) in self.constraints.iter().enumerate() {
            let mut gw = 0.0;
            for &(shaft, coeff) in &c.terms {
                gw += coeff * w[shaft.0];
                // zeroed first: each entry is summed from +0 as the dense assembly does, and a
                // shaft named twice in a row gets both terms
                b.g[r + shaft.0 * MAX_ROWS] = 0.0;
            }
            b.rhs[n + r] = -projection * gw / dt_s;
            for &(shaft, coeff) in &c.terms {
                b.g[r + shaft.0 * MAX_ROWS] += coeff;
                b.rows_of[shaft.0] |= 1u64 << r;
            }
        }
        for j in 0..b.stuck_len {
            let f = &self.friction[b.stuck[j]];
            let r = mc + j;
            let mut gw = 0.0;
            gw += w[f.a.0];
            b.g[r + f.a.0 * MAX_ROWS] = 0.0;
            if let Some(s) = f.b {
                gw += -w[s.0];
                b.g[r + s.0 * MAX_ROWS] = 0.0;
            }
            b.rhs[n + r] = -projection * gw / dt_s;
            b.g[r + f.a.0 * MAX_ROWS] += 1.0;
            b.rows_of[f.a.0] |= 1u64 << r;
            if let Some(s) = f.b {
                b.g[r + s.0 * MAX_ROWS] += -1.0;
                b.rows_of[s.0] |= 1u64 << r;
            }
        }
        let dim = n + m;
        let (h, rows_of, g) = (&b.h[..n], &b.rows_of[..n], &b.g);
        let rhs = &b.rhs[..dim];
        // The finiteness check (the entries of G not written are +0 in the general solve).
        let mut finite = h.iter().fold(true, |a, v| a & v.is_finite());
        for (i, &rows) in rows_of.iter().enumerate() {
            let col = &g[i * MAX_ROWS..(i + 1) * MAX_ROWS];
            for_each_bit(rows, |r| finite &= col[r].is_finite());
        }
        if !(finite & rhs.iter().fold(true, |a, v| a & v.is_finite())) {
            return false;
        }
        // The reduced system, as `schur::solve_reduced_sparse` builds it.
        b.massless_len = 0;
        for (i, &hi) in h.iter().enumerate() {
            if hi == 0.0 {
                b.massless[b.massless_len] = i;
                b.massless_len += 1;
            }
        }
        let q = m + b.massless_len;
        if q > MAX_Q {
            return false;
        }
        let (rhs_a, rhs_c) = rhs.split_at(n);
        let (s, y) = (&mut b.s, &mut b.y);
        for col in s.chunks_exact_mut(MAX_Q).take(q) {
            col[..q].fill(0.0);
        }
        y[..m].copy_from_slice(rhs_c);
        for i in 0..n {
            let hi = h[i];
            if hi == 0.0 {
                continue;
            }
            let col = &g[i * MAX_ROWS..(i + 1) * MAX_ROWS];
            let rows = rows_of[i];
            let t_over_h = rhs_a[i] / hi;
            for_each_bit(rows, |r| {
                let g_r = col[r];
                y[r] -= g_r * t_over_h;
                let g_r_over_h = g_r / hi;
                for_each_bit(rows, |c| s[r + c * MAX_Q] -= g_r_over_h * col[c]);
            });
        }
        let massless = &b.massless[..b.massless_len];
        for (z, &j) in massless.iter().enumerate() {
            let at = m + z;
            y[at] = rhs_a[j];
            let col = &g[j * MAX_ROWS..(j + 1) * MAX_ROWS];
            for_each_bit(rows_of[j], |r| {
                s[r + at * MAX_Q] = col[r];
                s[at + r * MAX_Q] = col[r];
            });
        }
        if !solve_small_by_columns(s, q, y) || !y[..q].iter().all(|v| v.is_finite()) {
            return false;
        }
        let (xa, xl) = b.x[..dim].split_at_mut(n);
        xl.copy_from_slice(&y[..m]);
        for (z, &j) in massless.iter().enumerate() {
            xa[j] = y[m + z];
        }
        let y = &y[..m];
        for i in 0..n {
            let hi = h[i];
            if hi == 0.0 {
                continue;
            }
            let col = &g[i * MAX_ROWS..(i + 1) * MAX_ROWS];
            let mut t = rhs_a[i];
            for_each_bit(rows_of[i], |r| t -= col[r] * y[r]);
            xa[i] = t / hi;
        }
        // The acceptance test, as `SparseKkt::residual_amax` and `solve_reduced_first` do it.
        let (xa, xl) = (&*xa, &*xl);
        let g_x = &mut b.g_x[..m];
        g_x.fill(0.0);
        let mut worst = 0.0_f64;
        for i in 0..n {
            let col = &g[i * MAX_ROWS..(i + 1) * MAX_ROWS];
            let xi = xa[i];
            let mut kx = 0.0;
            kx += h[i] * xi;
            for_each_bit(rows_of[i], |r| {
                kx += col[r] * xl[r];
                g_x[r] += col[r] * xi;
            });
            worst = worst.max((kx - rhs_a[i]).abs());
        }
        for (&y, &r) in g_x.iter().zip(rhs_c) {
            worst = worst.max((y - r).abs());
        }
        worst <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(rhs))
    }
}

/// `schur::solve_small_by_columns` (Gaussian elimination with partial pivoting, Golub and Van
/// Loan, Matrix Computations, 4th ed., algorithm 3.4.1, by columns) on the `q x q` system held
/// with column stride [`MAX_Q`]: the same operations in the same order.
fn solve_small_by_columns(s: &mut [f64; MAX_Q * MAX_Q], q: usize, y: &mut [f64; MAX_Q]) -> bool {
    for i in 0..q {
        // the pivot: the first row from i on of the largest magnitude in column i
        let col = &s[i * MAX_Q..i * MAX_Q + q];
        let mut piv = i;
        let mut best = col[i].abs();
        for (r, v) in col.iter().enumerate().skip(i + 1) {
            let v = v.abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best == 0.0 {
            return false;
        }
        if piv != i {
            for c in i..q {
                s.swap(i + c * MAX_Q, piv + c * MAX_Q);
            }
            y.swap(i, piv);
        }
        let (left, right) = s.split_at_mut((i + 1) * MAX_Q);
        let col_i = &mut left[i * MAX_Q..i * MAX_Q + q];
        let d = col_i[i];
        let below = i + 1..q;
        for l in &mut col_i[below.clone()] {
            *l /= d;
        }
        let l = &col_i[below.clone()];
        let (y_top, y_below) = y[..q].split_at_mut(i + 1);
        let y_i = y_top[i];
        for (yr, &lr) in y_below.iter_mut().zip(l) {
            if lr != 0.0 {
                *yr -= lr * y_i;
            }
        }
        for col_c in right.chunks_exact_mut(MAX_Q).take(q - i - 1) {
            let s_ic = col_c[i];
            for (src, &lr) in col_c[below.clone()].iter_mut().zip(l) {
                if lr != 0.0 {
                    *src -= lr * s_ic;
                }
            }
        }
    }
    // back substitution on the upper triangle, from the last row up
    for i in (0..q).rev() {
        let mut t = y[i];
        for c in i + 1..q {
            t -= s[i + c * MAX_Q] * y[c];
        }
        y[i] = t / s[i + i * MAX_Q];
    }
    true
}

#[cfg(test)]
impl Network {
    /// Passes whose solve the small path answered, over every step so far.
    pub(super) fn small_solves(&self) -> usize {
        self.scratch_small().map_or(0, |b| b.small_solves)
    }

    /// One KKT solve by the small path alone (`[accel; multipliers]`), of the speeds `w` under
    /// `loads` (clamped as a step clamps them) with the elements `stuck` held: `None` when the
    /// general solve would have to answer.
    pub(super) fn small_kkt_solution(
        &self,
        w: &[f64],
        loads: &[LinearLoad],
        stuck: &[usize],
        dt_s: f64,
    ) -> Option<Vec<f64>> {
        assert!(fits(self));
        let n = self.shaft_count();
        let mut b = Box::<SmallStep>::default();
        for (c, l) in b.with_slip.iter_mut().zip(loads) {
            *c = *l;
        }
        b.stuck[..stuck.len()].copy_from_slice(stuck);
        b.stuck_len = stuck.len();
        let m = self.constraints.len() + stuck.len();
        self.small_kkt(&mut b, w, dt_s).then(|| b.x[..n + m].to_vec())
    }
}
