//! One result row per point, and the results table they make: the point's index, hash and swept
//! values, then every deterministic field of its run summary, flattened to one column each.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::point::{ParameterValue, SweepPoint};
use crate::analysis::RunResult;

/// Summary fields left out of the table: they measure the machine, not the physics, so a sharded
/// and an unsharded sweep would differ in them (the sweep reports its real-time factor itself).
const MACHINE_FIELDS: [&str; 2] = ["wall_time_s", "real_time_factor"];

/// One point's row: the cells in column order (name, value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    /// The point's index in the expanded plan.
    pub index: usize,
    /// The point's scene hash.
    pub hash: String,
    /// The swept parameters' values, in plan order.
    pub values: Vec<(String, ParameterValue)>,
    /// The run's summary fields (or `error`), flattened, in the summary's order.
    pub cells: Vec<(String, Value)>,
    /// Simulated time of the run, launch included (s), for the sweep's real-time factor; not a
    /// column.
    #[serde(default)]
    pub simulated_s: f64,
    /// Wall-clock time of the run (s), for the sweep's real-time factor; not a column.
    #[serde(default)]
    pub wall_s: f64,
}

impl ResultRow {
    /// The row of a point whose run finished (or failed: then its only cell is `error`).
    pub fn new(point: &SweepPoint, run: &anyhow::Result<RunResult>) -> Self {
        let (cells, wall_s) = match run {
            Ok(r) => {
                let summary = serde_json::to_value(&r.summary).unwrap_or(Value::Null);
                let mut cells = Vec::new();
                flatten("", &summary, &mut cells);
                cells.retain(|(k, _)| !MACHINE_FIELDS.contains(&k.as_str()));
                (cells, r.summary.wall_time_s)
            }
            Err(e) => (
                vec![(
                    "error".to_string(),
                    Value::String(crate::files::error_chain(&**e)),
                )],
                0.0,
            ),
        };
        Self {
            index: point.index,
            hash: point.hash.clone(),
            values: point.values.clone(),
            cells,
            simulated_s: point.scene.maneuver.launch_s + point.scene.duration_s,
            wall_s,
        }
    }

    /// Whether the point's run failed.
    pub fn failed(&self) -> bool {
        self.cells.iter().any(|(k, _)| k == "error")
    }
}

/// Flattens a summary into (column, value) pairs: nested objects as `outer.inner`, the
/// `y_at` pairs as `y_at_<t>s_m`, other arrays as `name.0`, `name.1`, ...
fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    let name = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                if k == "y_at" && prefix.is_empty() {
                    for pair in x.as_array().into_iter().flatten() {
                        if let [t, y] = pair.as_array().map(Vec::as_slice).unwrap_or(&[]) {
                            out.push((format!("y_at_{t}s_m"), y.clone()));
                        }
                    }
                } else {
                    flatten(&name(k), x, out);
                }
            }
        }
        Value::Array(xs) => {
            for (i, x) in xs.iter().enumerate() {
                flatten(&format!("{prefix}.{i}"), x, out);
            }
        }
        _ => out.push((prefix.to_string(), v.clone())),
    }
}

