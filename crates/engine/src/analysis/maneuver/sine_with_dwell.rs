//! Sine with dwell and the slowly increasing steer that sizes it: FMVSS No. 126 (49 CFR 571.126,
//! Electronic stability control systems for light vehicles) and UN Regulation No. 140, which has
//! the same test. Performance: S5.2.1 / S5.2.2 (lateral stability) and S5.3 (responsiveness);
//! data processing: S7.11 (BOS, COS, the yaw rate peak); the amplitude A: S7.6.

use super::signal::{first_crossing, fit_line, value_at};
use super::steady_circle::G_MPS2;

/// S5.2.1: the yaw rate 1.00 s after COS at most this fraction of the peak.
pub const YAW_RATIO_1_00S_MAX: f64 = 0.35;
/// S5.2.2: the yaw rate 1.75 s after COS at most this fraction of the peak.
pub const YAW_RATIO_1_75S_MAX: f64 = 0.20;
/// S5.3.1: lateral displacement 1.07 s after BOS at least this (m; 6 ft, vehicles with a GVWR of
/// 3 500 kg or less, which the 1 200 kg paper car is).
pub const LATERAL_DISPLACEMENT_MIN_M: f64 = 1.83;
/// S5.3: the displacement requirement applies from this multiple of A on.
pub const DISPLACEMENT_FROM_A: f64 = 5.0;
/// S7.11.6: BOS is where the zeroed steering-wheel angle first reaches this (steering-wheel deg).
pub const BOS_THRESHOLD_DEG: f64 = 5.0;
/// S7.6: A is the steering-wheel angle for this lateral acceleration (g).
pub const A_LATERAL_ACCEL_G: f64 = 0.3;
/// The lateral-acceleration window of the regression for A (g): NHTSA's laboratory test procedure
/// TP-126 (data reduction of the slowly increasing steer) fits 0.1 g to 0.375 g.
pub const A_FIT_RANGE_G: (f64, f64) = (0.1, 0.375);

/// One sine-with-dwell run's signals, all the same length.
#[derive(Debug, Clone, Copy)]
pub struct SineWithDwellSignals<'a> {
    /// Sample times (s), increasing.
    pub t_s: &'a [f64],
    /// Steering-WHEEL angle (degrees, zeroed: 0 driving straight), as the regulation measures it.
    pub steer_wheel_deg: &'a [f64],
    /// Yaw rate (deg/s).
    pub yaw_rate_degps: &'a [f64],
    /// CG position, world frame (m).
    pub x_m: &'a [f64],
    /// CG position, world frame (m).
    pub y_m: &'a [f64],
    /// Heading (degrees, world frame, positive left).
    pub heading_deg: &'a [f64],
}

/// The S5.2 / S5.3 measures of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineWithDwellMetrics {
    /// Beginning of steer (s).
    pub bos_s: f64,
    /// Completion of steer (s).
    pub cos_s: f64,
    /// The yaw rate's first peak after the steer changes sign (deg/s, magnitude).
    pub yaw_rate_peak_degps: f64,
    /// Yaw rate 1.00 s after COS over the peak (fraction; `None` if the record ends before).
    pub yaw_ratio_1_00s: Option<f64>,
    /// Yaw rate 1.75 s after COS over the peak (fraction; `None` if the record ends before).
    pub yaw_ratio_1_75s: Option<f64>,
    /// Lateral displacement of the CG from its path at BOS, 1.07 s after BOS, towards the first
    /// steer (m; `None` if the record ends before).
    pub lateral_displacement_m: Option<f64>,
}

