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
//! [`MAX_ROWS`] rows of G or [`MAX_FRICTION`] friction elements, see [`fits`]) takes the general step.
//!
//! What the KKT solve reads of the network's structure (the entries of G and the shafts each row
//! names) is worked out once per stuck set and kept ([`super::small_plan`]): the plans are
//! dropped when the network's structure changes.
//!
//! The reduced (Schur complement) solve and its acceptance test are those of [`super::schur`] and
//! [`super::sparse`] ([`super::solve`] names the model and its source), written on these buffers.
//! Whenever that path would not answer (an entry not finite, a singular or inaccurate reduced
//! system, a reduced system larger than [`MAX_Q`]), the pass's solve is done again by the
//! general solve, which takes the same decision and goes on to the full LU and the SVD: the
//! fallback runs on exactly the ticks it ran on before.

use super::friction::{SlipState, apply_pass};
use super::lu::amax;
use super::network::Network;
use super::schur::pivot_with_stride;
use super::small_plan::{MAX_FRICTION, MAX_ROWS, MAX_SHAFTS, PLANS, Plan, Structure, fits};
use super::solve::{LinearLoad, REDUCED_RESIDUAL_TOLERANCE, StepReport};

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
    /// The stuck elements as a mask (bit `k`).
    stuck_mask: u64,
    /// The network's structure the plans were made for, whether it was copied yet (not before
    /// the first step) and whether it [`fits`].
    structure: Structure,
    copied: bool,
    fits: bool,
    /// The plans of the stuck sets met, and the slot the next new one takes.
    plans: [Plan; PLANS],
    next_plan: usize,
    /// H's diagonal `I_i - h D_i` (kg m^2).
    h: [f64; MAX_SHAFTS],
    /// The right-hand side `[T; -G w / h]`.
    rhs: [f64; MAX_SHAFTS + MAX_ROWS],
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
            stuck_mask: 0,
            structure: Structure::default(),
            copied: false,
            fits: false,
            plans: std::array::from_fn(|_| Plan::default()),
            next_plan: 0,
            h: [0.0; MAX_SHAFTS],
            rhs: [0.0; MAX_SHAFTS + MAX_ROWS],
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

impl SmallStep {
    /// The slot of the plan for the pass's stuck set (`stuck_mask`, `stuck`) and the shafts
    /// `massless_mask` massless, made now if it is not kept (into the oldest slot).
    fn plan_slot(&mut self, massless_mask: u64) -> usize {
        let key = (self.stuck_mask, massless_mask);
        if let Some(slot) = self
            .plans
            .iter()
            .position(|p| p.made && (p.stuck_mask, p.massless_mask) == key)
        {
            return slot;
        }
        let slot = self.next_plan;
        self.next_plan = (slot + 1) % PLANS;
        self.plans[slot].make(&self.structure, &self.stuck[..self.stuck_len], key.0, key.1);
        slot
    }

