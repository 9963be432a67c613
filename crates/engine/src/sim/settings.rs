//! The scene being simulated, the quantities derived from it once, and the run's clock.

use std::time::Duration;

use bevy::prelude::*;

use crate::scene::Scene;

/// The scene being simulated and the quantities derived from it once.
#[derive(Resource, Debug, Clone)]
pub struct SimSettings {
    /// The scene, with its file references already resolved.
    pub scene: Scene,
    /// The physics step (the scene's `step_s`, to the nanosecond).
    pub step: Duration,
    /// Ticks of the whole run, launch included.
    pub total_ticks: u64,
    /// A telemetry history sample is kept every this many ticks.
    pub sample_every_ticks: u64,
}

impl SimSettings {
    /// The settings of a run of `scene`.
    pub fn new(scene: Scene) -> Self {
        let step = Duration::from_nanos((scene.step_s * 1e9).round() as u64);
        let dt = step.as_secs_f64();
        let total_ticks = ((scene.maneuver.launch_s + scene.duration_s) / dt).round() as u64;
        let sample_every_ticks = ((scene.output.sample_every_s / dt).round() as u64).max(1);
        Self {
            scene,
            step,
            total_ticks,
            sample_every_ticks,
        }
    }

    /// The physics step (s).
    pub fn dt_s(&self) -> f64 {
        self.step.as_secs_f64()
    }

    /// Scene time (s) at the start of tick `tick` (0 = start of the measured part).
    pub fn time_at(&self, tick: u64) -> f64 {
        tick as f64 * self.dt_s() - self.scene.maneuver.launch_s
    }
}

/// Ticks done so far in the current run.
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct SimClock {
    /// Ticks since the run started (the launch included).
    pub tick: u64,
}

/// Ends the run after this many ticks (a replay segment ends where its recording did).
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct StopAtTick(pub Option<u64>);
