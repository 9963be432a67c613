//! `sweep`: a plan (a file, or plan text the Python package wrote from a dictionary) expanded and
//! run on all cores, and its results table as the sweep's `results.csv` has it.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyList};
use tvdsim_engine::sweep::{
    ResultCell, ResultRow, SweepPlan, load_plan, parse_plan, results_csv, results_table, run_points,
};

use crate::errors::{run_error, scene_error};
use crate::interrupt::{Threads, interruptible};
use crate::scene::json_scalar;

/// Expands and runs the plan file `path` on all cores, with the GIL released; Ctrl-C stops it.
#[pyfunction]
pub fn sweep_file(py: Python<'_>, path: PathBuf) -> PyResult<PySweepOutput> {
    let plan = load_plan(&path).map_err(|e| scene_error(py, &e))?;
    run_plan(py, plan)
}

/// Expands and runs plan text; `path` names it in errors, and its folder is where a relative base
/// scene or tire file is found.
#[pyfunction]
pub fn sweep_text(py: Python<'_>, text: &str, path: PathBuf) -> PyResult<PySweepOutput> {
    let plan = parse_plan(text, Path::new(&path)).map_err(|e| scene_error(py, &e))?;
    run_plan(py, plan)
}

fn run_plan(py: Python<'_>, plan: SweepPlan) -> PyResult<PySweepOutput> {
    let points = plan.points().map_err(|e| scene_error(py, &e))?;
    let parameters = plan.parameter_paths();
    let rows = interruptible(py, Threads::AllCores, move || run_points(&points))?
        .map_err(|e| run_error(&e))?;
    Ok(PySweepOutput { parameters, rows })
}

/// A finished sweep's rows (wrapped by `tvdsim.SweepResult`).
#[pyclass(module = "tvdsim._native", name = "SweepOutput", frozen)]
pub struct PySweepOutput {
    parameters: Vec<String>,
    rows: Vec<ResultRow>,
}

#[pymethods]
impl PySweepOutput {
    /// The results table column by column, in `results.csv`'s order: a list of `(name, kind,
    /// data)`, where kind `"i"` (the index) and `"f"` (a column of numbers and empty cells, which
    /// are NaN) give native-endian int64 or float64 bytes, and kind `"o"` a list of Python values
    /// (str, float, int, bool or None for an empty cell).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Vec<(String, &'static str, Py<PyAny>)>> {
        let (names, table) = results_table(&self.parameters, &self.rows);
        let mut out = Vec::with_capacity(names.len());
        for (k, name) in names.into_iter().enumerate() {
            let column: Vec<ResultCell<'_>> = table.iter().map(|r| r[k]).collect();
            out.push(column_data(py, name, &column)?);
        }
        Ok(out)
    }

    /// The results table as CSV text: the bytes `tvdsim sweep` writes to `results.csv`.
    fn csv(&self) -> PyResult<String> {
        results_csv(&self.parameters, &self.rows).map_err(|e| run_error(&e))
    }

    /// The swept parameters' paths, in plan order.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.parameters.clone()
    }

    /// The indices of the points whose run failed (their `error` cell says why).
    #[getter]
    fn failed(&self) -> Vec<usize> {
        self.rows
            .iter()
            .filter(|r| r.failed())
            .map(|r| r.index)
            .collect()
    }
}

/// Whether a cell is written as an empty CSV cell: no value, null, or the empty text a block
/// shows in a column its base has no field for.
fn is_empty(c: &ResultCell<'_>) -> bool {
    match c {
        ResultCell::Empty | ResultCell::Summary(serde_json::Value::Null) => true,
        ResultCell::Parameter(tvdsim_engine::sweep::ParameterValue::Text(t)) => t.is_empty(),
        _ => false,
    }
}

/// A number of a cell, `None` for a cell that is not one (empty cells are NaN in a number column).
fn number(c: &ResultCell<'_>) -> Option<f64> {
    match c {
        ResultCell::Index(i) => Some(*i as f64),
        ResultCell::Parameter(tvdsim_engine::sweep::ParameterValue::Number(x)) => Some(*x),
        ResultCell::Summary(serde_json::Value::Number(n)) => n.as_f64(),
        c if is_empty(c) => Some(f64::NAN),
        _ => None,
    }
}

fn column_data(
    py: Python<'_>,
    name: String,
    column: &[ResultCell<'_>],
) -> PyResult<(String, &'static str, Py<PyAny>)> {
    if column.iter().all(|c| matches!(c, ResultCell::Index(_))) {
        let bytes = PyByteArray::new_with(py, column.len() * 8, |buf| {
            for (k, c) in column.iter().enumerate() {
                if let ResultCell::Index(i) = c {
                    buf[8 * k..8 * k + 8].copy_from_slice(&(*i as i64).to_ne_bytes());
                }
            }
            Ok(())
        })?;
        return Ok((name, "i", bytes.into_any().unbind()));
    }
    let numbers: Option<Vec<f64>> = column.iter().map(number).collect();
    if let Some(xs) = numbers.filter(|xs| xs.iter().any(|x| !x.is_nan())) {
        let bytes = PyByteArray::new_with(py, xs.len() * 8, |buf| {
            for (k, x) in xs.iter().enumerate() {
                buf[8 * k..8 * k + 8].copy_from_slice(&x.to_ne_bytes());
            }
            Ok(())
        })?;
        return Ok((name, "f", bytes.into_any().unbind()));
    }
    let mut values = Vec::with_capacity(column.len());
    for c in column {
        values.push(match c {
            c if is_empty(c) => py.None(),
            ResultCell::Index(i) => i.into_pyobject(py)?.into_any().unbind(),
            ResultCell::Hash(h) => h.into_pyobject(py)?.into_any().unbind(),
            ResultCell::Parameter(tvdsim_engine::sweep::ParameterValue::Number(x)) => {
                x.into_pyobject(py)?.into_any().unbind()
            }
            ResultCell::Parameter(tvdsim_engine::sweep::ParameterValue::Text(t)) => {
                t.into_pyobject(py)?.into_any().unbind()
            }
            ResultCell::Summary(v) => json_scalar(py, v)?,
            ResultCell::Empty => py.None(),
        });
    }
    Ok((name, "o", PyList::new(py, values)?.into_any().unbind()))
}
