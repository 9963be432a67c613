//! Steady-state circular driving, ISO 4138:2021 ("Passenger cars: steady-state circular driving
//! behaviour, open-loop test methods"), the constant-radius method (clause 6.2, speed raised in
//! small steps or slowly and continuously), evaluated as in its clause 8 (data evaluation).

use super::signal::{Line, fit_line, moving_average};

/// Standard gravity (m/s^2, CGPM 1901 / ISO 80000-3), the `g` of "deg/g".
pub const G_MPS2: f64 = 9.80665;

/// Lower end of the lateral accelerations the linear-range fit uses (m/s^2, ~0.05 g). Below it the
/// steer change is the size of the quasi-steady noise; ISO 4138 clause 8 evaluates gradients "in
/// the linear range" without a number, so this and [`LINEAR_FIT_MAX_MPS2`] are our choice.
pub const LINEAR_FIT_MIN_MPS2: f64 = 0.5;
/// Upper end of the linear-range fit (m/s^2, ~0.3 g): passenger-car tires are close to linear up
/// to ~0.4 g (Milliken & Milliken, Race Car Vehicle Dynamics, 1995, ch. 5), so 0.3 g stays inside.
pub const LINEAR_FIT_MAX_MPS2: f64 = 3.0;
/// Width of the lateral-acceleration bins the knee search averages over (m/s^2).
pub const KNEE_BIN_MPS2: f64 = 0.25;
/// The linear range ends where the binned steer (Ackermann steer removed) leaves the linear fit by
/// more than this (road-wheel degrees). 0.1 deg road wheel is ~1.6 deg at a 16:1 steering wheel,
/// just above ISO 4138's +/-1 deg steering-wheel-angle accuracy (its clause 5.2), so a deviation
/// this large is the car, not the instruments.
pub const KNEE_DEVIATION_DEG: f64 = 0.1;
/// Averaging window for the maximum lateral acceleration (s): the quasi-steady value, not a spike
/// of one tick's numerically differentiated velocity.
pub const MAX_AY_WINDOW_S: f64 = 0.5;

/// One steady-circle run's signals, all the same length, one entry per sample.
#[derive(Debug, Clone, Copy)]
pub struct SteadyCircleSignals<'a> {
    /// Sample times (s), increasing.
    pub t_s: &'a [f64],
    /// Lateral acceleration (m/s^2).
    pub lateral_accel_mps2: &'a [f64],
    /// Road-wheel steer angle (degrees, the mean of the front pair).
    pub steer_deg: &'a [f64],
    /// Yaw rate (degrees/s).
    pub yaw_rate_degps: &'a [f64],
    /// Speed (m/s).
    pub speed_mps: &'a [f64],
    /// Body sideslip angle at the CG (degrees).
    pub sideslip_deg: &'a [f64],
}

/// What ISO 4138 reports of a run (the sign is that of a left turn: a right circle is mirrored).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyCircleMetrics {
    /// Understeer gradient (road-wheel deg/g): d(delta - delta_A)/d(a_y) in the linear range.
    pub understeer_gradient_deg_per_g: f64,
    /// Lateral acceleration where the curve stops being linear (m/s^2); `None` when it stays
    /// within [`KNEE_DEVIATION_DEG`] of the line up to the run's highest acceleration.
    pub linear_limit_mps2: Option<f64>,
    /// Highest quasi-steady lateral acceleration ([`MAX_AY_WINDOW_S`] average, m/s^2).
    pub max_lateral_accel_mps2: f64,
    /// Sideslip gradient d(beta)/d(a_y) in the linear range (deg/g).
    pub sideslip_gradient_deg_per_g: f64,
}

