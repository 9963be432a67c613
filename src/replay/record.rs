//! Recording and feeding back drive commands inside the simulation plugin's tick.

use bevy::prelude::*;

use super::format::{Replay, SAMPLE_FIELDS, SampleRecord, Segment, SegmentHeader};
use crate::scene::schema::Scene;
use crate::sim::command::DriveCommand;
use crate::sim::telemetry::Sample;
use crate::sim::{RunCause, SimClock, Telemetry};

/// Present while runs are logged: per run (segment) every change of the command, and samples at
/// a lower rate. The simulation plugin's restart opens a new segment.
#[derive(Resource, Debug, Clone, Default)]
pub struct Recording {
    pub sample_every_ticks: u64,
    /// Finished segments, then the current one.
    pub segments: Vec<Segment>,
    /// Keep finished segments when a new one starts (recording a drive); otherwise only the
    /// current one is kept (the window's log while not recording, so it can start any time).
    pub keep_finished: bool,
}

impl Recording {
    pub fn new(sample_every_ticks: u64) -> Self {
        Self {
            sample_every_ticks,
            segments: Vec::new(),
            keep_finished: true,
        }
    }

    /// Closes the current segment after `last_tick` ticks and opens one for a fresh run.
    pub fn begin_segment(&mut self, scene: Scene, cause: RunCause, last_tick: u64) {
        if let Some(current) = self.segments.last_mut() {
            current.header.end_tick = Some(last_tick);
        }
        if !self.keep_finished {
            self.segments.clear();
        }
        self.segments.push(Segment {
            header: SegmentHeader {
                scene,
                cause,
                play_from_tick: 0,
                end_tick: None,
            },
            commands: Vec::new(),
            samples: Vec::new(),
        });
    }

    /// The replay of everything logged, the current segment ending after `last_tick` ticks.
    pub fn to_replay(&self, last_tick: u64) -> Replay {
        let mut segments = self.segments.clone();
        if let Some(current) = segments.last_mut() {
            current.header.end_tick = Some(last_tick);
        }
        Replay {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            sample_every_ticks: self.sample_every_ticks,
            segments,
        }
    }
}

/// Present while a replay drives the run: the recorded commands, fed at their ticks.
#[derive(Resource, Debug, Clone, Default)]
pub struct ReplayFeed {
    pub commands: Vec<(u64, DriveCommand)>,
}

/// The state one sample records.
pub fn sample_values(s: &Sample) -> [f64; SAMPLE_FIELDS] {
    [
        s.x_m,
        s.y_m,
        s.heading_deg,
        s.speed_kmh,
        s.yaw_rate_degps,
        s.wheels[0].omega_radps,
        s.wheels[1].omega_radps,
        s.wheels[2].omega_radps,
        s.wheels[3].omega_radps,
        s.actuators[0].torque_nm,
        s.actuators[1].torque_nm,
        s.drive_torque_nm,
    ]
}

/// The command in force at `tick`.
fn command_at(commands: &[(u64, DriveCommand)], tick: u64) -> Option<DriveCommand> {
    let k = commands.partition_point(|(t, _)| *t <= tick);
    k.checked_sub(1).map(|k| commands[k].1)
}

pub fn feed_command(
    feed: Res<ReplayFeed>,
    clock: Res<SimClock>,
    mut command: ResMut<DriveCommand>,
) {
    if let Some(c) = command_at(&feed.commands, clock.tick) {
        *command = c;
    }
}

pub fn record_command(
    mut recording: ResMut<Recording>,
    clock: Res<SimClock>,
    command: Res<DriveCommand>,
) {
    let Some(seg) = recording.segments.last_mut() else {
        return;
    };
    if seg.commands.last().map(|(_, c)| c) != Some(&*command) {
        seg.commands.push((clock.tick, *command));
    }
}

pub fn record_sample(
    mut recording: ResMut<Recording>,
    clock: Res<SimClock>,
    telemetry: Res<Telemetry>,
) {
    let every = recording.sample_every_ticks.max(1);
    let Some(seg) = recording.segments.last_mut() else {
        return;
    };
    if clock.tick.is_multiple_of(every)
        && let Some(s) = &telemetry.latest
        && seg.samples.last().is_none_or(|r| r.tick != clock.tick)
    {
        seg.samples.push(SampleRecord {
            tick: clock.tick,
            values: sample_values(s),
        });
    }
}