    /// Makes the plans follow `net`'s structure: when it changed since they were made (the
    /// constraints and friction elements change only by being added, so a changed structure
    /// has changed counts), they are all dropped and the structure copied again. Whether `net`
    /// [`fits`].
    fn follow_structure(&mut self, net: &Network) -> bool {
        let same = self.copied
            && self.structure.n == net.shafts.len()
            && self.structure.mc == net.constraints.len()
            && self.structure.nf == net.friction.len();
        if !same {
            self.copied = true;
            self.fits = fits(net);
            self.structure = if self.fits {
                Structure::of(net)
            } else {
                Structure::default()
            };
            for p in &mut self.plans {
                p.made = false;
            }
        }
        // the tests check on every step that the counts did not miss a change
        #[cfg(test)]
        assert!(!self.fits || self.structure.matches(net), "stale structure");
        self.fits
    }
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
    /// buffers `b` (`w` and `loads` have the shaft count's length): `false`, with nothing done,
    /// when the network does not [`fits`] them.
    pub(super) fn small_step_into(
        &mut self,
        b: &mut SmallStep,
        w: &mut [f64],
        loads: &[LinearLoad],
        dt_s: f64,
        max_passes: usize,
        report: &mut StepReport,
    ) -> bool {
        let n = self.shaft_count();
        if !b.follow_structure(self) {
            return false;
        }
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
            b.stuck_mask = 0;
            for (k, f) in self.friction.iter().enumerate() {
                if f.state == SlipState::Stuck {
                    b.stuck[b.stuck_len] = k;
                    b.stuck_len += 1;
                    b.stuck_mask |= 1 << k;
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
        true
    }

    /// [`Network::update_friction_states`] on the solution in `b.x`.
    fn small_update_friction_states(&mut self, b: &mut SmallStep, w: &[f64], dt_s: f64) -> bool {
        let n = self.shaft_count();
        let m = self.constraints.len();
        let (accel, multipliers) = b.x.split_at(n);
        for ((wn, wi), ai) in b.w_new[..n].iter_mut().zip(w).zip(accel) {
            *wn = wi + dt_s * ai;
        }
        apply_pass(&mut self.friction, &multipliers[m..], &b.w_new[..n])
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
    /// the general solve must answer. `b.structure` must be this network's (see
    /// `Structure::matches`).
    fn small_kkt(&self, b: &mut SmallStep, w: &[f64], dt_s: f64) -> bool {
        let st = &b.structure;
        let (n, mc) = (st.n, st.mc);
        let m = mc + b.stuck_len;
        let projection = 1.0;
        // The right-hand side and H, as `assemble_rhs` and `assemble_sparse` write them, and
        // which shafts are massless (part of the plan's key).
        let mut massless = 0u64;
        for i in 0..n {
            b.rhs[i] = b.with_slip[i].torque_nm;
            let hi = self.shafts[i].inertia_kgm2 - dt_s * b.with_slip[i].slope_nm_per_radps;
            b.h[i] = hi;
            massless |= u64::from(hi == 0.0) << i;
        }
        let mut from = 0;
        for r in 0..mc {
            let to = st.row_end[r];
            let mut gw = 0.0;
            for t in from..to {
                gw += st.coeff[t] * w[st.shaft[t]];
            }
            b.rhs[n + r] = -projection * gw / dt_s;
            from = to;
        }
        for j in 0..b.stuck_len {
            let k = b.stuck[j];
            let mut gw = 0.0;
            gw += w[st.friction_a[k]];
            if let Some(s) = st.friction_b[k] {
                gw += -w[s];
            }
            b.rhs[n + mc + j] = -projection * gw / dt_s;
        }
        let dim = n + m;
        let slot = b.plan_slot(massless);
        let SmallStep {
            h,
            rhs,
            s,
            y,
            x,
            g_x,
            plans,
            ..
        } = b;
        let plan = &plans[slot];
        let (h, rhs) = (&h[..n], &rhs[..dim]);
        // The finiteness check (G's entries are the plan's).
        let finite = h.iter().fold(true, |a, v| a & v.is_finite());
        if !(finite & plan.g_finite & rhs.iter().fold(true, |a, v| a & v.is_finite())) {
            return false;
        }
        let q = plan.q;
        if q > MAX_Q {
            return false;
        }
        // The reduced system, as `schur::solve_reduced_sparse` builds it: each shaft's entries
        // of G in increasing row order, as its bit loop visits them.
        let (rhs_a, rhs_c) = rhs.split_at(n);
        // Zeroed 8 rows at a time when that covers them: a fixed length is a few stores, a
        // variable one a memset call per column.
        let zero_rows = if q <= 8 { 8 } else { MAX_Q };
        for col in s.chunks_exact_mut(MAX_Q).take(q) {
            if zero_rows == 8 {
                col[..8].fill(0.0);
            } else {
                col.fill(0.0);
            }
        }
        for (yr, &c) in y[..m].iter_mut().zip(rhs_c) {
            *yr = c;
        }
        for i in 0..n {
            let hi = h[i];
            if hi == 0.0 {
                continue;
            }
            let len = usize::from(plan.len[i]);
            let (rows, gs) = (&plan.row[i][..len], &plan.g[i][..len]);
            let t_over_h = rhs_a[i] / hi;
            for (&r, &g_r) in rows.iter().zip(gs) {
                let r = usize::from(r);
                y[r % MAX_Q] -= g_r * t_over_h;
                let g_r_over_h = g_r / hi;
                for (&c, &g_c) in rows.iter().zip(gs) {
                    // the indices are below MAX_Q: the mask only spares the bounds check
                    s[(r + usize::from(c) * MAX_Q) % (MAX_Q * MAX_Q)] -= g_r_over_h * g_c;
                }
            }
        }
        let massless = &plan.massless[..plan.massless_len];
        for (z, &j) in massless.iter().enumerate() {
            let at = m + z;
            y[at] = rhs_a[j];
            let len = usize::from(plan.len[j]);
            for (&r, &g_r) in plan.row[j][..len].iter().zip(&plan.g[j][..len]) {
                let r = usize::from(r);
                s[r + at * MAX_Q] = g_r;
                s[at + r * MAX_Q] = g_r;
            }
        }
        if !solve_small_by_columns(s, q, y) || !y[..q].iter().all(|v| v.is_finite()) {
            return false;
        }
        let (xa, xl) = x[..dim].split_at_mut(n);
        for (xr, &v) in xl.iter_mut().zip(&y[..m]) {
            *xr = v;
        }
        for (z, &j) in massless.iter().enumerate() {
            xa[j] = y[m + z];
        }
        for i in 0..n {
            let hi = h[i];
            if hi == 0.0 {
                continue;
            }
            let len = usize::from(plan.len[i]);
            let mut t = rhs_a[i];
            for (&r, &g_r) in plan.row[i][..len].iter().zip(&plan.g[i][..len]) {
                t -= g_r * y[usize::from(r) % MAX_Q];
            }
            xa[i] = t / hi;
        }
        // The acceptance test, as `SparseKkt::residual_amax` and `solve_reduced_first` do it.
        let (xa, xl) = (&*xa, &*xl);
        let g_x = &mut g_x[..m];
        for v in g_x.iter_mut() {
            *v = 0.0;
        }
        let mut worst = 0.0_f64;
        for i in 0..n {
            let xi = xa[i];
            let mut kx = 0.0;
            kx += h[i] * xi;
            let len = usize::from(plan.len[i]);
            for (&r, &g_r) in plan.row[i][..len].iter().zip(&plan.g[i][..len]) {
                let r = usize::from(r);
                kx += g_r * xl[r];
                g_x[r] += g_r * xi;
            }
            worst = worst.max((kx - rhs_a[i]).abs());
        }
        for (&y, &r) in g_x.iter().zip(rhs_c) {
            worst = worst.max((y - r).abs());
        }
        worst <= REDUCED_RESIDUAL_TOLERANCE * (1.0 + amax(rhs))
    }
}

/// [`solve_small_body`] with the size `q` known to the compiler for the sizes the car's
/// drivelines have (which unrolls its short loops), or not.
fn solve_small_by_columns(s: &mut [f64; MAX_Q * MAX_Q], q: usize, y: &mut [f64; MAX_Q]) -> bool {
    match q {
        1 => solve_small_body(s, 1, y),
        2 => solve_small_body(s, 2, y),
        3 => solve_small_body(s, 3, y),
        4 => solve_small_body(s, 4, y),
        5 => solve_small_body(s, 5, y),
        6 => solve_small_body(s, 6, y),
        7 => solve_small_body(s, 7, y),
        8 => solve_small_body(s, 8, y),
        _ => solve_small_body(s, q, y),
    }
}

/// `schur::solve_small_by_columns` (Gaussian elimination with partial pivoting, Golub and Van
/// Loan, Matrix Computations, 4th ed., algorithm 3.4.1, by columns) on the `q x q` system held
/// with column stride [`MAX_Q`]: the same operations in the same order.
#[inline(always)]
fn solve_small_body(s: &mut [f64; MAX_Q * MAX_Q], q: usize, y: &mut [f64; MAX_Q]) -> bool {
    for i in 0..q {
        if !pivot_with_stride(s, MAX_Q, q, y, i) {
            return false;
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
        b.stuck_mask = stuck.iter().fold(0, |a, &k| a | 1 << k);
        b.follow_structure(self);
        let m = self.constraints.len() + stuck.len();
        self.small_kkt(&mut b, w, dt_s)
            .then(|| b.x[..n + m].to_vec())
    }
}
