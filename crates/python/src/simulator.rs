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

mod command;
mod env;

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
use env::{Action, Cars, Driver, EnvCore, FIELDS};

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

/// One car driven from Python: `Simulator(scene)`; `step(command, ticks=1)`, `state()`,
/// `history()`, `status()`, `reset()`. See the module docs for the command.
#[pyclass(module = "tvdsim", name = "Simulator")]
pub struct PySimulator {
    stepper: Stepper,
    command: StepCommand,
    env: Option<EnvCore>,
}

#[pymethods]
impl PySimulator {
    /// A simulator of `scene`, its car at rest on the pad at the start of the launch
    /// (`time_s == -launch_s`), no tick run.
    #[new]
    fn new(scene: &PyScene) -> PyResult<Self> {
        Ok(Self {
            stepper: Stepper::new(&scene.scene).map_err(engine_error)?,
            command: StepCommand::default(),
            env: None,
        })
    }

    /// Runs `ticks` physics ticks (each the scene's `step_s`) holding the command: `command`'s
    /// keys replace those in force. Returns whether the run has ended (then `status()` says why,
    /// and a further step raises `RuntimeError` until `reset()`). A bad command raises
    /// `ValueError` naming the field, before any tick.
    #[pyo3(signature = (command = None, ticks = 1))]
    fn step(
        &mut self,
        py: Python<'_>,
        command: Option<&Bound<'_, PyDict>>,
        ticks: u32,
    ) -> PyResult<bool> {
        let max = self.stepper.car().params.max_drive_torque_nm;
        let next = match command {
            Some(d) => command::update(&self.command, d, max)?,
            None => self.command,
        };
        let stepper = &mut self.stepper;
        in_slices(py, ticks, |n| stepper.step(&next, n).map(|o| o.finished))?;
        self.command = next;
        Ok(self.stepper.status().finished)
    }

    /// The state after the last tick: a dict with the columns of `tvdsim run`'s CSV (numbers as
    /// floats, unrounded; an actuator's `..._state` as its label); `None` before the first tick.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.stepper
            .sample()
            .map(|s| sample_dict(py, self.stepper.telemetry(), s))
            .transpose()
    }

    /// The run's history at the scene's `output.sample_every_s` (and its first tick): a dict of
    /// the CSV's columns, numpy float64 arrays (labels as lists), the rows `tvdsim run` writes.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        history_dict(py, self.stepper.telemetry())
    }

    /// The history as the CSV text `tvdsim run` writes for the same commands (the same bytes).
    fn history_csv(&self) -> PyResult<String> {
        history_csv_text(self.stepper.telemetry())
    }

    /// What the run has seen: `finished`, `stop_reason`, `diverged_at_s`, `rollover_at_s`,
    /// `spin_at_s`, `unsettled_steps`, `solve_failed_at_s`.
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        status_dict(py, self.stepper.status())
    }

    /// Starts the scene over, as a new simulator of it would (the command in force stays).
    fn reset(&mut self) {
        self.stepper.reset();
        if let Some(env) = &mut self.env {
            env.forget_episodes();
        }
    }

    /// The command in force, as a dict of the keys `step` takes.
    #[getter]
    fn command<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        command::to_dict(py, &self.command)
    }

    /// Ticks run since the run started.
    #[getter]
    fn tick(&self) -> u64 {
        self.stepper.tick()
    }

    /// Scene time the next tick starts at (s; 0 = the start of the measured part).
    #[getter]
    fn time_s(&self) -> f64 {
        self.stepper.time_s()
    }

    /// The physics step (s).
    #[getter]
    fn dt_s(&self) -> f64 {
        self.stepper.scene().step_s
    }

    /// Whether the run has ended.
    #[getter]
    fn finished(&self) -> bool {
        self.stepper.status().finished
    }

    /// The scene.
    #[getter]
    fn scene(&self) -> PyScene {
        PyScene {
            scene: self.stepper.scene().clone(),
        }
    }

    /// The CSV's column names for this car (the keys of `state()`).
    #[getter]
    fn columns(&self) -> Vec<String> {
        let t = self.stepper.telemetry();
        header(&t.shaft_names, &t.actuator_names)
    }

    /// The environments' fast path: sets the driver (`external`, `sine_with_dwell`,
    /// `path_follower`), the action mode (`yaw_moment`, `actuators`), the speed the external
    /// driver holds (km/h), the ticks of a control step and the launch's acceleration (m/s^2,
    /// at most the maneuver kinds' 1.5).
    #[pyo3(signature = (driver, action, speed_kmh, ticks, launch_accel_mps2 = 1.5))]
    fn env_configure(
        &mut self,
        driver: &str,
        action: &str,
        speed_kmh: f64,
        ticks: u32,
        launch_accel_mps2: f64,
    ) -> PyResult<()> {
        let core = env_configure_core(
            driver,
            action,
            speed_kmh,
            ticks,
            launch_accel_mps2,
            self.stepper.scene(),
            self.stepper.car(),
            1,
        )?;
        self.env = Some(core);
        Ok(())
    }

    /// The environments' facts of the car (its single-track model, actuators, envelope, course).
    fn env_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let core = self.env_core()?;
        env_info_dict(py, core, &self.stepper)
    }

    /// One control step of the fast path: `driver`, `actions` and `begin` are the bytes of one
    /// float64, `env_info()["action_width"]` float64 and one uint8; returns the bytes of a row of
    /// float64 in the order of `env_info()["fields"]`.
    fn env_step<'py>(
        &mut self,
        py: Python<'py>,
        driver: &[u8],
        actions: &[u8],
        begin: &[u8],
    ) -> PyResult<Bound<'py, PyBytes>> {
        let core = self.env.as_mut().ok_or_else(not_configured)?;
        env_step_bytes(py, core, &mut self.stepper, driver, actions, begin)
    }

    /// `env_step` with numbers: the driver's input, the action's numbers, whether the car begins
    /// an episode; returns the row as a list of floats.
    fn env_step_one(
        &mut self,
        py: Python<'_>,
        driver: f64,
        actions: Vec<f64>,
        begin: bool,
    ) -> PyResult<Vec<f64>> {
        let core = self.env.as_mut().ok_or_else(not_configured)?;
        let stepper = &mut self.stepper;
        let row = py.detach(|| core.step(stepper, &[driver], &actions, &[u8::from(begin)]));
        row.map_err(engine_error)
    }

    /// The ids of the cones the car has knocked down (the lane change's course).
    fn env_cones_down(&self, i: usize) -> PyResult<Vec<usize>> {
        if i != 0 {
            return Err(PyIndexError::new_err(format!(
                "car {i}: a Simulator has car 0 only"
            )));
        }
        Ok(EnvCore::cones_down(&self.stepper, 0))
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulator(scene={:?}, tick={}, time_s={})",
            self.stepper.scene().name,
            self.stepper.tick(),
            self.stepper.time_s()
        )
    }
}

