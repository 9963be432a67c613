//! The characteristic curves an engineer checks a tire property file with, computed from the
//! steady-state Magic Formula of [`super::magic_formula`] at zero camber: pure lateral force
//! against slip angle, pure longitudinal force against slip ratio, the friction ellipse (combined
//! Fx and Fy at fixed slip angles while the slip ratio is swept) and the cornering stiffness
//! against load. Pure computation; `tvdsim tire` writes it as CSV, PNG and JSON.
//!
//! Signs are those of the property file (ISO / TYDEX W-axis, see [`super::magic_formula`]): for an
//! ISO-signed set a positive slip angle gives a negative Fy. The cornering stiffness is reported
//! as `C = -dFy0/dalpha` at zero slip (`-Ky`, MF 5.2 eq. 4.E25), the side force per radian that
//! opposes the slip, so it is positive for an ISO-signed set.

use super::coefficients::MfCoefficients;
use super::magic_formula::{combined_forces, nominal_load_n};

/// Slip angles of the Fy curve: -15..15 deg in 0.25 deg steps (a passenger tire peaks at 5-10 deg,
/// so the range shows the peak and the fall beyond it).
pub const SLIP_ANGLE_RANGE_DEG: (f64, f64, usize) = (-15.0, 15.0, 121);
/// Slip ratios of the Fx curve: -1 (locked) to 1 (spinning at twice the road speed), step 0.01:
/// the range of MF 5.2 fits (`[LONG_SLIP_RANGE]` is typically -1..1).
pub const SLIP_RATIO_RANGE: (f64, f64, usize) = (-1.0, 1.0, 201);
/// Slip angles of the friction ellipse, deg.
pub const ELLIPSE_SLIP_ANGLES_DEG: [f64; 4] = [2.0, 4.0, 8.0, 12.0];
/// Default loads, as fractions of the nominal load FNOMIN * LFZO (2, 4, 6, 8 kN for the built-in
/// 4 kN tire): from a lightly loaded inner wheel to a heavily loaded outer one.
pub const DEFAULT_LOAD_FRACTIONS: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// The pure-slip curves at one load.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCurves {
    /// Wheel load, N.
    pub fz_n: f64,
    /// `(alpha_deg, Fy0_n)` at zero slip ratio.
    pub fy_pure: Vec<(f64, f64)>,
    /// `(kappa, Fx0_n)` at zero slip angle.
    pub fx_pure: Vec<(f64, f64)>,
}

/// Combined forces at one slip angle while the slip ratio is swept over [`SLIP_RATIO_RANGE`].
#[derive(Debug, Clone, PartialEq)]
pub struct EllipseCurve {
    /// Wheel load, N.
    pub fz_n: f64,
    /// The fixed slip angle, deg.
    pub alpha_deg: f64,
    /// `(kappa, Fx_n, Fy_n)` along the sweep.
    pub points: Vec<(f64, f64, f64)>,
}

/// Everything `tvdsim tire` shows.
#[derive(Debug, Clone, PartialEq)]
pub struct TireCurves {
    /// Pure-slip curves, one per requested load, in the order given.
    pub curves: Vec<LoadCurves>,
    /// The friction ellipse at the nominal load, one curve per [`ELLIPSE_SLIP_ANGLES_DEG`].
    pub ellipse: Vec<EllipseCurve>,
    /// `(Fz_n, C_n_per_rad)` at the requested loads.
    pub cornering_stiffness: Vec<(f64, f64)>,
    /// `(Fz_n, C_n_per_rad)` from 0.05 to 3 times the nominal load (60 points), for the plot.
    pub cornering_stiffness_sweep: Vec<(f64, f64)>,
}

/// `n` evenly spaced values from `lo` to `hi`.
fn grid(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
}

/// The default loads for `c`: [`DEFAULT_LOAD_FRACTIONS`] of its nominal load, N.
pub fn default_loads_n(c: &MfCoefficients) -> Vec<f64> {
    DEFAULT_LOAD_FRACTIONS
        .iter()
        .map(|f| f * nominal_load_n(c))
        .collect()
}

/// Cornering stiffness `-dFy0/dalpha` at zero slip and camber, N/rad (see the module docs).
pub fn cornering_stiffness_n_per_rad(c: &MfCoefficients, fz_n: f64) -> f64 {
    -combined_forces(c, fz_n, 0.0, 0.0, 0.0).ky_n_per_rad
}

