//! `tvdsim.BatchSimulator`: many cars in one engine World stepped from Python
//! ([`BatchStepper`]).

use super::*;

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
