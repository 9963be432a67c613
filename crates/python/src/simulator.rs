//! The stepping API: `Simulator` (one car driven from Python, the engine's [`Stepper`]) and
//! `BatchSimulator` (many cars in one engine World, its [`BatchStepper`], one call a step for all
//! of them), and the Gymnasium environments' fast path (`simulator/env.rs`).
//!
//! A command is a dict (`simulator/command.rs`): `steer_deg`; one of `target_speed_kmh`,
//! `throttle`, `drive_torque_nm`; one of `actuator_n` (two forces), `yaw_moment_nm`,
//! `yaw_control` (True).
//! The keys a step gives replace those of the command in force, the others hold (a new
//! simulator holds straight ahead, 0 km/h, the actuators open). The engine checks every value
//! (NaN, ranges) before any tick runs and the error names the field: `ValueError`.
//!
//! The same scene with the same commands gives, bit for bit, what a headless run of them gives
//! (the engine's stepper runs the headless app's schedules tick by tick). A step of many ticks
//! releases the GIL, in slices of [`SLICE_TICKS`] between which Ctrl-C is answered.

mod batch;
mod cars;
mod command;
mod env;
mod facts;
mod single;

use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use tvdsim_engine::export::csv::{Cell, cells, header, write_csv};
use tvdsim_engine::scene::{Scene, parse_scene_file, validate_scene};
use tvdsim_engine::sim::{
    BatchStepper, Sample, SimStatus, StepCommand, StepError, Stepper, Telemetry,
};
use tvdsim_engine::vehicle::SurfaceSpec;

use crate::errors::scene_error;
use crate::scene::PyScene;
pub use batch::PyBatchSimulator;
use env::{Action, Cars, Driver, EnvCore, FIELDS};
pub use single::PySimulator;

/// Ticks of one slice of a long step: the GIL is released through each, and signals are looked
/// at between them (about 10 ms of a car's simulation).
pub const SLICE_TICKS: u32 = 2000;

/// Adds the stepping API to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulator>()?;
    m.add_class::<PyBatchSimulator>()?;
    m.add_function(wrap_pyfunction!(env_scene, m)?)?;
    m.add_function(wrap_pyfunction!(surface_friction, m)?)?;
    m.add_function(wrap_pyfunction!(launch_distance_m, m)?)?;
    Ok(())
}

/// Runs `ticks` in slices with the GIL released, answering signals between slices.
fn in_slices(
    py: Python<'_>,
    ticks: u32,
    mut slice: impl FnMut(u32) -> Result<bool, StepError> + Send,
) -> PyResult<()> {
    if ticks == 0 {
        return Err(PyValueError::new_err(
            "ticks = 0 (allowed: 1 or more physics ticks a step)",
        ));
    }
    let mut left = ticks;
    while left > 0 {
        let n = left.min(SLICE_TICKS);
        let done = py.detach(|| slice(n));
        match done {
            Ok(true) => return Ok(()),
            Ok(false) => {}
            Err(e) => return Err(step_error(e)),
        }
        left -= n;
        if left > 0 {
            py.check_signals()?;
        }
    }
    Ok(())
}

fn step_error(e: StepError) -> PyErr {
    match e {
        StepError::Command(_) | StepError::CarCommand { .. } | StepError::CommandCount { .. } => {
            PyValueError::new_err(e.to_string())
        }
        StepError::ZeroTicks => PyValueError::new_err(e.to_string()),
        StepError::RunOver { .. } => PyRuntimeError::new_err(e.to_string()),
    }
}

fn engine_error(e: anyhow::Error) -> PyErr {
    PyValueError::new_err(tvdsim_engine::files::error_chain(&*e))
}

/// The sample as a dict of the CSV's columns (numbers as floats, an actuator's state as its
/// label).
fn sample_dict<'py>(
    py: Python<'py>,
    telemetry: &Telemetry,
    sample: &Sample,
) -> PyResult<Bound<'py, PyDict>> {
    let names = header(&telemetry.shaft_names, &telemetry.actuator_names);
    let mut row = Vec::with_capacity(names.len());
    cells(sample, &mut row);
    let d = PyDict::new(py);
    for (name, cell) in names.iter().zip(&row) {
        match *cell {
            Cell::Number { value, .. } => d.set_item(name, value)?,
            Cell::Label(l) => d.set_item(name, l)?,
        }
    }
    Ok(d)
}