/// The steady-circle metrics of a run of a car with wheelbase `wheelbase_m`.
///
/// The Ackermann (kinematic) steer is subtracted sample by sample as
/// `delta_A = L * kappa = L * r / v` (rad; ISO 4138 clause 3 and Gillespie, Fundamentals of
/// Vehicle Dynamics, 1992, eq. 6-15 `delta = L/R + K a_y`), with the path curvature `kappa = r / v`
/// from the measured yaw rate and speed. On the constant-radius method `kappa` is the circle's
/// `1/R` and the subtraction changes only the intercept; taking it per sample also keeps the
/// gradient right when the driver's path wanders off the circle.
///
/// The understeer gradient is the least-squares slope of `delta - delta_A` against `a_y` over
/// [`LINEAR_FIT_MIN_MPS2`, `LINEAR_FIT_MAX_MPS2`], times g; the sideslip gradient likewise for
/// `beta`. The linear range ends at the first [`KNEE_BIN_MPS2`] bin above the fit's lower end
/// whose mean `delta - delta_A` is more than [`KNEE_DEVIATION_DEG`] from that line (the bin's
/// centre is reported). `None` when fewer than 10 samples fall in the fit range or it holds no
/// spread of `a_y`.
pub fn steady_circle_metrics(
    s: &SteadyCircleSignals,
    wheelbase_m: f64,
) -> Option<SteadyCircleMetrics> {
    let n = [
        s.t_s.len(),
        s.lateral_accel_mps2.len(),
        s.steer_deg.len(),
        s.yaw_rate_degps.len(),
        s.speed_mps.len(),
        s.sideslip_deg.len(),
    ]
    .into_iter()
    .min()?;
    // Mirror a right-hand circle so every gradient has a left turn's sign.
    let sign = if s.lateral_accel_mps2[..n].iter().sum::<f64>() < 0.0 {
        -1.0
    } else {
        1.0
    };
    let ay: Vec<f64> = s.lateral_accel_mps2[..n].iter().map(|a| sign * a).collect();
    let net_steer: Vec<f64> = (0..n)
        .map(|k| {
            let v = s.speed_mps[k];
            let ackermann_deg = if v > 0.5 {
                (wheelbase_m * s.yaw_rate_degps[k].to_radians() / v).to_degrees()
            } else {
                f64::NAN
            };
            sign * (s.steer_deg[k] - ackermann_deg)
        })
        .collect();
    let in_fit = |a: f64| (LINEAR_FIT_MIN_MPS2..=LINEAR_FIT_MAX_MPS2).contains(&a);
    let fit_points: Vec<(f64, f64)> = (0..n)
        .filter(|&k| in_fit(ay[k]) && net_steer[k].is_finite())
        .map(|k| (ay[k], net_steer[k]))
        .collect();
    if fit_points.len() < 10 {
        return None;
    }
    let steer_line = fit_line(fit_points)?;
    let beta_line = fit_line(
        (0..n)
            .filter(|&k| in_fit(ay[k]))
            .map(|k| (ay[k], sign * s.sideslip_deg[k])),
    )?;
    let smoothed = moving_average(&s.t_s[..n], &ay, MAX_AY_WINDOW_S);
    let max_ay = smoothed.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(SteadyCircleMetrics {
        understeer_gradient_deg_per_g: steer_line.slope * G_MPS2,
        linear_limit_mps2: knee_mps2(&ay, &net_steer, &steer_line),
        max_lateral_accel_mps2: max_ay,
        sideslip_gradient_deg_per_g: beta_line.slope * G_MPS2,
    })
}

