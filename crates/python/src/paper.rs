//! `paper`: the reference paper's studies, returning what `tvdsim paper --json` prints.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tvdsim_engine::study;

use crate::errors::run_error;
use crate::interrupt::{Threads, interruptible};

/// Runs the named studies (all of them, in `tvdsim paper`'s order, when none is named) on all
/// cores with the GIL released, writing their files under `out`; returns the JSON text `tvdsim
/// paper --json` prints for the same studies. Ctrl-C stops it.
#[pyfunction]
#[pyo3(signature = (studies, out))]
pub fn paper(py: Python<'_>, studies: Vec<String>, out: PathBuf) -> PyResult<String> {
    for s in &studies {
        if !study::is_known(s) {
            return Err(PyValueError::new_err(format!(
                "unknown study {s:?} (allowed: {})",
                study::names()
            )));
        }
    }
    let json = interruptible(py, Threads::AllCores, move || {
        study::run_studies(&studies, &out, |_| {})
    })?
    .map_err(|e| run_error(&e))?;
    serde_json::to_string_pretty(&json).map_err(|e| run_error(&e.into()))
}

/// Every study's name and what it computes, in `tvdsim paper`'s order.
#[pyfunction]
pub fn study_names() -> Vec<(&'static str, &'static str)> {
    study::STUDIES.iter().map(|s| (s.name, s.about)).collect()
}
