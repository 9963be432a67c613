//! The time step of a [`Network`]: the active-set search for the friction elements' stick/slip
//! states around the KKT solve, then the accepted solution applied to the speeds and written into
//! the [`StepReport`].

use super::super::friction::{SlipState, apply_pass};
use super::super::network::Network;
use super::{KktSolution, LinearLoad, MAX_FRICTION_PASSES, StepReport, StepScratch};

impl Network {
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
    pub(crate) fn step_with_pass_limit(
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
    pub(crate) fn guess_friction_states(&mut self, w: &[f64]) {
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
}