impl PySimulator {
    fn env_core(&self) -> PyResult<&EnvCore> {
        self.env.as_ref().ok_or_else(not_configured)
    }
}

fn not_configured() -> PyErr {
    PyRuntimeError::new_err("env_configure() first: the fast path has no driver and action yet")
}

/// Many cars in one engine World, one call a step for all of them: `BatchSimulator(scenes)`;
/// `step(commands, ticks=1)` with one command (a dict, or None to hold) per car; `state(i)`,
/// `history(i)`, `status(i)`, `reset_car(i, scene=None)`. Each car's run is, bit for bit, what a
/// `Simulator` of its scene gives with the same commands. Every scene must have the same
/// `step_s`.
#[pyclass(module = "tvdsim", name = "BatchSimulator")]
pub struct PyBatchSimulator {
    batch: BatchStepper,
    commands: Vec<StepCommand>,
    env: Option<EnvCore>,
}

#[pymethods]
impl PyBatchSimulator {
    /// A batch of one car per scene, in order, every car at rest at the start of its launch.
    #[new]
    fn new(scenes: Vec<PyRef<'_, PyScene>>) -> PyResult<Self> {
        let scenes: Vec<Scene> = scenes.iter().map(|s| s.scene.clone()).collect();
        let batch = BatchStepper::new(&scenes).map_err(engine_error)?;
        Ok(Self {
            commands: vec![StepCommand::default(); scenes.len()],
            batch,
            env: None,
        })
    }

    fn __len__(&self) -> usize {
        self.batch.len()
    }

    /// Runs `ticks` physics ticks of every car whose run is on, car `i` holding its command
    /// (`commands[i]`'s keys replace those in force; None holds it). Returns each car's
    /// `finished`. A bad command raises `ValueError` naming the car and the field, before any
    /// tick.
    #[pyo3(signature = (commands, ticks = 1))]
    fn step(
        &mut self,
        py: Python<'_>,
        commands: Vec<Option<Bound<'_, PyDict>>>,
        ticks: u32,
    ) -> PyResult<Vec<bool>> {
        let n = self.batch.len();
        if commands.len() != n {
            return Err(PyValueError::new_err(format!(
                "{} commands for {n} cars (allowed: one command, or None, per car)",
                commands.len()
            )));
        }
        let mut next = self.commands.clone();
        for (i, c) in commands.iter().enumerate() {
            if let Some(d) = c {
                let max = self
                    .batch
                    .car(i)
                    .expect("car")
                    .car()
                    .params
                    .max_drive_torque_nm;
                next[i] = command::update(&self.commands[i], d, max)
                    .map_err(|e| PyValueError::new_err(format!("car {i}: {}", e.value(py))))?;
            }
        }
        let batch = &mut self.batch;
        in_slices(py, ticks, |k| batch.step(&next, k).map(|o| o.finished))?;
        self.commands = next;
        Ok(self.batch.cars().map(|c| c.status().finished).collect())
    }