/// The curves of `c` at the loads `loads_n` (N, each > 0), all at zero camber.
pub fn tire_curves(c: &MfCoefficients, loads_n: &[f64]) -> TireCurves {
    let (a0, a1, na) = SLIP_ANGLE_RANGE_DEG;
    let (k0, k1, nk) = SLIP_RATIO_RANGE;
    let curves = loads_n
        .iter()
        .map(|&fz| LoadCurves {
            fz_n: fz,
            fy_pure: grid(a0, a1, na)
                .map(|a| (a, combined_forces(c, fz, 0.0, a.to_radians(), 0.0).fy0_n))
                .collect(),
            fx_pure: grid(k0, k1, nk)
                .map(|k| (k, combined_forces(c, fz, k, 0.0, 0.0).fx0_n))
                .collect(),
        })
        .collect();
    let fz0 = nominal_load_n(c);
    let ellipse = ELLIPSE_SLIP_ANGLES_DEG
        .iter()
        .map(|&a| EllipseCurve {
            fz_n: fz0,
            alpha_deg: a,
            points: grid(k0, k1, nk)
                .map(|k| {
                    let m = combined_forces(c, fz0, k, a.to_radians(), 0.0);
                    (k, m.fx_n, m.fy_n)
                })
                .collect(),
        })
        .collect();
    TireCurves {
        curves,
        ellipse,
        cornering_stiffness: loads_n
            .iter()
            .map(|&fz| (fz, cornering_stiffness_n_per_rad(c, fz)))
            .collect(),
        cornering_stiffness_sweep: grid(0.05 * fz0, 3.0 * fz0, 60)
            .map(|fz| (fz, cornering_stiffness_n_per_rad(c, fz)))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_are_the_magic_formula_at_the_requested_loads() {
        let c = MfCoefficients::default();
        let loads = default_loads_n(&c);
        assert_eq!(loads, [2000.0, 4000.0, 6000.0, 8000.0]);
        let t = tire_curves(&c, &loads);
        assert_eq!(t.curves.len(), 4);
        for (lc, &fz) in t.curves.iter().zip(&loads) {
            assert_eq!(lc.fz_n, fz);
            assert_eq!(lc.fy_pure.len(), 121);
            assert_eq!(lc.fy_pure[0].0, -15.0);
            assert_eq!(lc.fy_pure[120].0, 15.0);
            assert_eq!(lc.fx_pure[100].0, 0.0);
            // Spot values against the formula itself.
            let (a, fy) = lc.fy_pure[80];
            assert_eq!(fy, combined_forces(&c, fz, 0.0, a.to_radians(), 0.0).fy0_n);
            // ISO signs: positive slip angle, negative Fy; driving slip, positive Fx.
            assert!(lc.fy_pure[100].1 < 0.0 && lc.fx_pure[150].1 > 0.0);
        }
        // The cornering stiffness is the slope of the Fy curve at zero slip (the curve's own
        // points at +-0.25 deg, through the small SHy and the E jump of PEY3: within 1 %).
        let lc = &t.curves[1];
        let slope = -(lc.fy_pure[61].1 - lc.fy_pure[59].1) / 0.5f64.to_radians();
        let c4 = t.cornering_stiffness[1].1;
        assert!((slope - c4).abs() < 0.01 * c4, "{slope} vs {c4}");
        // Combined slip stays inside the pure-slip envelope (Fy = Gyk Fy0 + SVyk with Gyk <= 1:
        // all but the kappa-induced side force SVyk). Gyk is normalised at kappa = 0 but peaks
        // at kappa = -RHY1, so within |kappa + RHY1| < RHY1 (-0.018..0) it exceeds 1 slightly:
        // MF 5.2's own shape, left out of the check.
        for e in &t.ellipse {
            let pure_fy = combined_forces(&c, e.fz_n, 0.0, e.alpha_deg.to_radians(), 0.0).fy0_n;
            for &(k, fx, fy) in &e.points {
                let pure_fx = combined_forces(&c, e.fz_n, k, 0.0, 0.0).fx0_n;
                assert!(
                    fx.abs() <= pure_fx.abs() + 1e-9,
                    "alpha {} kappa {k}",
                    e.alpha_deg
                );
                let svyk = combined_forces(&c, e.fz_n, k, e.alpha_deg.to_radians(), 0.0).svyk_n;
                if (k + c.rhy1).abs() < c.rhy1.abs() {
                    continue;
                }
                assert!(
                    (fy - svyk).abs() <= pure_fy.abs() + 1e-9,
                    "alpha {} kappa {k}",
                    e.alpha_deg
                );
            }
        }
    }
}