/// The history as a dict of the CSV's columns: numpy float64 arrays, and lists of labels for an
/// actuator's state; the rows `tvdsim run` would write.
fn history_dict<'py>(py: Python<'py>, telemetry: &Telemetry) -> PyResult<Bound<'py, PyDict>> {
    let names = header(&telemetry.shaft_names, &telemetry.actuator_names);
    let rows = telemetry.history.len();
    let mut numbers: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); names.len()];
    let mut labels: Vec<Vec<&'static str>> = vec![Vec::new(); names.len()];
    let mut row = Vec::with_capacity(names.len());
    // The columns' kinds from a sample of this driveline's shape (a history may be empty).
    let shape = Sample {
        shafts_radps: vec![0.0; telemetry.shaft_names.len()],
        ..Default::default()
    };
    cells(&shape, &mut row);
    let is_label: Vec<bool> = row.iter().map(|c| matches!(c, Cell::Label(_))).collect();
    for s in &telemetry.history {
        cells(s, &mut row);
        for (k, c) in row.iter().enumerate() {
            match *c {
                Cell::Number { value, .. } => numbers[k].push(value),
                Cell::Label(l) => labels[k].push(l),
            }
        }
    }
    let np = py.import("numpy")?;
    let d = PyDict::new(py);
    for (k, name) in names.iter().enumerate() {
        if is_label[k] {
            d.set_item(name, PyList::new(py, &labels[k])?)?;
        } else {
            let bytes: Vec<u8> = numbers[k].iter().flat_map(|x| x.to_ne_bytes()).collect();
            let array = np.call_method1("frombuffer", (PyBytes::new(py, &bytes), "float64"))?;
            // A copy the caller may write to.
            d.set_item(name, array.call_method0("copy")?)?;
        }
    }
    Ok(d)
}

/// The history as the CSV text `tvdsim run` writes.
fn history_csv_text(telemetry: &Telemetry) -> PyResult<String> {
    let mut out = Vec::new();
    write_csv(
        &mut out,
        &telemetry.shaft_names,
        &telemetry.actuator_names,
        &telemetry.history,
    )
    .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    String::from_utf8(out).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

fn status_dict<'py>(py: Python<'py>, s: &SimStatus) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("finished", s.finished)?;
    d.set_item("stop_reason", &s.stop_reason)?;
    d.set_item("diverged_at_s", s.diverged_at_s)?;
    d.set_item("rollover_at_s", s.rollover_at_s)?;
    d.set_item("spin_at_s", s.spin_at_s)?;
    d.set_item("unsettled_steps", s.unsettled_steps)?;
    d.set_item("solve_failed_at_s", s.solve_failed_at_s)?;
    Ok(d)
}

fn f64s(bytes: &[u8], what: &str) -> PyResult<Vec<f64>> {
    if !bytes.len().is_multiple_of(8) {
        return Err(PyValueError::new_err(format!(
            "{what}: {} bytes is not a whole number of float64",
            bytes.len()
        )));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes")))
        .collect())
}

/// The environments' fast path, shared by both simulators.
#[allow(clippy::too_many_arguments)]
fn env_configure_core(
    driver: &str,
    action: &str,
    speed_kmh: f64,
    ticks: u32,
    launch_accel_mps2: f64,
    scene: &Scene,
    car: &tvdsim_engine::vehicle::Car,
    n: usize,
) -> PyResult<EnvCore> {
    let d = Driver::named(driver).ok_or_else(|| {
        PyValueError::new_err(format!(
            "driver {driver:?} (allowed: external, sine_with_dwell, path_follower)"
        ))
    })?;
    let a = Action::named(action).ok_or_else(|| {
        PyValueError::new_err(format!(
            "action {action:?} (allowed: yaw_moment, actuators)"
        ))
    })?;
    EnvCore::new(d, a, speed_kmh, ticks, launch_accel_mps2, scene, car, n).map_err(engine_error)
}

/// One control step of the environments' fast path for a single car or a batch, the GIL released
/// meanwhile: the bytes of the drivers' inputs (float64), the actions (float64) and the episode
/// starts (uint8) in, the rows' float64 bytes out.
fn env_step_bytes<'py, C: Cars + Send>(
    py: Python<'py>,
    core: &mut EnvCore,
    cars: &mut C,
    driver: &[u8],
    actions: &[u8],
    begin: &[u8],
) -> PyResult<Bound<'py, PyBytes>> {
    let driver = f64s(driver, "driver")?;
    let actions = f64s(actions, "actions")?;
    let rows = py.detach(|| core.step(cars, &driver, &actions, begin));
    let rows = rows.map_err(engine_error)?;
    Ok(PyBytes::new(
        py,
        &rows
            .iter()
            .flat_map(|x| x.to_ne_bytes())
            .collect::<Vec<u8>>(),
    ))
}

