//! The allocator: a desired yaw moment to the press-on forces of the fitted TVD's two actuators.
//!
//! Derivation. W1 is the left rear wheel, W2 the right one (`VehicleParams`). A wheel torque
//! difference `dT = T_W1 - T_W2` (N m) at the rear tires' loaded radius r gives the longitudinal
//! force difference `F_x,rl - F_x,rr = dT / r`, acting at +/- track / 2 from the centre line, so
//! the yaw moment about the CG (ISO 8855, positive turning left / counter-clockwise seen from
//! above) is
//!
//! ```text
//!     M_z = (F_x,rr - F_x,rl) track / 2 = -dT track / (2 r)
//! ```
//!
//! Actuator i moves `dT = t_i T_i` with t_i its quasi-static torque transfer
//! ([`crate::driveline::actuator_transfer`], derived from the network by virtual work: Rav-TVD
//! configuration 2 +/-0.4, SPC-TVD +/-1.0, STC-TVD +4 / -5 with the default gears) and T_i its
//! friction torque, `T_i = mu_k r_eff n F_i` ([`crate::driveline::FrictionLaw::kinetic_torque_nm`],
//! the slipping element's torque). So each newton of press-on force gives the yaw moment
//! `m_i = -t_i (T_i / F_i) track / (2 r)`, and a demand M is met by the actuator whose m_i has M's
//! sign, at `F_i = M / m_i`, clipped to the force limit; the other stays open. Pressing both
//! would only heat the plates: their moments oppose.

use crate::driveline::{Driveline, actuator_transfer, straight_slip_sign};

/// The longitudinal slip ratio of a tire's force peak on dry asphalt: Pacejka, *Tyre and Vehicle
/// Dynamics*, 3rd ed., sec. 1.2 / Fig. 1.5, puts a passenger tire's Fx peak at a slip of about
/// 0.1..0.15; 0.1 is the low end (the allocator stops feeding a wheel at half of it).
pub const PEAK_SLIP_RATIO: f64 = 0.1;

/// What the fitted driveline can do for the controller: per actuator, the wheel-torque difference
/// `T_W1 - T_W2` per newton of press-on force (N m / N; `t_i` times the friction law's torque per
/// newton). `None`: SA and OD, no actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Authority {
    /// `dT / F` of actuator 1 and 2 (N m per N, signed: positive moves torque to W1), driving
    /// straight.
    pub torque_difference_per_n: [f64; 2],
    /// The sign of each actuator's relative speed driving straight, which `torque_difference_per_n`
    /// assumes ([`straight_slip_sign`]).
    pub straight_slip_sign: [f64; 2],
}

impl Authority {
    /// The authority of a built driveline; `None` unless it has two actuators.
    pub fn of(driveline: &Driveline) -> Option<Self> {
        if driveline.actuators.len() != 2 {
            return None;
        }
        let per_n = |i: usize| {
            let law = driveline.actuator(i).map(|f| f.law).unwrap_or_default();
            actuator_transfer(driveline, i) * law.kinetic_torque_nm(1.0)
        };
        Some(Self {
            torque_difference_per_n: [per_n(0), per_n(1)],
            straight_slip_sign: [0, 1].map(|i| straight_slip_sign(driveline, i)),
        })
    }

    /// The authority in the driveline's present state, from two facts of friction:
    /// - a friction element's torque opposes its slip, so an actuator slipping against its
    ///   straight-ahead direction (`slip_sign`, the sign of its relative speed now; 0 = stuck,
    ///   taken as straight) moves torque the other way;
    /// - a tire near its longitudinal force peak turns more torque into wheel spin, not force,
    ///   so an actuator that would move torque to a rear wheel whose slip ratio (`rear_slip_ratio`,
    ///   W1 and W2, from the last tick) passes half its peak slip has no authority (it would spin
    ///   that wheel up: on split-mu, the wheel on the ice). The peak slip is [`PEAK_SLIP_RATIO`]
    ///   times the road's friction scale under the wheel (`rear_mu_scale`): the scaling LMUX
    ///   lowers the peak D at an unchanged slip stiffness BCD, so B, and with it the slip at the
    ///   peak, scales with 1 / LMUX (Pacejka, sec. 4.3.2).
    pub fn in_state(
        mut self,
        slip_sign: [f64; 2],
        rear_slip_ratio: [f64; 2],
        rear_mu_scale: [f64; 2],
    ) -> Self {
        let straight = self.straight_slip_sign;
        for ((per_n, sign), straight) in self
            .torque_difference_per_n
            .iter_mut()
            .zip(slip_sign)
            .zip(straight)
        {
            if sign != 0.0 && sign != straight {
                *per_n = -*per_n;
            }
            let receiving = if *per_n > 0.0 { 0 } else { 1 };
            if rear_slip_ratio[receiving].abs() > 0.5 * PEAK_SLIP_RATIO * rear_mu_scale[receiving] {
                *per_n = 0.0;
            }
        }
        self
    }

    /// Yaw moment per newton of actuator `i` (N m / N) with the given track and rear loaded
    /// radius: `-(dT / F) track / (2 r)`.
    pub fn moment_per_n(&self, i: usize, track_m: f64, radius_m: f64) -> f64 {
        -self.torque_difference_per_n[i] * track_m / (2.0 * radius_m)
    }
}

/// The allocator's answer for one tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Allocation {
    /// Press-on forces of actuator 1 and 2 (N, >= 0; at most one non-zero).
    pub forces_n: [f64; 2],
    /// The yaw moment those forces give quasi-statically (N m).
    pub moment_nm: f64,
    /// Whether the force limit cut the demand.
    pub saturated: bool,
}

/// Forces for the yaw moment `demand_nm` (N m, positive = left), with each force at most
/// `max_force_n`; see the module docs.
pub fn allocate(
    authority: &Authority,
    demand_nm: f64,
    max_force_n: f64,
    track_m: f64,
    radius_m: f64,
) -> Allocation {
    let mut out = Allocation::default();
    if demand_nm == 0.0 {
        return out;
    }
    let m = [0, 1].map(|i| authority.moment_per_n(i, track_m, radius_m));
    // The actuator whose moment has the demand's sign (the larger, if both did).
    let best = (0..2)
        .filter(|&i| m[i] * demand_nm > 0.0)
        .max_by(|&i, &j| m[i].abs().total_cmp(&m[j].abs()));
    let Some(i) = best else {
        out.saturated = true;
        return out;
    };
    let force = demand_nm / m[i];
    out.saturated = force > max_force_n;
    out.forces_n[i] = force.min(max_force_n);
    out.moment_nm = out.forces_n[i] * m[i];
    out
}
