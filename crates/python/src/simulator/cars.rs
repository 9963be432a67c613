//! The cars of a simulator, one ([`Stepper`]) or many ([`BatchStepper`]), behind one trait, so the
//! environments' fast path steps either the same way.

use tvdsim_engine::scene::Scene;
use tvdsim_engine::sim::{
    BatchStepper, CarSnapshot, Sample, SimStatus, StepCommand, Stepper, Telemetry,
};

/// The cars of a simulator, one or many, as the fast path steps them.
pub trait Cars {
    /// How many.
    fn len(&self) -> usize;
    /// Car `i`'s latest sample.
    fn sample(&self, i: usize) -> Option<&Sample>;
    /// Car `i`'s telemetry.
    fn telemetry(&self, i: usize) -> &Telemetry;
    /// Car `i`'s status.
    fn status(&self, i: usize) -> &SimStatus;
    /// Car `i`'s scene time (the next tick's start).
    fn time_s(&self, i: usize) -> f64;
    /// Car `i`'s scene.
    fn scene(&self, i: usize) -> &Scene;
    /// `ticks` ticks of every car whose run is on, car `i` holding `commands[i]`.
    fn tick(&mut self, commands: &[StepCommand], ticks: u32) -> anyhow::Result<()>;
    /// Car `i`'s whole state.
    fn snapshot(&self, i: usize) -> anyhow::Result<CarSnapshot>;
    /// Car `i` put back to a state.
    fn restore(&mut self, i: usize, snapshot: &CarSnapshot) -> anyhow::Result<()>;
}

impl Cars for Stepper {
    fn len(&self) -> usize {
        1
    }
    fn sample(&self, _: usize) -> Option<&Sample> {
        Stepper::sample(self)
    }
    fn telemetry(&self, _: usize) -> &Telemetry {
        Stepper::telemetry(self)
    }
    fn status(&self, _: usize) -> &SimStatus {
        Stepper::status(self)
    }
    fn time_s(&self, _: usize) -> f64 {
        Stepper::time_s(self)
    }
    fn scene(&self, _: usize) -> &Scene {
        Stepper::scene(self)
    }
    fn tick(&mut self, commands: &[StepCommand], ticks: u32) -> anyhow::Result<()> {
        if Stepper::status(self).finished {
            // The run is over: the car keeps its last state (as a batch's finished car does).
            return Ok(());
        }
        self.step(&commands[0], ticks)?;
        Ok(())
    }
    fn snapshot(&self, _: usize) -> anyhow::Result<CarSnapshot> {
        Stepper::snapshot(self)
    }
    fn restore(&mut self, _: usize, snapshot: &CarSnapshot) -> anyhow::Result<()> {
        Stepper::restore(self, snapshot)
    }
}

impl Cars for BatchStepper {
    fn len(&self) -> usize {
        BatchStepper::len(self)
    }
    fn sample(&self, i: usize) -> Option<&Sample> {
        self.car(i).and_then(|c| c.sample())
    }
    fn telemetry(&self, i: usize) -> &Telemetry {
        self.car(i).expect("a car of the batch").telemetry()
    }
    fn status(&self, i: usize) -> &SimStatus {
        self.car(i).expect("a car of the batch").status()
    }
    fn time_s(&self, i: usize) -> f64 {
        self.car(i).expect("a car of the batch").time_s()
    }
    fn scene(&self, i: usize) -> &Scene {
        self.car(i).expect("a car of the batch").scene()
    }
    fn tick(&mut self, commands: &[StepCommand], ticks: u32) -> anyhow::Result<()> {
        self.step(commands, ticks)?;
        Ok(())
    }
    fn snapshot(&self, i: usize) -> anyhow::Result<CarSnapshot> {
        self.snapshot_car(i)
    }
    fn restore(&mut self, i: usize, snapshot: &CarSnapshot) -> anyhow::Result<()> {
        self.restore_car(i, snapshot)
    }
}
