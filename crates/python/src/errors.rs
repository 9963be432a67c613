//! The package's exceptions and the engine's errors mapped onto them.
//!
//! - `SceneError(ValueError)`: a scene or plan that does not read; its attributes `file`,
//!   `line`, `column` (1-based; 0 when the file could not be read), `field`, `message` and
//!   `allowed` are the engine's [`tvdsim_engine::scene::SceneError`]'s, and `str()` is the one
//!   line `tvdsim` prints after `error: `.
//! - `ParameterError(ValueError)`: a parameter path or value that `Scene.with_params` refuses;
//!   attributes `path`, `message`, `allowed`.
//! - `RunError(RuntimeError)`: a scene that reads but cannot run (its tire does not build, its
//!   controller's target cannot be measured).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    tvdsim,
    SceneError,
    PyValueError,
    "A scene or sweep plan that does not read: `file`, `line` and `column` (1-based; 0 when the \
     file could not be read), `field` (a dotted path, or `<file>`), `message` and `allowed` (what \
     the field takes; may be empty)."
);
create_exception!(
    tvdsim,
    ParameterError,
    PyValueError,
    "A parameter that `Scene.with_params` cannot set: `path` (as given), `message` and `allowed` \
     (the names where the path failed, with a \"did you mean\", or the field's range; may be \
     empty)."
);
create_exception!(
    tvdsim,
    RunError,
    PyRuntimeError,
    "A scene that reads but cannot run (its tire does not build, or its controller's target \
     cannot be measured)."
);

/// The Python exception of a scene or plan error, with its fields as attributes.
pub fn scene_error(py: Python<'_>, e: &tvdsim_engine::scene::SceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", e.path.display().to_string())?;
        value.setattr("line", e.line)?;
        value.setattr("column", e.column)?;
        value.setattr("field", &e.field)?;
        value.setattr("message", &e.message)?;
        value.setattr("allowed", &e.allowed)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// The Python exception of a parameter `with_params` refuses.
pub fn parameter_error(py: Python<'_>, e: &tvdsim_engine::sweep::ParameterError) -> PyErr {
    let err = ParameterError::new_err(e.to_string());
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("path", &e.path)?;
        value.setattr("message", &e.message)?;
        value.setattr("allowed", &e.allowed)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// A run's failure, with the engine's whole chain of causes in one line.
pub fn run_error(e: &anyhow::Error) -> PyErr {
    RunError::new_err(tvdsim_engine::files::error_chain(&**e))
}
