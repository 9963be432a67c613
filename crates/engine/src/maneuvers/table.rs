//! The text tables `tvdsim maneuvers` prints, one per maneuver.

use std::fmt::Write;

use super::plan::{Maneuver, Row};

fn cell(r: &Row, k: &str, decimals: usize) -> String {
    match r.metrics.get(k).copied().flatten() {
        Some(v) => format!("{v:.decimals$}"),
        None => "-".into(),
    }
}

/// One table per maneuver present in `rows`, in [`Maneuver::ALL`] order.
pub fn tables(rows: &[Row]) -> String {
    let mut out = String::new();
    for m in Maneuver::ALL {
        let mine: Vec<&Row> = rows.iter().filter(|r| r.maneuver == m.name()).collect();
        if mine.is_empty() {
            continue;
        }
        let cols: &[(&str, &str, usize)] = match m {
            Maneuver::SteadyCircle => &[
                ("understeer_gradient_deg_per_g", "K_us deg/g", 2),
                ("linear_range_limit_mps2", "linear to m/s2", 2),
                ("max_lateral_accel_mps2", "max ay m/s2", 2),
                ("sideslip_gradient_deg_per_g", "beta grad deg/g", 2),
                ("yaw_rate_rms_error_degps", "r RMS err deg/s", 2),
                ("actuator_energy_j", "energy J", 0),
            ],
            Maneuver::StepSteer => &[
                ("steering_wheel_angle_deg", "SWA deg", 1),
                ("steady_lateral_accel_mps2", "ay m/s2", 2),
                ("yaw_rate_response_time_s", "T_r s", 3),
                ("yaw_rate_peak_response_time_s", "T_peak s", 3),
                ("yaw_rate_overshoot_pct", "overshoot %", 1),
                ("steady_yaw_gain_degps_per_deg", "gain 1/s", 2),
                ("yaw_rate_rms_error_degps", "r RMS err deg/s", 2),
                ("actuator_energy_j", "energy J", 0),
            ],
            Maneuver::SineWithDwell => &[
                ("yaw_ratio_1_00s", "ratio 1.00 s", 3),
                ("yaw_ratio_1_75s", "ratio 1.75 s", 3),
                ("lateral_displacement_m", "disp m", 2),
                ("actuator_energy_j", "energy J", 0),
            ],
            Maneuver::DoubleLaneChange => &[
                ("max_entry_speed_kmh", "max entry km/h", 0),
                ("cones_down", "cones down", 0),
                ("actuator_energy_j", "energy J", 0),
            ],
        };
        let _ = writeln!(out, "\n{}", m.name());
        let mut head = format!("{:<8} {:<9} {:<9}", "driveline", "control", "surface");
        if m == Maneuver::SineWithDwell {
            head.push_str(&format!(" {:>7} {:<5}", "SWA deg", "dir"));
        }
        for (_, h, _) in cols {
            head.push_str(&format!(" {h:>15}"));
        }
        head.push_str("  pass");
        let _ = writeln!(out, "{head}");
        for r in &mine {
            let mut line = format!("{:<8} {:<9} {:<9}", r.driveline, r.control, r.surface);
            if m == Maneuver::SineWithDwell {
                line.push_str(&format!(
                    " {:>7} {:<5}",
                    r.amplitude_deg.map_or("-".into(), |a| format!("{a:.1}")),
                    r.direction.clone().unwrap_or_default()
                ));
            }
            for (k, _, d) in cols {
                line.push_str(&format!(" {:>15}", cell(r, k, *d)));
            }
            let pass = match r.pass {
                Some(true) => "yes",
                Some(false) => "NO",
                None => "-",
            };
            line.push_str(&format!("  {pass}"));
            if let Some(n) = &r.note {
                line.push_str(&format!("  ({n})"));
            }
            let _ = writeln!(out, "{line}");
        }
        if m == Maneuver::SineWithDwell {
            // The regulation's verdict per car: the lowest amplitude that fails.
            let mut cars: Vec<(&str, &str, &str)> = mine
                .iter()
                .map(|r| (r.driveline.as_str(), r.control.as_str(), r.surface.as_str()))
                .collect();
            cars.dedup();
            for (d, c, s) in cars {
                let runs: Vec<&&Row> = mine
                    .iter()
                    .filter(|r| r.driveline == d && r.control == c && r.surface == s)
                    .collect();
                let fail = runs
                    .iter()
                    .filter(|r| r.pass == Some(false))
                    .filter_map(|r| r.amplitude_deg.map(|a| (a, r.direction.clone())))
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let verdict = match fail {
                    Some((a, dir)) => format!("FAILS at {a:.1} deg ({})", dir.unwrap_or_default()),
                    None if runs.iter().all(|r| r.pass == Some(true)) => "passes".into(),
                    None => "no verdict".into(),
                };
                let _ = writeln!(out, "  {d} {c} {s}: {verdict}");
            }
        }
    }
    out
}
