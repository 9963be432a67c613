//! `tvdsim.Scene`: a validated scene, read from a file or from RON text, changed by the sweep
//! plans' parameter paths, written back as RON.

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use serde_json::Value;
use tvdsim_engine::scene::{Scene, load_scene as engine_load_scene, parse_scene_file, scene_text};
use tvdsim_engine::sweep::{ParameterError, ParameterValue, set_parameters};

use crate::errors::{parameter_error, scene_error};

/// Where a scene given as text is said to come from, in its errors: its tire file, if relative,
/// is relative to the working folder.
const TEXT_PATH: &str = "<string>";

/// A scene: what a run is made of (the car, its driveline and tire, the maneuver, the surface),
/// validated as `tvdsim` validates a scene file. Immutable: `with_params` gives a new one.
#[pyclass(module = "tvdsim", name = "Scene", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyScene {
    /// The engine's scene.
    pub scene: Scene,
}

/// Reads a scene file (RON) as `tvdsim run` does: a relative tire file is found beside the scene.
#[pyfunction]
pub fn load_scene(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
    engine_load_scene(&path)
        .map(|scene| PyScene { scene })
        .map_err(|e| scene_error(py, &e))
}

#[pymethods]
impl PyScene {
    /// A scene from its RON text. `path` (optional) names it in errors and gives the default name
    /// and the folder a relative tire file is found in; without it, errors say `<string>` and a
    /// relative tire file is relative to the working folder.
    #[staticmethod]
    #[pyo3(signature = (text, path = None))]
    fn from_ron(py: Python<'_>, text: &str, path: Option<PathBuf>) -> PyResult<PyScene> {
        let path = path.unwrap_or_else(|| PathBuf::from(TEXT_PATH));
        parse_scene_file(text, &path)
            .map(|scene| PyScene { scene })
            .map_err(|e| scene_error(py, &e))
    }

    /// The scene with parameters set, by the paths a sweep plan's `path:` takes
    /// (`"driveline.i_sl"`, `"vehicle.cg_to_front_axle_m"`, `"maneuver.steer_deg.initial"`,
    /// `"driveline.kind"`, ...) to numbers or strings; checked as a plan's point is.
    fn with_params(&self, py: Python<'_>, params: &Bound<'_, PyDict>) -> PyResult<PyScene> {
        let mut list = Vec::with_capacity(params.len());
        for (k, v) in params.iter() {
            let path: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "with_params: the keys are parameter paths (str), not {}",
                    type_name(&k)
                ))
            })?;
            let value = parameter_value(&path, &v).map_err(|e| parameter_error(py, &e))?;
            list.push((path, value));
        }
        set_parameters(&self.scene, &list)
            .map(|scene| PyScene { scene })
            .map_err(|e| parameter_error(py, &e))
    }

    /// The value at a parameter path (the paths of `with_params`): a float, an int, a str, a bool
    /// or None.
    fn get(&self, py: Python<'_>, path: &str) -> PyResult<Py<PyAny>> {
        let value = tvdsim_engine::sweep::parameter_at(&self.scene, path)
            .map_err(|e| parameter_error(py, &e))?;
        json_scalar(py, &value)
    }

    /// The scene as RON text, which `Scene.from_ron` reads back to the same scene.
    fn to_ron(&self) -> String {
        scene_text(&self.scene)
    }

    /// The scene's name (a run's summary and files are named after it).
    #[getter]
    fn name(&self) -> &str {
        &self.scene.name
    }

    /// The driveline's code: `SA`, `OD`, `SPC-TVD`, `STC-TVD` or `Rav-TVD`.
    #[getter]
    fn driveline(&self) -> &'static str {
        self.scene.driveline.kind().code()
    }

    /// Simulated time of the measured part (s).
    #[getter]
    fn duration_s(&self) -> f64 {
        self.scene.duration_s
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(name={:?}, driveline={:?}, duration_s={})",
            self.scene.name,
            self.driveline(),
            self.scene.duration_s
        )
    }

    /// Pickles as its RON text.
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, (String,))> {
        let from_ron = slf.getattr("from_ron")?.unbind();
        Ok((from_ron, (scene_text(&slf.get().scene),)))
    }
}

/// A parameter's value: a number (int or float, not a bool) or a string, as a plan's values are.
fn parameter_value(path: &str, v: &Bound<'_, PyAny>) -> Result<ParameterValue, ParameterError> {
    let refuse = || ParameterError {
        path: path.to_string(),
        message: format!("the value is a {}", type_name(v)),
        allowed: "a number (int or float) or a string, as a sweep plan's values".to_string(),
    };
    if v.is_instance_of::<PyBool>() {
        return Err(refuse());
    }
    if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() {
        let x: f64 = v.extract().map_err(|_| ParameterError {
            path: path.to_string(),
            message: "the integer is too large for a float".to_string(),
            allowed: String::new(),
        })?;
        return Ok(ParameterValue::Number(x));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(ParameterValue::Text(s.to_string_lossy().into_owned()));
    }
    // numpy's scalars and other numbers: whatever Python's float() takes.
    v.extract::<f64>()
        .map(ParameterValue::Number)
        .map_err(|_| refuse())
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "value".to_string(), |n| n.to_string())
}

/// A scalar JSON value as Python: a float, an int, a str, a bool or None.
pub fn json_scalar(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => u.into_pyobject(py)?.into_any().unbind(),
            (_, Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (_, _, Some(x)) => x.into_pyobject(py)?.into_any().unbind(),
            _ => py.None(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        other => other.to_string().into_pyobject(py)?.into_any().unbind(),
    })
}
