//! The CSV time series of a run: one row per sample, the same columns for `run` and replay export.

use std::io::Write;

use crate::sim::Sample;
use crate::vehicle::CORNER_NAMES;

/// The CSV's column names for a driveline with these shafts and actuators.
fn header(shaft_names: &[String], actuator_names: &[String; 2]) -> Vec<String> {
    let mut h: Vec<String> = [
        "t_s",
        "x_m",
        "y_m",
        "heading_deg",
        "speed_kmh",
        "yaw_rate_degps",
        "lateral_accel_mps2",
        "sideslip_deg",
        "roll_deg",
        "target_speed_kmh",
        "steer_deg",
        "drive_torque_nm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for w in CORNER_NAMES {
        for q in [
            "omega_radps",
            "kappa",
            "alpha_deg",
            "fx_n",
            "fy_n",
            "fz_n",
            "camber_deg",
            "loaded_radius_m",
        ] {
            h.push(format!("{w}_{q}"));
        }
    }
    for a in actuator_names {
        for q in ["force_n", "torque_nm", "state", "slip_power_w"] {
            h.push(format!("{a}_{q}"));
        }
    }
    for s in shaft_names {
        h.push(format!("shaft_{s}_radps"));
    }
    h.push("yaw_rate_ref_degps".to_string());
    h.push("yaw_moment_demand_nm".to_string());
    // the road under each wheel, after the columns older readers know by position
    for w in CORNER_NAMES {
        h.push(format!("{w}_mu_scale"));
    }
    h
}

/// One sample as a CSV row, in [`header`]'s columns.
fn row(s: &Sample) -> Vec<String> {
    let f = |v: f64| format!("{v:.6}");
    let mut r = vec![
        format!("{:.4}", s.t_s),
        f(s.x_m),
        f(s.y_m),
        f(s.heading_deg),
        f(s.speed_kmh),
        f(s.yaw_rate_degps),
        f(s.lateral_accel_mps2),
        f(s.sideslip_deg),
        f(s.roll_deg),
        f(s.command.target_speed_kmh),
        f(s.command.steer_deg),
        f(s.drive_torque_nm),
    ];
    for w in &s.wheels {
        r.extend(
            [
                w.omega_radps,
                w.kappa,
                w.alpha_deg,
                w.fx_n,
                w.fy_n,
                w.fz_n,
                w.camber_deg,
                w.loaded_radius_m,
            ]
            .map(f),
        );
    }
    for a in &s.actuators {
        r.push(f(a.force_n));
        r.push(f(a.torque_nm));
        r.push(a.state.label().to_string());
        r.push(f(a.slip_power_w));
    }
    r.extend(s.shafts_radps.iter().map(|v| f(*v)));
    r.push(f(s.yaw_rate_ref_degps));
    r.push(f(s.yaw_moment_demand_nm));
    r.extend(s.wheels.iter().map(|w| f(w.mu_scale)));
    r
}

/// Writes the whole series.
pub fn write_csv(
    out: impl Write,
    shaft_names: &[String],
    actuator_names: &[String; 2],
    samples: &[Sample],
) -> ::csv::Result<()> {
    let mut w = ::csv::Writer::from_writer(out);
    w.write_record(header(shaft_names, actuator_names))?;
    for s in samples {
        w.write_record(row(s))?;
    }
    w.flush()?;
    Ok(())
}