/// BOS, COS, the yaw-rate ratios and the lateral displacement of one sine-with-dwell run.
///
/// - BOS (S7.11.6): the first instant the steering-wheel angle reaches [`BOS_THRESHOLD_DEG`] in
///   magnitude; its sign is the first lobe's.
/// - COS (S7.11.6): the instant the steering-wheel angle returns to zero after the dwell: the first
///   zero after the opposite lobe's extreme (the dwell's start).
/// - The peak (S5.2.1 "the first peak value of yaw rate recorded after the steering wheel angle
///   changes sign"): the largest yaw rate of the second lobe's sign from the sign change to
///   COS + 1.00 s; a record that never settles there makes a ratio near 1, a fail.
/// - The ratios: the yaw rate (signed as the second lobe) at COS + 1.00 s and COS + 1.75 s over the
///   peak, interpolated between samples. Negative when the yaw rate has crossed back.
/// - The lateral displacement (S5.3.1 measures it by integrating the lateral acceleration
///   twice; with the CG's positions at hand this projects them instead): the CG's offset at
///   BOS + 1.07 s from the straight line through its BOS position along its BOS heading, positive
///   towards the first lobe.
///
/// `None` when the steer never reaches BOS, never changes sign or never returns to zero.
pub fn sine_with_dwell_metrics(s: &SineWithDwellSignals) -> Option<SineWithDwellMetrics> {
    let n = [
        s.t_s.len(),
        s.steer_wheel_deg.len(),
        s.yaw_rate_degps.len(),
        s.x_m.len(),
        s.y_m.len(),
        s.heading_deg.len(),
    ]
    .into_iter()
    .min()?;
    let t = &s.t_s[..n];
    let k_bos = s.steer_wheel_deg[..n]
        .iter()
        .position(|d| d.abs() >= BOS_THRESHOLD_DEG)?;
    let first = s.steer_wheel_deg[k_bos].signum();
    // The first lobe's sign made positive: the second lobe is negative, the yaw peak negative.
    let steer: Vec<f64> = s.steer_wheel_deg[..n].iter().map(|d| first * d).collect();
    let bos_s = if k_bos == 0 {
        t[0]
    } else {
        first_crossing(t, &steer, BOS_THRESHOLD_DEG, k_bos - 1)?
    };
    let t_sign = first_crossing(t, &steer, 0.0, k_bos)?;
    let k_sign = t.partition_point(|&ti| ti < t_sign);
    let (k_dwell, _) =
        steer
            .iter()
            .enumerate()
            .skip(k_sign)
            .fold(
                (k_sign, f64::INFINITY),
                |b, (k, &d)| if d < b.1 { (k, d) } else { b },
            );
    if steer[k_dwell] >= 0.0 {
        return None;
    }
    let cos_s = first_crossing(t, &steer, 0.0, k_dwell)?;
    let yaw: Vec<f64> = s.yaw_rate_degps[..n].iter().map(|r| -first * r).collect();
    let peak = t
        .iter()
        .zip(&yaw)
        .filter(|(ti, _)| **ti >= t_sign && **ti <= cos_s + 1.0)
        .map(|(_, r)| *r)
        .fold(f64::NEG_INFINITY, f64::max);
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let ratio = |dt: f64| value_at(t, &yaw, cos_s + dt).map(|r| r / peak);
    let lateral_displacement_m = value_at(t, s.x_m, bos_s + 1.07).and_then(|x| {
        let y = value_at(t, s.y_m, bos_s + 1.07)?;
        let (x0, y0) = (value_at(t, s.x_m, bos_s)?, value_at(t, s.y_m, bos_s)?);
        let h = value_at(t, s.heading_deg, bos_s)?.to_radians();
        // Offset along the BOS heading's left normal (-sin h, cos h).
        Some(first * (-(x - x0) * h.sin() + (y - y0) * h.cos()))
    });
    Some(SineWithDwellMetrics {
        bos_s,
        cos_s,
        yaw_rate_peak_degps: peak,
        yaw_ratio_1_00s: ratio(1.0),
        yaw_ratio_1_75s: ratio(1.75),
        lateral_displacement_m,
    })
}

