//! `tvdsim.Simulator`: one car stepped from Python ([`Stepper`]).

use super::*;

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