fn env_info_dict<'py>(
    py: Python<'py>,
    core: &EnvCore,
    cars: &dyn Cars,
) -> PyResult<Bound<'py, PyDict>> {
    let f = &core.facts;
    let d = PyDict::new(py);
    d.set_item("fields", FIELDS.to_vec())?;
    d.set_item("action_width", core.action_width())?;
    d.set_item("dt_s", f.dt_s)?;
    d.set_item("wheelbase_m", f.wheelbase_m)?;
    d.set_item("steering_ratio", f.steering_ratio)?;
    d.set_item(
        "understeer_gradient_rad_per_mps2",
        f.model_gradient_rad_per_mps2,
    )?;
    d.set_item(
        "target_understeer_gradient_rad_per_mps2",
        f.target_gradient_rad_per_mps2,
    )?;
    d.set_item("nominal_mu", f.nominal_mu)?;
    d.set_item("surface_mu_scale", cars.scene(0).surface.base.scale())?;
    d.set_item("grip_fraction", f.grip_fraction)?;
    d.set_item("reference_time_constant_s", f.reference_time_constant_s)?;
    d.set_item("max_actuator_force_n", f.max_actuator_force_n)?;
    d.set_item(
        "yaw_moment_envelope_nm",
        (f.envelope_nm[0], f.envelope_nm[1]),
    )?;
    d.set_item("actuators", f.actuators)?;
    d.set_item("actuator_names", f.actuator_names.clone())?;
    d.set_item(
        "outline_m",
        (f.outline_m[0], f.outline_m[1], f.outline_m[2]),
    )?;
    let trace = &cars.telemetry(0).maneuver;
    match &trace.course {
        Some(course) => {
            let c = PyDict::new(py);
            c.set_item(
                "cones",
                course
                    .cones
                    .iter()
                    .map(|k| (k.xy_m[0], k.xy_m[1]))
                    .collect::<Vec<_>>(),
            )?;
            c.set_item("cone_radius_m", tvdsim_engine::scene::CONE_RADIUS_M)?;
            c.set_item(
                "lanes",
                course
                    .lanes
                    .iter()
                    .map(|l| (l.x_m[0], l.x_m[1], l.y_m[0], l.y_m[1]))
                    .collect::<Vec<_>>(),
            )?;
            c.set_item("entry_gate_x_m", course.entry_gate_x_m)?;
            c.set_item("exit_gate_x_m", course.exit_gate_x_m)?;
            d.set_item("course", c)?;
        }
        None => d.set_item("course", py.None())?,
    }
    match &trace.path {
        Some(p) => d.set_item(
            "path",
            p.points.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>(),
        )?,
        None => d.set_item("path", py.None())?,
    }
    Ok(d)
}

/// The environments' scene: `text` (RON, the task's scene) on the engine's named surface
/// `surface` (`dry`, `wet`, `snow`, `ice`, `split_mu`), checked as a scene file is.
#[pyfunction]
fn env_scene(py: Python<'_>, text: &str, surface: &str) -> PyResult<PyScene> {
    let mut scene =
        parse_scene_file(text, std::path::Path::new("<env>")).map_err(|e| scene_error(py, &e))?;
    scene.surface = SurfaceSpec::named(surface).ok_or_else(|| {
        PyValueError::new_err(format!(
            "surface {surface:?} (allowed: {})",
            SurfaceSpec::names().join(", ")
        ))
    })?;
    validate_scene(&scene).map_err(|e| PyValueError::new_err(format!("scene: {e}")))?;
    Ok(PyScene { scene })
}

/// The friction scales of the engine's named surface `name` (relative to dry asphalt): the
/// base's, then each region's.
#[pyfunction]
fn surface_friction(name: &str) -> PyResult<Vec<f64>> {
    let s = SurfaceSpec::named(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "surface {name:?} (allowed: {})",
            SurfaceSpec::names().join(", ")
        ))
    })?;
    Ok(std::iter::once(s.base.scale())
        .chain(s.regions.iter().map(|r| r.grip.scale()))
        .collect())
}

/// How far a maneuver kind's launch to `entry_kmh` over `launch_s` carries the car by t = 0 (m),
/// as the scene's validation reckons it (`scene::launch_distance_m`: the kinds' 1.5 m/s^2).
#[pyfunction]
fn launch_distance_m(entry_kmh: f64, launch_s: f64) -> f64 {
    tvdsim_engine::scene::launch_distance_m(entry_kmh, launch_s)
}

fn not_configured() -> PyErr {
    PyRuntimeError::new_err("env_configure() first: the fast path has no driver and action yet")
}