/// The S5.2 and S5.3 verdict of one run at `amplitude_over_a` times A: both ratios within their
/// limits, and from [`DISPLACEMENT_FROM_A`] on the displacement at least
/// [`LATERAL_DISPLACEMENT_MIN_M`]. A measure the record does not reach fails.
pub fn sine_with_dwell_pass(m: &SineWithDwellMetrics, amplitude_over_a: f64) -> bool {
    let below = |v: Option<f64>, max: f64| v.is_some_and(|v| v <= max);
    let stable = below(m.yaw_ratio_1_00s, YAW_RATIO_1_00S_MAX)
        && below(m.yaw_ratio_1_75s, YAW_RATIO_1_75S_MAX);
    let responsive = amplitude_over_a < DISPLACEMENT_FROM_A - 1e-9
        || m.lateral_displacement_m
            .is_some_and(|d| d >= LATERAL_DISPLACEMENT_MIN_M);
    stable && responsive
}

/// A of the slowly increasing steer (S7.6): the steering-wheel angle (deg) at
/// [`A_LATERAL_ACCEL_G`], from the least-squares line of lateral acceleration against
/// steering-wheel angle over [`A_FIT_RANGE_G`]. Left and right runs are mirrored to positive
/// values; the regulation averages three runs per direction and rounds to 0.1 deg, done by the
/// caller if it wants (one run of a deterministic simulation is the average). `None` with fewer
/// than 10 samples in the window or a line too flat to reach 0.3 g.
pub fn slowly_increasing_steer_a_deg(
    steer_wheel_deg: &[f64],
    lateral_accel_mps2: &[f64],
) -> Option<f64> {
    let (lo, hi) = (A_FIT_RANGE_G.0 * G_MPS2, A_FIT_RANGE_G.1 * G_MPS2);
    let pts: Vec<(f64, f64)> = steer_wheel_deg
        .iter()
        .zip(lateral_accel_mps2)
        .filter(|(d, a)| d.signum() == a.signum() && (lo..=hi).contains(&a.abs()))
        .map(|(d, a)| (d.abs(), a.abs()))
        .collect();
    if pts.len() < 10 {
        return None;
    }
    let line = fit_line(pts)?;
    (line.slope > 1e-9).then(|| (A_LATERAL_ACCEL_G * G_MPS2 - line.intercept) / line.slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const F_HZ: f64 = 0.7;

    /// The regulation's steer (S7.9): `amp sin(2 pi 0.7 t)` from t = 0, held 0.5 s at the second
    /// peak, then the last quarter period back to zero (COS = 1/0.7 + 0.5 s), zero after.
    fn steer(amp: f64, t: f64) -> f64 {
        let quarter3 = 0.75 / F_HZ;
        if t < 0.0 {
            0.0
        } else if t < quarter3 {
            amp * (2.0 * PI * F_HZ * t).sin()
        } else if t < quarter3 + 0.5 {
            -amp
        } else if t < 1.0 / F_HZ + 0.5 {
            amp * (2.0 * PI * F_HZ * (t - 0.5)).sin()
        } else {
            0.0
        }
    }

    struct Rec {
        cols: [Vec<f64>; 6],
    }

    /// A run of first lobe `dir` (+1 left): the yaw rate +10 deg/s bump during the first lobe,
    /// then linear to -20 deg/s at t = 1.5 s and `-20 exp(-(t - 1.5)/tau)` after; the CG
    /// `2 ((t - BOS)/1.07)^2` m to the first lobe's side of a straight line heading 30 deg.
    fn rec(amp: f64, dir: f64, tau: f64, bos: f64) -> Rec {
        let t_sign = 0.5 / F_HZ;
        let h = 30f64.to_radians();
        let mut cols: [Vec<f64>; 6] = Default::default();
        // 1 ms samples: the steer's return to zero is found within one sample's slope.
        for k in 0..=5000 {
            let t = -0.5 + k as f64 * 0.001;
            let yaw = if t < 0.0 {
                0.0
            } else if t < t_sign {
                10.0 * (PI * t / t_sign).sin()
            } else if t < 1.5 {
                -20.0 * (t - t_sign) / (1.5 - t_sign)
            } else {
                -20.0 * (-(t - 1.5) / tau).exp()
            };
            let fwd = 22.0 * t;
            let lat = if t > bos {
                2.0 * ((t - bos) / 1.07).powi(2)
            } else {
                0.0
            };
            let lat = dir * lat;
            let row = [
                t,
                dir * steer(amp, t),
                dir * yaw,
                5.0 + fwd * h.cos() - lat * h.sin(),
                -3.0 + fwd * h.sin() + lat * h.cos(),
                30.0,
            ];
            for (c, v) in cols.iter_mut().zip(row) {
                c.push(v);
            }
        }
        Rec { cols }
    }

    fn metrics(r: &Rec) -> SineWithDwellMetrics {
        let c = &r.cols;
        sine_with_dwell_metrics(&SineWithDwellSignals {
            t_s: &c[0],
            steer_wheel_deg: &c[1],
            yaw_rate_degps: &c[2],
            x_m: &c[3],
            y_m: &c[4],
            heading_deg: &c[5],
        })
        .unwrap()
    }

    #[test]
    fn bos_cos_ratios_and_displacement_are_the_regulations() {
        let (amp, tau) = (120.0_f64, 0.7);
        let bos = (5.0 / amp).asin() / (2.0 * PI * F_HZ);
        let cos = 1.0 / F_HZ + 0.5;
        for dir in [1.0, -1.0] {
            let m = metrics(&rec(amp, dir, tau, bos));
            assert!((m.bos_s - bos).abs() < 1e-3, "{m:?}");
            assert!((m.cos_s - cos).abs() < 1e-3, "{m:?}");
            assert!((m.yaw_rate_peak_degps - 20.0).abs() < 1e-9, "{m:?}");
            for (got, dt) in [(m.yaw_ratio_1_00s, 1.0), (m.yaw_ratio_1_75s, 1.75)] {
                let want = (-(cos + dt - 1.5) / tau).exp();
                assert!((got.unwrap() - want).abs() < 2e-3, "{got:?} vs {want}");
            }
            assert!(
                (m.lateral_displacement_m.unwrap() - 2.0).abs() < 1e-2,
                "{m:?}"
            );
        }
    }

    #[test]
    fn the_verdict_follows_the_limits() {
        let bos = (5.0 / 120.0f64).asin() / (2.0 * PI * F_HZ);
        // tau 0.7 s: ratios exp(-1.43/0.7) = 0.13 and 0.046, pass; tau 2 s: 0.49, fail.
        let good = metrics(&rec(120.0, 1.0, 0.7, bos));
        let bad = metrics(&rec(120.0, 1.0, 2.0, bos));
        assert!(sine_with_dwell_pass(&good, 5.0));
        assert!(!sine_with_dwell_pass(&bad, 2.0));
        let mut short = good;
        short.lateral_displacement_m = Some(1.8);
        assert!(
            sine_with_dwell_pass(&short, 4.5),
            "no displacement mark below 5 A"
        );
        assert!(
            !sine_with_dwell_pass(&short, 5.0),
            "1.8 m < 1.83 m from 5 A on"
        );
        short.yaw_ratio_1_75s = None;
        assert!(
            !sine_with_dwell_pass(&short, 1.5),
            "a record too short fails"
        );
    }

    #[test]
    fn a_is_the_regression_angle_for_0_3_g() {
        // 13.5 deg/s (S7.6.1) from t = 0; a_y = 0.05 (delta - 2) m/s^2 up to 4.5 m/s^2, then
        // saturating (outside the 0.375 g window): A = 2 + 0.3 g / 0.05.
        for dir in [1.0, -1.0] {
            let (mut sw, mut ay) = (vec![], vec![]);
            for k in 0..2000 {
                let d = 13.5 * k as f64 * 0.005;
                let a = (0.05 * (d - 2.0)).max(0.0);
                let a = if a > 4.5 { 4.5 + 0.3 * (a - 4.5) } else { a };
                sw.push(dir * d);
                ay.push(dir * a);
            }
            let a = slowly_increasing_steer_a_deg(&sw, &ay).unwrap();
            assert!((a - (2.0 + 0.3 * G_MPS2 / 0.05)).abs() < 1e-9, "{a}");
        }
        assert!(slowly_increasing_steer_a_deg(&[1.0; 5], &[1.0; 5]).is_none());
    }
}
