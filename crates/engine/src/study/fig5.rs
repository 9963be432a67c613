//! The paper's first check (its Figure 5 and Table 2): the Rav-TVD's equation (7) under constant
//! torques, each brake applied in turn from 1 s to 2 s.

use std::path::Path;

use crate::driveline::LinearLoad;
use crate::driveline::{Driveline, DrivelineSpec, PAPER_WHEEL_INERTIA_KGM2};
use crate::export::plot::{Panel, Series, save_panels};
use crate::files::{Existing, write_atomic};

/// Table 2 loads.
pub const T_IN_NM: f64 = 20.0;
pub const T_WHEEL_NM: f64 = -10.0;
pub const T_BRAKE_NM: f64 = -5.0;
pub const BRAKE_ON_S: f64 = 1.0;
pub const BRAKE_OFF_S: f64 = 2.0;
pub const DURATION_S: f64 = 3.0;
pub const DT_S: f64 = 1e-3;

/// The five shafts in the paper's order.
pub const SHAFTS: [&str; 5] = ["in", "w1", "w2", "b1", "b2"];

/// One brake case: time series and the accelerations while the brake acts.
pub struct Fig5Case {
    /// The brake applied: B1 or B2.
    pub brake: &'static str,
    /// Sample times (s), every step.
    pub times_s: Vec<f64>,
    /// speeds[k][i]: shaft SHAFTS[i] at times_s[k], rad/s.
    pub speeds_radps: Vec<[f64; 5]>,
    /// Accelerations (rad/s^2) while the brake acts, in SHAFTS order.
    pub accel_radps2: [f64; 5],
    /// Largest |external power - (kinetic energy rate + dissipation)| over the run (W).
    pub max_power_residual_w: f64,
}

fn torques(d: &Driveline, brake_shaft: usize, brake_on: bool) -> Vec<f64> {
    let mut t = vec![0.0; d.network.shaft_count()];
    t[d.input.0] = T_IN_NM;
    t[d.wheels[0].0] = T_WHEEL_NM;
    t[d.wheels[1].0] = T_WHEEL_NM;
    if brake_on {
        t[brake_shaft] = T_BRAKE_NM;
    }
    t
}

/// Runs one case: `brake` is 0 (B1, the small sun) or 1 (B2, the carrier).
pub fn run_case(brake: usize) -> Fig5Case {
    let mut d = DrivelineSpec::default()
        .build(PAPER_WHEEL_INERTIA_KGM2)
        .expect("the paper's Table 2 parameters are valid");
    let idx: Vec<usize> = SHAFTS
        .iter()
        .map(|n| d.network.shaft_by_name(n).expect("Rav-TVD shaft").0)
        .collect();
    let brake_shaft = idx[3 + brake];
    let (accel_all, _) = d
        .network
        .solve_accelerations(&torques(&d, brake_shaft, true));
    let accel_radps2 = std::array::from_fn(|i| accel_all[idx[i]]);

    let steps = (DURATION_S / DT_S).round() as usize;
    let mut times_s = Vec::with_capacity(steps + 1);
    let mut speeds = Vec::with_capacity(steps + 1);
    let sample = |d: &Driveline| -> [f64; 5] { std::array::from_fn(|i| d.speeds_radps[idx[i]]) };
    times_s.push(0.0);
    speeds.push(sample(&d));
    let mut max_residual: f64 = 0.0;
    for k in 0..steps {
        let t_mid = (k as f64 + 0.5) * DT_S;
        let on = (BRAKE_ON_S..BRAKE_OFF_S).contains(&t_mid);
        let loads: Vec<LinearLoad> = torques(&d, brake_shaft, on)
            .into_iter()
            .map(LinearLoad::constant)
            .collect();
        let report = d.step(&loads, DT_S);
        max_residual = max_residual.max(report.power_residual_w().abs());
        times_s.push((k + 1) as f64 * DT_S);
        speeds.push(sample(&d));
    }
    Fig5Case {
        brake: if brake == 0 { "B1" } else { "B2" },
        times_s,
        speeds_radps: speeds,
        accel_radps2,
        max_power_residual_w: max_residual,
    }
}

/// Runs both cases: B1, then B2.
pub fn run() -> [Fig5Case; 2] {
    [run_case(0), run_case(1)]
}

pub fn to_json(cases: &[Fig5Case; 2]) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    for c in cases {
        let accel: serde_json::Map<String, serde_json::Value> = SHAFTS
            .iter()
            .zip(c.accel_radps2)
            .map(|(n, a)| (n.to_string(), serde_json::json!(a)))
            .collect();
        obj.insert(c.brake.to_string(), serde_json::Value::Object(accel));
    }
    serde_json::Value::Object(obj)
}