/// One cell of the results table as the rows hold it; [`ResultCell::text`] is what
/// [`results_csv`] writes, and the Python package reads the same cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResultCell<'a> {
    /// The point's index.
    Index(usize),
    /// The point's scene hash.
    Hash(&'a str),
    /// A swept parameter's value.
    Parameter(&'a ParameterValue),
    /// A field of the run's summary (or its `error`), as JSON: a number, a text, a flag or null.
    Summary(&'a Value),
    /// Nothing: a column this row has no value for.
    Empty,
}

impl ResultCell<'_> {
    /// The cell as CSV text: numbers in their shortest round-trip form, text as it is, nothing for
    /// null or an empty cell.
    pub fn text(&self) -> String {
        match *self {
            ResultCell::Index(i) => i.to_string(),
            ResultCell::Hash(h) => h.to_string(),
            ResultCell::Parameter(v) => v.to_string(),
            ResultCell::Summary(Value::Null) | ResultCell::Empty => String::new(),
            ResultCell::Summary(Value::String(s)) => s.clone(),
            ResultCell::Summary(other) => other.to_string(),
        }
    }
}

/// The results table of some rows: the column names `index`, `hash`, the swept parameters (in
/// `parameters` order), then every other column in the order it first appears going through the
/// rows by index; and one row of cells per point, by index, a cell per column. The same rows give
/// the same table however they were split into shards or chunks.
pub fn results_table<'a>(
    parameters: &[String],
    rows: &'a [ResultRow],
) -> (Vec<String>, Vec<Vec<ResultCell<'a>>>) {
    let mut rows: Vec<&ResultRow> = rows.iter().collect();
    rows.sort_by_key(|r| r.index);
    let mut columns: Vec<String> = Vec::new();
    for r in &rows {
        for (k, _) in &r.cells {
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    let mut header = vec!["index".to_string(), "hash".to_string()];
    header.extend(parameters.iter().cloned());
    header.extend(columns.iter().cloned());
    let table = rows
        .into_iter()
        .map(|r| {
            let mut record = vec![ResultCell::Index(r.index), ResultCell::Hash(&r.hash)];
            for p in parameters {
                let v = r.values.iter().find(|(k, _)| k == p);
                record.push(v.map_or(ResultCell::Empty, |(_, v)| ResultCell::Parameter(v)));
            }
            for c in &columns {
                let v = r.cells.iter().find(|(k, _)| k == c);
                record.push(v.map_or(ResultCell::Empty, |(_, v)| ResultCell::Summary(v)));
            }
            record
        })
        .collect();
    (header, table)
}

/// The results table of some rows ([`results_table`]) as CSV text.
pub fn results_csv(parameters: &[String], rows: &[ResultRow]) -> anyhow::Result<String> {
    let (header, table) = results_table(parameters, rows);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    for record in table {
        w.write_record(record.iter().map(ResultCell::text))?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_flattens_to_one_column_per_number() {
        let v = serde_json::json!({
            "outcome": "circle",
            "y_at": [[5.0, -2.5]],
            "final_position_m": [1.0, 2.0],
            "energy": {"slip_kj": [0.0, 8.5], "residual": 1e-14},
            "wall_time_s": 0.1,
        });
        let mut cells = Vec::new();
        flatten("", &v, &mut cells);
        let names: Vec<&str> = cells.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            names,
            [
                "energy.residual",
                "energy.slip_kj.0",
                "energy.slip_kj.1",
                "final_position_m.0",
                "final_position_m.1",
                "outcome",
                "wall_time_s",
                "y_at_5.0s_m",
            ]
        );
    }

    fn row(index: usize, cells: &[(&str, Value)]) -> ResultRow {
        ResultRow {
            index,
            hash: format!("{index:016x}"),
            values: vec![("p".into(), ParameterValue::Number(index as f64 * 0.1))],
            cells: cells
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect(),
            simulated_s: 1.0,
            wall_s: 0.01,
        }
    }

    #[test]
    fn the_table_is_the_same_whatever_order_the_rows_came_in() {
        let rows = vec![
            row(0, &[("a", 1.5.into()), ("b", "x".into())]),
            row(1, &[("error", "no".into())]),
            row(2, &[("a", 0.1.into()), ("b", Value::Null)]),
        ];
        let csv = results_csv(&["p".into()], &rows).unwrap();
        assert_eq!(
            csv,
            "index,hash,p,a,b,error\n\
             0,0000000000000000,0,1.5,x,\n\
             1,0000000000000001,0.1,,,no\n\
             2,0000000000000002,0.2,0.1,,\n"
        );
        let shuffled = vec![rows[2].clone(), rows[0].clone(), rows[1].clone()];
        assert_eq!(results_csv(&["p".into()], &shuffled).unwrap(), csv);
    }
}
