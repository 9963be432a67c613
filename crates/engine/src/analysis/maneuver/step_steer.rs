//! Step steer, ISO 7401:2011 ("Road vehicles: lateral transient response test methods, open-loop
//! test methods"), clause 8.2 (step input) and its evaluation, clause 10.2: times are measured
//! from the 50 % steer instant, the instant the steer reaches half its steady value.

use super::signal::first_crossing;

/// Default length of the record's end taken as steady state (s): ISO 7401 clause 10.2 takes the
/// steady-state values once the response has settled; a step steer at 80 km/h settles within ~1 s
/// (its response times are 0.1-0.5 s), so the last second of a 3-4 s record is steady.
pub const STEADY_WINDOW_S: f64 = 1.0;
/// The response time is to this fraction of the steady yaw rate (ISO 7401 clause 3: 90 %).
pub const RESPONSE_FRACTION: f64 = 0.9;

/// A response whose maximum passes its steady value by less than this (%) has no peak: ISO 7401's
/// peak response time is the time to the peak of an overshooting response, and the maximum of one
/// that creeps up to its steady value is wherever the creep ends (a time that means nothing).
pub const PEAK_MIN_OVERSHOOT_PCT: f64 = 0.5;

/// ISO 7401's step-steer yaw-rate characteristics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSteerMetrics {
    /// Yaw-rate response time T_r: 50 % steer instant to 90 % of the steady yaw rate (s).
    pub yaw_rate_response_time_s: f64,
    /// Yaw-rate peak response time T_max: 50 % steer instant to the yaw rate's peak (s); `None`
    /// when the response has no peak (overshoot below [`PEAK_MIN_OVERSHOOT_PCT`]).
    pub yaw_rate_peak_time_s: Option<f64>,
    /// Overshoot (peak - steady) / steady (%); 0 when the yaw rate never passes its steady value.
    pub yaw_rate_overshoot_pct: f64,
    /// Steady yaw gain: steady yaw rate over steady steer ((deg/s)/deg, road-wheel steer).
    pub steady_yaw_gain_degps_per_deg: f64,
    /// The 50 % steer instant (s).
    pub steer_50pct_s: f64,
}