pub fn format_report(cases: &[Fig5Case; 2]) -> String {
    let mut s = String::from(
        "Figure 5 check (paper Table 2): T_in = 20 N m, T_w1 = T_w2 = -10 N m, -5 N m on one brake \
         member from 1 s to 2 s\naccelerations while the brake acts (rad/s^2):\n",
    );
    s.push_str(&format!("{:<6}", "brake"));
    for n in SHAFTS {
        s.push_str(&format!("{n:>11}"));
    }
    s.push('\n');
    for c in cases {
        s.push_str(&format!("{:<6}", c.brake));
        for a in c.accel_radps2 {
            s.push_str(&format!("{a:>11.4}"));
        }
        s.push('\n');
    }
    for c in cases {
        let last = c.speeds_radps.last().expect("samples");
        s.push_str(&format!(
            "{}: at t = {:.1} s, w1 - w2 = {:+.3} rad/s (W1 {} W2); max power residual {:.2e} W\n",
            c.brake,
            DURATION_S,
            last[1] - last[2],
            if last[1] > last[2] {
                "faster than"
            } else {
                "slower than"
            },
            c.max_power_residual_w
        ));
    }
    s
}

/// Writes `fig5.csv` (time, case, five speeds) and `fig5.png` (one panel per brake).
pub fn write_outputs(cases: &[Fig5Case; 2], dir: &Path) -> anyhow::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let csv_path = dir.join("fig5.csv");
    write_atomic(&csv_path, Existing::Replace, |out| {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(
            ["brake", "time_s"]
                .into_iter()
                .map(String::from)
                .chain(SHAFTS.iter().map(|n| format!("w_{n}_radps"))),
        )?;
        for c in cases {
            for (t, sp) in c.times_s.iter().zip(&c.speeds_radps) {
                let mut rec = vec![c.brake.to_string(), format!("{t:.4}")];
                rec.extend(sp.iter().map(|v| format!("{v:.6}")));
                w.write_record(rec)?;
            }
        }
        w.flush()
    })?;
    let panels: Vec<Panel> = cases
        .iter()
        .map(|c| {
            let series = SHAFTS
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    Series::new(
                        format!("w_{n}"),
                        c.times_s
                            .iter()
                            .zip(&c.speeds_radps)
                            .step_by(10)
                            .map(|(t, s)| (*t, s[i]))
                            .collect(),
                    )
                })
                .collect();
            Panel::new(
                &format!("{} applied ({} N m, 1-2 s)", c.brake, T_BRAKE_NM),
                "time (s)",
                "speed (rad/s)",
                series,
            )
        })
        .collect();
    let png_path = dir.join("fig5.png");
    save_panels(&png_path, &panels, 2, (1400, 560))?;
    Ok(vec![csv_path, png_path])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig5_brakes_turn_w1_opposite_ways_and_accelerations_are_constant() {
        let [b1, b2] = run();
        // B1 (small sun) speeds W1 up relative to W2, B2 (carrier) the mirror image (digest sec. 4).
        let end1 = b1.speeds_radps.last().unwrap();
        let end2 = b2.speeds_radps.last().unwrap();
        assert!(
            end1[1] - end1[2] > 0.1,
            "B1: w1 - w2 = {}",
            end1[1] - end1[2]
        );
        assert!(
            end2[1] - end2[2] < -0.1,
            "B2: w1 - w2 = {}",
            end2[1] - end2[2]
        );
        // Before the brake acts, the Table 2 torques balance (20 = 10 + 10): nothing moves.
        let before = b1.speeds_radps[900];
        assert!(before.iter().all(|v| v.abs() < 1e-12), "{before:?}");
        // While it acts, the speeds change at exactly the KKT accelerations.
        let (k0, k1) = (1200, 1800);
        for i in 0..5 {
            let rate = (b1.speeds_radps[k1][i] - b1.speeds_radps[k0][i]) / 0.6;
            assert!((rate - b1.accel_radps2[i]).abs() < 1e-9 * (1.0 + rate.abs()));
        }
        // The differential holds: 2 a_in = a_w1 + a_w2.
        for c in [&b1, &b2] {
            let a = c.accel_radps2;
            assert!((2.0 * a[0] - a[1] - a[2]).abs() < 1e-9);
            assert!(c.max_power_residual_w < 1e-9, "{}", c.max_power_residual_w);
        }
    }
}
