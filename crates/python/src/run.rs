//! `run(scene)`: one scene headless, as `tvdsim run` runs it, and its output: the summary as
//! `tvdsim run --json` prints it, the telemetry column by column as the CSV has it, the CSV
//! itself.

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyList};
use tvdsim_engine::analysis::{RunResult, run_scene};
use tvdsim_engine::export::csv::{Cell, cells, header, write_csv};

use crate::errors::run_error;
use crate::interrupt::{Threads, interruptible};
use crate::scene::PyScene;

/// Runs the scene to its end (a controlled scene with no target understeer gradient has the
/// passive car's measured first, as `tvdsim run` does), with the GIL released; Ctrl-C stops it.
#[pyfunction]
pub fn run(py: Python<'_>, scene: &PyScene) -> PyResult<PyRunOutput> {
    let scene = scene.scene.clone();
    let result = interruptible(py, Threads::One, move || run_scene(&scene, |_| {}))?;
    result
        .map(|result| PyRunOutput { result })
        .map_err(|e| run_error(&e))
}

/// `RunOutput.telemetry_columns()`: the column names, the row count, the number columns' bytes
/// and the label columns by index.
type TelemetryColumns<'py> = (
    Vec<String>,
    usize,
    Bound<'py, PyByteArray>,
    Vec<(usize, Bound<'py, PyList>)>,
);

/// What a finished run produced (wrapped by `tvdsim.RunResult`).
#[pyclass(module = "tvdsim._native", name = "RunOutput", frozen)]
pub struct PyRunOutput {
    result: RunResult,
}

#[pymethods]
impl PyRunOutput {
    /// The summary as `tvdsim run --json` prints it: the same JSON text.
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.result.summary)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The telemetry in the CSV's columns: `(names, rows, numbers, labels)`, where `numbers` holds
    /// the number columns one after the other (native-endian f64, `rows` each, in `names`' order
    /// leaving out the label columns) and `labels` maps a label column's index in `names` to its
    /// labels, one per row.
    fn telemetry_columns<'py>(&self, py: Python<'py>) -> PyResult<TelemetryColumns<'py>> {
        let r = &self.result;
        let names = header(&r.shaft_names, &r.actuator_names);
        let rows = r.history.len();
        let mut numbers: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); names.len()];
        let mut labels: Vec<Vec<&'static str>> = vec![Vec::new(); names.len()];
        let mut row = Vec::with_capacity(names.len());
        for s in &r.history {
            cells(s, &mut row);
            for (k, c) in row.iter().enumerate() {
                match *c {
                    Cell::Number { value, .. } => numbers[k].push(value),
                    Cell::Label(l) => labels[k].push(l),
                }
            }
        }
        // Which columns hold labels, from a sample of this driveline's shape (so a run with no
        // rows still has its columns' kinds).
        let shape = tvdsim_engine::sim::Sample {
            shafts_radps: vec![0.0; r.shaft_names.len()],
            ..Default::default()
        };
        cells(&shape, &mut row);
        let is_label: Vec<bool> = row.iter().map(|c| matches!(c, Cell::Label(_))).collect();
        let number_columns = is_label.iter().filter(|&&l| !l).count();
        let bytes = PyByteArray::new_with(py, number_columns * rows * 8, |buf| {
            let mut at = 0;
            for (k, column) in numbers.iter().enumerate() {
                if is_label[k] {
                    continue;
                }
                for x in column {
                    buf[at..at + 8].copy_from_slice(&x.to_ne_bytes());
                    at += 8;
                }
            }
            Ok(())
        })?;
        let mut label_lists = Vec::new();
        for (k, l) in labels.iter().enumerate() {
            if is_label[k] {
                label_lists.push((k, PyList::new(py, l)?));
            }
        }
        Ok((names, rows, bytes, label_lists))
    }

    /// The telemetry as the CSV text `tvdsim run` writes (the same bytes).
    fn csv(&self) -> PyResult<String> {
        let r = &self.result;
        let mut out = Vec::new();
        write_csv(&mut out, &r.shaft_names, &r.actuator_names, &r.history)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        String::from_utf8(out).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// The scene that ran (with a controller's measured target filled in).
    #[getter]
    fn scene(&self) -> PyScene {
        PyScene {
            scene: self.result.scene.clone(),
        }
    }
}
