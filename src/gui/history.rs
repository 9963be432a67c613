//! The telemetry the window keeps: a ring of the last [`HISTORY_S`] seconds of samples, fed each
//! frame from the new samples of the simulation's [`Telemetry`], which it takes out of that
//! history so neither grows with the drive's length. The plots, the trail on the pad and the
//! HUD's circle fit read this ring, so a frame's work is bounded however long the drive runs.
//!
//! Nothing of a recording is lost: the recorder logs each tick's command and its own samples
//! from `Telemetry::latest` (see `replay::record`), never from the history.

use std::collections::VecDeque;

use bevy::prelude::*;

use super::WindowSet;
use crate::sim::{RunGeneration, Sample, Telemetry};

/// Seconds of telemetry the window keeps (the plots show the last 10 s, the trail and the map
/// the whole ring).
pub const HISTORY_S: f64 = 300.0;

/// The last [`HISTORY_S`] seconds of the current run's samples, oldest first.
#[derive(Resource, Debug, Default)]
pub struct WindowHistory {
    samples: VecDeque<Sample>,
    /// The run these samples are from.
    generation: Option<u64>,
    /// Samples pushed since the window opened (a change counter for caches).
    pushed: u64,
}

impl WindowHistory {
    /// Appends a sample and drops those older than [`HISTORY_S`] before it.
    pub fn push(&mut self, s: Sample) {
        let t = s.t_s;
        self.samples.push_back(s);
        self.pushed += 1;
        while self.samples.front().is_some_and(|f| f.t_s < t - HISTORY_S) {
            self.samples.pop_front();
        }
    }

    /// The kept samples, oldest first.
    pub fn samples(&self) -> &VecDeque<Sample> {
        &self.samples
    }

    /// The latest sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.back()
    }

    /// The samples of the last `span_s` seconds (before the latest), oldest first.
    pub fn recent(&self, span_s: f64) -> impl DoubleEndedIterator<Item = &Sample> + Clone {
        let now = self.last().map_or(0.0, |s| s.t_s);
        let from = self.samples.partition_point(|s| s.t_s < now - span_s);
        self.samples.range(from..)
    }

    /// How many samples were ever pushed: changes whenever the ring does.
    pub fn pushed(&self) -> u64 {
        self.pushed
    }

    fn clear(&mut self) {
        self.samples.clear();
        self.pushed += 1;
    }
}

/// Feeds the ring each frame, after the frame's physics ticks.
pub fn plugin(app: &mut App) {
    app.init_resource::<WindowHistory>()
        .add_systems(Update, take_new_samples.before(WindowSet::Input));
}

/// Moves the samples the ticks since the last frame added out of the simulation's history into
/// the ring; a new run (a restart) starts an empty ring.
fn take_new_samples(
    mut telemetry: ResMut<Telemetry>,
    generation: Res<RunGeneration>,
    mut ring: ResMut<WindowHistory>,
) {
    if ring.generation != Some(generation.0) {
        ring.clear();
        ring.generation = Some(generation.0);
    }
    if telemetry.history.is_empty() {
        return;
    }
    for s in telemetry.history.drain(..) {
        ring.push(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t_s: f64) -> Sample {
        Sample { t_s, ..default() }
    }

    #[test]
    fn the_ring_keeps_only_the_last_minutes_however_long_the_drive() {
        let mut h = WindowHistory::default();
        // an hour at the default 0.01 s sample interval
        let dt = 0.01;
        for k in 0..360_000 {
            h.push(at(k as f64 * dt));
        }
        let kept = h.samples().len();
        assert!(
            (kept as f64 - HISTORY_S / dt).abs() <= 2.0,
            "{kept} samples kept"
        );
        let first = h.samples().front().unwrap().t_s;
        let last = h.last().unwrap().t_s;
        assert!(last - first <= HISTORY_S && last - first > HISTORY_S - 2.0 * dt);
        let recent: Vec<f64> = h.recent(10.0).map(|s| s.t_s).collect();
        assert!((recent.len() as f64 - 10.0 / dt).abs() <= 2.0);
        assert!(recent.windows(2).all(|w| w[0] < w[1]));
    }
}
