//! The CSV time series of a run: one row per sample, the same columns for `run` and replay export.
//!
//! The columns and each row's values are defined once, here: [`header`] names them and [`cells`]
//! gives a sample's values as typed [`Cell`]s (a number with the decimals the CSV writes it with,
//! or a label), which [`write_csv`] formats. Whatever else reads a run's telemetry column by
//! column (the Python package's `RunResult.telemetry`) takes the same names and the same cells,
//! so its columns are the CSV's, in the same order, with the same values.

use std::io::Write;

use crate::sim::Sample;
use crate::vehicle::CORNER_NAMES;

/// One value of a telemetry row, as the CSV holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A number, in the unit its column's name says, written with `decimals` digits after the
    /// point.
    Number {
        /// The value itself (not rounded).
        value: f64,
        /// Digits after the point in the CSV.
        decimals: usize,
    },
    /// A state's label (an actuator's `open`, `slip+`, `stuck`, `slip-`).
    Label(&'static str),
}

impl Cell {
    /// The text the CSV writes for this cell.
    pub fn text(&self) -> String {
        match *self {
            Cell::Number { value, decimals } => format!("{value:.decimals$}"),
            Cell::Label(s) => s.to_string(),
        }
    }
}

/// Decimals of the time column.
const TIME_DECIMALS: usize = 4;
/// Decimals of every other number.
const DECIMALS: usize = 6;

/// The CSV's column names for a driveline with these shafts and actuators.
pub fn header(shaft_names: &[String], actuator_names: &[String; 2]) -> Vec<String> {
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

/// One sample's row, in [`header`]'s columns, into `out` (cleared first, so one buffer serves
/// every row).
pub fn cells(s: &Sample, out: &mut Vec<Cell>) {
    let f = |value: f64| Cell::Number {
        value,
        decimals: DECIMALS,
    };
    out.clear();
    out.push(Cell::Number {
        value: s.t_s,
        decimals: TIME_DECIMALS,
    });
    out.extend(
        [
            s.x_m,
            s.y_m,
            s.heading_deg,
            s.speed_kmh,
            s.yaw_rate_degps,
            s.lateral_accel_mps2,
            s.sideslip_deg,
            s.roll_deg,
            s.command.target_speed_kmh,
            s.command.steer_deg,
            s.drive_torque_nm,
        ]
        .map(f),
    );
    for w in &s.wheels {
        out.extend(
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
        out.push(f(a.force_n));
        out.push(f(a.torque_nm));
        out.push(Cell::Label(a.state.label()));
        out.push(f(a.slip_power_w));
    }
    out.extend(s.shafts_radps.iter().map(|v| f(*v)));
    out.push(f(s.yaw_rate_ref_degps));
    out.push(f(s.yaw_moment_demand_nm));
    out.extend(s.wheels.iter().map(|w| f(w.mu_scale)));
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
    let mut row = Vec::new();
    for s in samples {
        cells(s, &mut row);
        w.write_record(row.iter().map(Cell::text))?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_has_a_cell_per_column_and_the_time_has_four_decimals() {
        let shafts = vec!["a".to_string(), "b".to_string(), "c".to_string()];
        let names = ["B1".to_string(), "B2".to_string()];
        let sample = Sample {
            t_s: 1.23456789,
            shafts_radps: vec![1.0, 2.0, 3.0],
            ..Sample::default()
        };
        let mut row = Vec::new();
        cells(&sample, &mut row);
        let h = header(&shafts, &names);
        assert_eq!(row.len(), h.len());
        assert_eq!(row[0].text(), "1.2346");
        let state = h.iter().position(|c| c == "B1_state").unwrap();
        assert_eq!(row[state], Cell::Label("open"));
        let shaft_b = h.iter().position(|c| c == "shaft_b_radps").unwrap();
        assert_eq!(row[shaft_b].text(), "2.000000");
    }
}