/// The step-steer metrics of a record (`t_s` increasing; steer in road-wheel degrees, yaw rate in
/// deg/s). The steady values are the means over the last `steady_window_s`. `None` when the steer
/// or the yaw rate has no steady value away from zero, or the yaw rate never reaches 90 % of it.
pub fn step_steer_metrics(
    t_s: &[f64],
    steer_deg: &[f64],
    yaw_rate_degps: &[f64],
    steady_window_s: f64,
) -> Option<StepSteerMetrics> {
    let n = t_s.len().min(steer_deg.len()).min(yaw_rate_degps.len());
    if n < 3 {
        return None;
    }
    let from = t_s[n - 1] - steady_window_s;
    let k0 = t_s[..n].partition_point(|&t| t < from);
    let mean = |y: &[f64]| y[k0..n].iter().sum::<f64>() / (n - k0) as f64;
    let (steer_ss, yaw_ss) = (mean(steer_deg), mean(yaw_rate_degps));
    if steer_ss.abs() < 1e-9 || yaw_ss.abs() < 1e-9 || !(steer_ss * yaw_ss).is_finite() {
        return None;
    }
    // Work on the positive side: a right step is a mirrored left one.
    let sgn = steer_ss.signum();
    let steer: Vec<f64> = steer_deg[..n].iter().map(|d| sgn * d).collect();
    let yaw: Vec<f64> = yaw_rate_degps[..n].iter().map(|r| sgn * r).collect();
    let yaw_ss = sgn * yaw_ss;
    let t50 = first_crossing(t_s, &steer, 0.5 * steer_ss.abs(), 0)?;
    let k50 = t_s[..n].partition_point(|&t| t < t50).min(n - 1);
    let t90 = first_crossing(t_s, &yaw, RESPONSE_FRACTION * yaw_ss, k50)?;
    let (k_peak, peak) =
        yaw.iter()
            .enumerate()
            .skip(k50)
            .fold((k50, f64::NEG_INFINITY), |best, (k, &r)| {
                if r > best.1 { (k, r) } else { best }
            });
    let overshoot_pct = ((peak - yaw_ss) / yaw_ss * 100.0).max(0.0);
    Some(StepSteerMetrics {
        yaw_rate_response_time_s: t90 - t50,
        yaw_rate_peak_time_s: (overshoot_pct >= PEAK_MIN_OVERSHOOT_PCT).then(|| t_s[k_peak] - t50),
        yaw_rate_overshoot_pct: overshoot_pct,
        steady_yaw_gain_degps_per_deg: yaw_ss / steer_ss.abs(),
        steer_50pct_s: t50,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steer ramped 0 -> `d` deg over 0.1 s from t = 1 s (50 % instant 1.05 s); the yaw rate
    /// answers from the 50 % instant with `response(tau)`.
    fn record(d: f64, response: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=5000).map(|k| k as f64 * 0.001).collect();
        let steer = t
            .iter()
            .map(|&t| d * ((t - 1.0) / 0.1).clamp(0.0, 1.0))
            .collect();
        let yaw = t.iter().map(|&t| d.signum() * response(t - 1.05)).collect();
        (t, steer, yaw)
    }

    #[test]
    fn first_order_response_time_is_tau_ln10() {
        let tau = 0.15;
        let r_ss = 12.0;
        let (t, s, y) = record(2.0, |t| {
            if t > 0.0 {
                r_ss * (1.0 - (-t / tau).exp())
            } else {
                0.0
            }
        });
        let m = step_steer_metrics(&t, &s, &y, STEADY_WINDOW_S).unwrap();
        assert!((m.steer_50pct_s - 1.05).abs() < 1e-9);
        assert!(
            (m.yaw_rate_response_time_s - tau * 10f64.ln()).abs() < 1e-3,
            "{m:?}"
        );
        assert!(m.yaw_rate_overshoot_pct < 1e-6, "{m:?}");
        assert_eq!(
            m.yaw_rate_peak_time_s, None,
            "a first-order response has no peak"
        );
        assert!(
            (m.steady_yaw_gain_degps_per_deg - 6.0).abs() < 1e-6,
            "{m:?}"
        );
    }

    #[test]
    fn second_order_overshoot_and_peak_time() {
        // Unit step of a second-order system: overshoot exp(-zeta pi / sqrt(1 - zeta^2)), peak at
        // pi / (wn sqrt(1 - zeta^2)) (Ogata, Modern Control Engineering, 5th ed., sec. 5-3).
        let (zeta, wn, r_ss) = (0.4_f64, 12.0_f64, 10.0);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        let step = move |t: f64| {
            if t <= 0.0 {
                return 0.0;
            }
            let e = (-zeta * wn * t).exp() / (1.0 - zeta * zeta).sqrt();
            r_ss * (1.0 - e * (wd * t + phi).sin())
        };
        for d in [1.5, -1.5] {
            let (t, s, y) = record(d, step);
            let m = step_steer_metrics(&t, &s, &y, STEADY_WINDOW_S).unwrap();
            let overshoot =
                100.0 * (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
            assert!(
                (m.yaw_rate_overshoot_pct - overshoot).abs() < 0.05,
                "{m:?} vs {overshoot}"
            );
            assert!(
                (m.yaw_rate_peak_time_s.unwrap() - std::f64::consts::PI / wd).abs() < 2e-3,
                "{m:?}"
            );
            assert!(
                (m.steady_yaw_gain_degps_per_deg - r_ss / 1.5).abs() < 1e-3,
                "{m:?}"
            );
        }
    }

    #[test]
    fn no_steady_steer_gives_none() {
        let (t, s, y) = record(0.0, |_| 0.0);
        assert!(step_steer_metrics(&t, &s, &y, STEADY_WINDOW_S).is_none());
        assert!(step_steer_metrics(&[0.0], &[1.0], &[1.0], 1.0).is_none());
    }
}
