//! Helpers on sampled signals shared by the maneuver metrics: linear interpolation, the first
//! crossing of a level, least-squares lines, RMS and the trapezoidal integral. Times are seconds,
//! strictly increasing; every slice pair must have the same length (a shorter one truncates).

/// The value of `y(t)` at `t_query` by linear interpolation between samples; `None` outside
/// `[t[0], t[last]]` or for fewer than one sample.
pub fn value_at(t: &[f64], y: &[f64], t_query: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    if n == 0 || !t_query.is_finite() || t_query < t[0] || t_query > t[n - 1] {
        return None;
    }
    let k = t[..n].partition_point(|&ti| ti <= t_query);
    if k >= n {
        return Some(y[n - 1]);
    }
    let (t0, t1) = (t[k - 1], t[k]);
    let f = if t1 > t0 {
        (t_query - t0) / (t1 - t0)
    } else {
        0.0
    };
    Some(y[k - 1] + f * (y[k] - y[k - 1]))
}

/// The first time from sample `from` on at which `y` reaches `level` coming from the side the
/// sample `from` is on, interpolated linearly between the two samples that bracket it.
pub fn first_crossing(t: &[f64], y: &[f64], level: f64, from: usize) -> Option<f64> {
    let n = t.len().min(y.len());
    if from >= n {
        return None;
    }
    let below = y[from] < level;
    if y[from] == level {
        return Some(t[from]);
    }
    for k in from + 1..n {
        let reached = if below { y[k] >= level } else { y[k] <= level };
        if reached {
            let (y0, y1) = (y[k - 1], y[k]);
            let f = if y1 != y0 {
                (level - y0) / (y1 - y0)
            } else {
                1.0
            };
            return Some(t[k - 1] + f * (t[k] - t[k - 1]));
        }
    }
    None
}

/// A least-squares straight line `y = intercept + slope x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// dy/dx.
    pub slope: f64,
    /// y at x = 0.
    pub intercept: f64,
}

impl Line {
    /// The line's value at `x`.
    pub fn at(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// Ordinary least squares through the finite `(x, y)` points; `None` for fewer than two distinct x.
pub fn fit_line(points: impl IntoIterator<Item = (f64, f64)>) -> Option<Line> {
    let pts: Vec<(f64, f64)> = points
        .into_iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= f64::EPSILON * n * (1.0 + mx * mx) {
        return None;
    }
    let slope = sxy / sxx;
    Some(Line {
        slope,
        intercept: my - slope * mx,
    })
}

/// Root mean square of `a - b` over the samples with `t >= from_s` (NaN pairs skipped); `None`
/// when no sample is left.
pub fn rms_difference(t: &[f64], a: &[f64], b: &[f64], from_s: f64) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for ((&ti, &ai), &bi) in t.iter().zip(a).zip(b) {
        let d = ai - bi;
        if ti >= from_s && d.is_finite() {
            sum += d * d;
            n += 1;
        }
    }
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// Trapezoidal integral of `y dt` over the samples with `t >= from_s`.
pub fn integral(t: &[f64], y: &[f64], from_s: f64) -> f64 {
    let n = t.len().min(y.len());
    let mut sum = 0.0;
    for k in 1..n {
        if t[k - 1] >= from_s && y[k].is_finite() && y[k - 1].is_finite() {
            sum += 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]);
        }
    }
    sum
}

/// Centred moving average over `window_s` (a sample's own value where the window holds only it).
pub fn moving_average(t: &[f64], y: &[f64], window_s: f64) -> Vec<f64> {
    let n = t.len().min(y.len());
    let half = 0.5 * window_s.max(0.0);
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        while hi < n && t[hi] <= t[k] + half {
            sum += y[hi];
            hi += 1;
        }
        while t[lo] < t[k] - half {
            sum -= y[lo];
            lo += 1;
        }
        out.push(sum / (hi - lo) as f64);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_crosses() {
        let t = [0.0, 1.0, 2.0];
        let y = [0.0, 10.0, 0.0];
        assert_eq!(value_at(&t, &y, 0.25), Some(2.5));
        assert_eq!(value_at(&t, &y, 2.0), Some(0.0));
        assert_eq!(value_at(&t, &y, 2.5), None);
        assert_eq!(first_crossing(&t, &y, 5.0, 0), Some(0.5));
        assert_eq!(first_crossing(&t, &y, 5.0, 1), Some(1.5));
        assert_eq!(first_crossing(&t, &y, 11.0, 0), None);
    }

    #[test]
    fn line_rms_integral_average() {
        let l = fit_line((0..10).map(|k| (k as f64, 3.0 + 2.0 * k as f64))).unwrap();
        assert!((l.slope - 2.0).abs() < 1e-12 && (l.intercept - 3.0).abs() < 1e-12);
        assert!(fit_line([(1.0, 1.0), (1.0, 2.0)]).is_none());
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let ones = vec![1.0; t.len()];
        let zeros = vec![0.0; t.len()];
        assert!((rms_difference(&t, &ones, &zeros, 0.0).unwrap() - 1.0).abs() < 1e-12);
        assert!((integral(&t, &ones, 0.5) - 0.5).abs() < 1e-9);
        let avg = moving_average(&t, &t, 0.1);
        assert!((avg[50] - t[50]).abs() < 1e-9);
    }
}
