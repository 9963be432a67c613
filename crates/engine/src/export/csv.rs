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
        let mut out = String::new();
        self.push_text(&mut out);
        out
    }

    /// Appends [`Cell::text`] to `out`: a number exactly as `format!("{value:.decimals$}")`
    /// writes it, byte for byte ([`push_fixed`]).
    pub fn push_text(&self, out: &mut String) {
        match *self {
            Cell::Number { value, decimals } => push_fixed(out, value, decimals),
            Cell::Label(s) => out.push_str(s),
        }
    }
}

/// Powers of ten, each exact in an `f64`.
const POW10: [f64; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];

/// Appends `x` with `decimals` digits after the point, exactly as `format!("{x:.decimals$}")`
/// writes it (Rust's exact decimal expansion, rounded half to even, the sign of a negative zero
/// kept), without its exact-decimal machinery when plain arithmetic settles the rounding: a
/// run's CSV has tens of thousands of cells, and Rust's exact formatting (Grisu with a Dragon4
/// fallback) was a quarter of a whole `tvdsim run`'s instructions.
pub fn push_fixed(out: &mut String, x: f64, decimals: usize) {
    let Some(mut n) = scaled(x, decimals) else {
        use std::fmt::Write;
        let _ = write!(out, "{x:.decimals$}");
        return;
    };
    if x.is_sign_negative() {
        out.push('-');
    }
    // The digits of n, at least decimals + 1 of them, the point before the last `decimals`.
    let mut digits = [b'0'; 24];
    let mut start = digits.len();
    while n > 0 {
        start -= 1;
        digits[start] = b'0' + (n % 10) as u8;
        n /= 10;
    }
    start = start.min(digits.len() - decimals - 1);
    let text = std::str::from_utf8(&digits[start..]).expect("ASCII digits");
    let (whole, fraction) = text.split_at(text.len() - decimals);
    out.push_str(whole);
    if decimals > 0 {
        out.push('.');
        out.push_str(fraction);
    }
}

/// `|x| * 10^decimals` rounded to the nearest integer, when `f64` arithmetic decides it for
/// certain; `None` otherwise (a fraction too near one half, which the exact expansion must
/// settle, a tie among them; a value too large or not finite; too many decimals).
fn scaled(x: f64, decimals: usize) -> Option<u64> {
    let scale = *POW10.get(decimals)?;
    let p = x.abs() * scale;
    // Below 2^52, so that the whole part and the fraction are exact.
    if p.is_nan() || p >= 4.0e15 {
        return None;
    }
    let whole = p.floor();
    // Exact: the fraction's bits are p's own.
    let fraction = p - whole;
    // The product is within half an ulp of the exact one, and an ulp is at most p * EPSILON:
    // farther than that from one half, the exact product rounds the same way.
    if (fraction - 0.5).abs() <= p * f64::EPSILON {
        return None;
    }
    Some(whole as u64 + u64::from(fraction > 0.5))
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
    // One field's text at a time, in one buffer: a record's fields, then its end (the same bytes
    // as `write_record` of the texts).
    let mut field = String::new();
    for s in samples {
        cells(s, &mut row);
        for c in &row {
            field.clear();
            c.push_text(&mut field);
            w.write_field(&field)?;
        }
        w.write_record(None::<&[u8]>)?;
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

    /// `push_fixed` against `format!` itself.
    fn check(x: f64, decimals: usize) {
        let mut s = String::new();
        push_fixed(&mut s, x, decimals);
        assert_eq!(
            s,
            format!("{x:.decimals$}"),
            "{x:e} ({:#x}) to {decimals}",
            x.to_bits()
        );
    }

    #[test]
    fn fixed_decimals_are_formats_own_text_byte_for_byte() {
        // Ties (1/128 = 0.0078125 is one at 6 decimals: half to even), zeros of both signs, tiny
        // negatives that print as -0, the ends of the fast path, and what it leaves to format!.
        let special = [
            0.0,
            -0.0,
            -1e-9,
            0.0078125,
            -0.0078125,
            0.5,
            1.5,
            2.5,
            0.00005,
            0.99999949999,
            0.9999995,
            0.00000049999999999,
            3.9999e9,
            4.0e9,
            4.0e15,
            1e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for d in 0..=12 {
            for &x in &special {
                check(x, d);
                check(-x, d);
            }
            for k in 0..4096u32 {
                // Every multiple of 2^-12 up to 1: many ties at every count of decimals.
                check(f64::from(k) / 4096.0, d);
            }
        }
        // Values of the telemetry's kind and random bit patterns, from a fixed SplitMix64.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        for _ in 0..200_000 {
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let e = (next() % 24) as i32 - 12;
            let x = (u - 0.5) * 10f64.powi(e);
            check(x, 4);
            check(x, 6);
            let bits = f64::from_bits(next());
            check(bits, 4);
            check(bits, 6);
        }
    }
}
