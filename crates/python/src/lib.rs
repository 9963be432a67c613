//! The native module of the `tvdsim` Python package, imported as `tvdsim._native`: a thin layer
//! over the headless engine (`tvdsim-engine`), which holds all of the logic. The pure-Python
//! package in `python/tvdsim/` wraps it (numpy arrays, pandas, plan dictionaries) and re-exports
//! it; `python/tvdsim/_native.pyi` is its typed signature.
//!
//! - [`scene`]: `Scene` (load, from RON text, with parameters set by their sweep paths, to RON);
//! - [`run`]: `run(scene)` and its `RunOutput` (summary, telemetry columns, the CSV);
//! - [`sweep`]: a plan file or plan text on all cores, its results table;
//! - [`paper`]: the paper's studies, as `tvdsim paper --json` prints them;
//! - [`simulator`]: `Simulator` and `BatchSimulator`, cars stepped from Python (and the
//!   Gymnasium environments' fast path);
//! - [`errors`]: the exceptions (`SceneError`, `ParameterError`, `RunError`) and the mapping of
//!   the engine's errors onto them;
//! - [`interrupt`]: long calls run off the interpreter's thread with the GIL released, and answer
//!   Ctrl-C with `KeyboardInterrupt` (the engine's runs stop at their next update).
//!
//! Bad input is refused by the engine's own checks before anything runs, so no panic crosses
//! into Python on it; should one happen anyway (a bug), the worker's panic is caught and raised
//! as `RuntimeError`, never as pyo3's `PanicException` or a crash.

#![warn(missing_docs)]

pub mod errors;
pub mod interrupt;
pub mod paper;
pub mod run;
pub mod scene;
pub mod simulator;
pub mod sweep;

use pyo3::prelude::*;

/// The module `tvdsim._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add("ParameterError", py.get_type::<errors::ParameterError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<run::PyRunOutput>()?;
    m.add_class::<sweep::PySweepOutput>()?;
    m.add_function(wrap_pyfunction!(scene::load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_file, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_text, m)?)?;
    m.add_function(wrap_pyfunction!(paper::paper, m)?)?;
    m.add_function(wrap_pyfunction!(paper::study_names, m)?)?;
    simulator::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