/// The centre of the first bin (from [`LINEAR_FIT_MIN_MPS2`] up) whose mean leaves `line` by more
/// than [`KNEE_DEVIATION_DEG`].
fn knee_mps2(ay: &[f64], net_steer: &[f64], line: &Line) -> Option<f64> {
    let top = ay.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bins = ((top - LINEAR_FIT_MIN_MPS2) / KNEE_BIN_MPS2)
        .ceil()
        .max(0.0) as usize;
    let mut sums = vec![(0.0, 0usize); bins];
    for (&a, &d) in ay.iter().zip(net_steer) {
        if a >= LINEAR_FIT_MIN_MPS2 && d.is_finite() {
            let b = (((a - LINEAR_FIT_MIN_MPS2) / KNEE_BIN_MPS2) as usize).min(bins - 1);
            sums[b].0 += d;
            sums[b].1 += 1;
        }
    }
    sums.iter().enumerate().find_map(|(b, &(sum, count))| {
        let centre = LINEAR_FIT_MIN_MPS2 + (b as f64 + 0.5) * KNEE_BIN_MPS2;
        (count > 0 && (sum / count as f64 - line.at(centre)).abs() > KNEE_DEVIATION_DEG)
            .then_some(centre)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const L_M: f64 = 2.6;
    const R_M: f64 = 40.0;

    /// A car on a 40 m circle, speed raised slowly to `ay_max` then held: steer = Ackermann +
    /// `k` deg/g linear, plus `c (a_y - 5)^2` deg beyond 5 m/s^2 (so the knee is where
    /// `c (a_y - 5)^2` = 0.1 deg); sideslip = `b` deg/g.
    fn run(k_deg_per_g: f64, c: f64, b_deg_per_g: f64, ay_max: f64, mirror: f64) -> Vec<[f64; 6]> {
        let dt = 0.01;
        let v_max = (ay_max * R_M).sqrt();
        let mut out = Vec::new();
        let mut t: f64 = 0.0;
        loop {
            let v = (3.0 + 0.2 * t).min(v_max);
            let ay = v * v / R_M;
            let r = (v / R_M).to_degrees();
            let nonlin = if ay > 5.0 {
                c * (ay - 5.0).powi(2)
            } else {
                0.0
            };
            let delta = (L_M / R_M).to_degrees() + k_deg_per_g * ay / G_MPS2 + nonlin;
            let beta = b_deg_per_g * ay / G_MPS2;
            out.push([t, mirror * ay, mirror * delta, mirror * r, v, mirror * beta]);
            if v >= v_max && t > (v_max - 3.0) / 0.2 + 2.0 {
                break;
            }
            t += dt;
        }
        out
    }

    fn metrics(rows: &[Vec<f64>]) -> SteadyCircleMetrics {
        let col = |i: usize| rows.iter().map(|r| r[i]).collect::<Vec<f64>>();
        let c: Vec<Vec<f64>> = (0..6).map(col).collect();
        steady_circle_metrics(
            &SteadyCircleSignals {
                t_s: &c[0],
                lateral_accel_mps2: &c[1],
                steer_deg: &c[2],
                yaw_rate_degps: &c[3],
                speed_mps: &c[4],
                sideslip_deg: &c[5],
            },
            L_M,
        )
        .unwrap()
    }

    fn rows(r: Vec<[f64; 6]>) -> Vec<Vec<f64>> {
        r.into_iter().map(|a| a.to_vec()).collect()
    }

    #[test]
    fn known_gradient_knee_and_maximum() {
        let m = metrics(&rows(run(2.5, 0.1, -0.8, 8.0, 1.0)));
        assert!(
            (m.understeer_gradient_deg_per_g - 2.5).abs() < 1e-6,
            "{m:?}"
        );
        assert!((m.sideslip_gradient_deg_per_g + 0.8).abs() < 1e-6, "{m:?}");
        // c (a_y - 5)^2 = 0.1 deg at a_y = 6.0: the knee is the bin holding 6.0 (or the next).
        let knee = m.linear_limit_mps2.unwrap();
        assert!((6.0..=6.0 + KNEE_BIN_MPS2).contains(&knee), "{m:?}");
        assert!((m.max_lateral_accel_mps2 - 8.0).abs() < 1e-6, "{m:?}");
    }

    #[test]
    fn a_right_circle_gives_the_same_numbers() {
        let left = metrics(&rows(run(1.2, 0.05, 0.3, 7.0, 1.0)));
        let right = metrics(&rows(run(1.2, 0.05, 0.3, 7.0, -1.0)));
        assert!((left.understeer_gradient_deg_per_g - 1.2).abs() < 1e-6);
        assert!((right.understeer_gradient_deg_per_g - 1.2).abs() < 1e-6);
        assert!((right.sideslip_gradient_deg_per_g - 0.3).abs() < 1e-6);
        assert_eq!(left.linear_limit_mps2, right.linear_limit_mps2);
    }

    #[test]
    fn a_path_that_widens_with_speed_needs_the_ackermann_steer_removed() {
        // A constant steer-angle run (ISO 4138 clause 6.3) of a car whose path radius grows from
        // 20 m to 80 m as the speed rises: the Ackermann steer L/R falls by 5.6 deg meanwhile, so
        // the gradient is right only with it taken off sample by sample.
        let (k, dt) = (1.8, 0.01);
        let samples: Vec<Vec<f64>> = (0..6000)
            .map(|i| {
                let t = i as f64 * dt;
                let v = 3.0 + 0.25 * t;
                let radius = 20.0 + 60.0 * (t / 60.0);
                let ay = v * v / radius;
                let delta = (L_M / radius).to_degrees() + k * ay / G_MPS2;
                vec![t, ay, delta, (v / radius).to_degrees(), v, 0.0]
            })
            .collect();
        let m = metrics(&samples);
        assert!((m.understeer_gradient_deg_per_g - k).abs() < 1e-6, "{m:?}");
    }

    #[test]
    fn a_linear_car_has_no_knee_and_too_little_data_gives_none() {
        let m = metrics(&rows(run(-0.5, 0.0, 0.0, 7.0, 1.0)));
        assert!((m.understeer_gradient_deg_per_g + 0.5).abs() < 1e-6);
        assert_eq!(m.linear_limit_mps2, None);
        let short = [1.0, 2.0];
        let s = SteadyCircleSignals {
            t_s: &short,
            lateral_accel_mps2: &short,
            steer_deg: &short,
            yaw_rate_degps: &short,
            speed_mps: &short,
            sideslip_deg: &short,
        };
        assert!(steady_circle_metrics(&s, L_M).is_none());
    }
}