    /// Car `i`'s state after its last tick (as `Simulator.state()`); `None` before its first.
    fn state<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Option<Bound<'py, PyDict>>> {
        let car = self.car(i)?;
        car.sample()
            .map(|s| sample_dict(py, car.telemetry(), s))
            .transpose()
    }

    /// Car `i`'s history (as `Simulator.history()`).
    fn history<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        history_dict(py, self.car(i)?.telemetry())
    }

    /// Car `i`'s history as CSV text (as `Simulator.history_csv()`).
    fn history_csv(&self, i: usize) -> PyResult<String> {
        history_csv_text(self.car(i)?.telemetry())
    }

    /// Car `i`'s status (as `Simulator.status()`).
    fn status<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        status_dict(py, self.car(i)?.status())
    }

    /// Puts a fresh car of `scene` (default: car `i`'s own) in slot `i`, its run from the start;
    /// the other cars are not disturbed. Its command goes back to straight ahead, 0 km/h.
    #[pyo3(signature = (i, scene = None))]
    fn reset_car(&mut self, i: usize, scene: Option<PyRef<'_, PyScene>>) -> PyResult<()> {
        let scene = match scene {
            Some(s) => s.scene.clone(),
            None => self.car(i)?.scene().clone(),
        };
        self.batch.reset_car(i, &scene).map_err(engine_error)?;
        self.commands[i] = StepCommand::default();
        if let Some(env) = &mut self.env {
            env.forget_episode(i);
        }
        Ok(())
    }

    /// Car `i`'s command in force.
    fn command<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        self.car(i)?;
        command::to_dict(py, &self.commands[i])
    }

    /// The physics step every car shares (s).
    #[getter]
    fn dt_s(&self) -> f64 {
        self.batch.step_s()
    }

    /// Each car's scene time the next tick starts at (s).
    #[getter]
    fn time_s(&self) -> Vec<f64> {
        self.batch.cars().map(|c| c.time_s()).collect()
    }

    /// Each car's `finished`.
    #[getter]
    fn finished(&self) -> Vec<bool> {
        self.batch.cars().map(|c| c.status().finished).collect()
    }

    /// As `Simulator.env_configure`, for every car.
    #[pyo3(signature = (driver, action, speed_kmh, ticks, launch_accel_mps2 = 1.5))]
    fn env_configure(
        &mut self,
        driver: &str,
        action: &str,
        speed_kmh: f64,
        ticks: u32,
        launch_accel_mps2: f64,
    ) -> PyResult<()> {
        let first = self.car(0)?;
        let core = env_configure_core(
            driver,
            action,
            speed_kmh,
            ticks,
            launch_accel_mps2,
            first.scene(),
            first.car(),
            self.batch.len(),
        )?;
        self.env = Some(core);
        Ok(())
    }

    /// As `Simulator.env_info` (the first car's; an environment's cars share their scene).
    fn env_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let core = self.env.as_ref().ok_or_else(not_configured)?;
        env_info_dict(py, core, &self.batch)
    }

    /// As `Simulator.env_step`, for every car at once: `driver` n float64, `actions` n times the
    /// action width float64, `begin` n uint8; returns n rows.
    fn env_step<'py>(
        &mut self,
        py: Python<'py>,
        driver: &[u8],
        actions: &[u8],
        begin: &[u8],
    ) -> PyResult<Bound<'py, PyBytes>> {
        let core = self.env.as_mut().ok_or_else(not_configured)?;
        env_step_bytes(py, core, &mut self.batch, driver, actions, begin)
    }

    /// The ids of the cones car `i` has knocked down.
    fn env_cones_down(&self, i: usize) -> PyResult<Vec<usize>> {
        self.car(i)?;
        Ok(EnvCore::cones_down(&self.batch, i))
    }
}

impl PyBatchSimulator {
    fn car(&self, i: usize) -> PyResult<&tvdsim_engine::sim::BatchCar> {
        self.batch.car(i).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "no car {i}: the batch has {} cars",
                self.batch.len()
            ))
        })
    }
}
