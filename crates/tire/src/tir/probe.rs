//! The check that read coefficients give finite forces over the tire's operating range, and the
//! key to blame when they do not.

use super::super::coefficients::MfCoefficients;
use super::TirError;
use super::fields::{FIELDS, Kind};
use super::parse::Parsed;

/// The loads the Magic Formula is probed at when a file is read, as multiples of FNOMIN: a wheel
/// nearly off the ground to one carrying three times its nominal load (the outer wheels of a car
/// cornering at its limit carry about 1.5-2 times theirs: Milliken and Milliken, *Race Car
/// Vehicle Dynamics*, ch. 18).
pub(super) const PROBE_LOAD_FACTORS: [f64; 5] = [0.05, 0.5, 1.0, 2.0, 3.0];
/// Slip ratios probed: locked to spinning at twice the road speed (the model's range, ch. 4 of
/// Pacejka, *Tyre and Vehicle Dynamics*).
const PROBE_KAPPAS: [f64; 5] = [-1.0, -0.1, 0.0, 0.05, 1.0];
/// Slip angles probed (rad), up to about 29 degrees, beyond a tire's peak.
const PROBE_ALPHAS_RAD: [f64; 5] = [-0.5, -0.05, 0.0, 0.1, 0.5];
/// Camber angles probed (rad), about 6 degrees each way (static camber plus roll camber).
const PROBE_GAMMAS_RAD: [f64; 3] = [-0.1, 0.0, 0.1];

/// The first probe point (in words) where the combined-slip forces of `c` are not finite.
pub(super) fn non_finite_at(c: &MfCoefficients) -> Option<String> {
    for load in PROBE_LOAD_FACTORS {
        let fz_n = load * c.fnomin_n;
        for kappa in PROBE_KAPPAS {
            for alpha in PROBE_ALPHAS_RAD {
                for gamma in PROBE_GAMMAS_RAD {
                    let f =
                        super::super::magic_formula::combined_forces(c, fz_n, kappa, alpha, gamma);
                    let values = [f.fx_n, f.fy_n, f.mu_x, f.mu_y, f.kx_n, f.ky_n_per_rad];
                    if values.iter().any(|v| !v.is_finite()) {
                        return Some(format!(
                            "Fx = {}, Fy = {} N at Fz = {fz_n} N, slip ratio {kappa}, slip angle \
                             {alpha} rad, camber {gamma} rad",
                            f.fx_n, f.fy_n
                        ));
                    }
                }
            }
        }
    }
    None
}

/// The error for coefficients whose forces are non-finite at `at`: names the first key (in the
/// file's table order) whose neutral value (0, or 1 for a scaling factor, or the built-in set's
/// for a required key) makes them finite everywhere.
pub(super) fn blame(c: &MfCoefficients, parsed: &Parsed<'_>, path: &str, at: String) -> TirError {
    let builtin = MfCoefficients::default();
    for field in FIELDS {
        let mut trial = c.clone();
        let value = *(field.slot)(&mut trial);
        *(field.slot)(&mut trial) = match field.kind {
            Kind::Required => *(field.slot)(&mut builtin.clone()),
            Kind::Optional => 0.0,
            Kind::Scaling => 1.0,
        };
        if non_finite_at(&trial).is_none() {
            return TirError::NonFiniteModel {
                path: path.to_owned(),
                line: parsed.entries.get(field.key).map_or(0, |e| e.line),
                key: field.key.to_owned(),
                value,
                at,
            };
        }
    }
    TirError::NonFiniteModel {
        path: path.to_owned(),
        line: 0,
        key: "<coefficients>".to_owned(),
        value: f64::NAN,
        at,
    }
}
