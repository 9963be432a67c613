//! The timeline model of a replay's playback: where playback is, the events worth jumping to, and
//! the arithmetic between timeline positions and (segment, tick). Plain data, no systems, so it is
//! tested without an app.
//!
//! The timeline runs over all segments from where the recording started; a segment's end is the
//! next one's start. Positions are in ticks from the start of the timeline.

use std::path::PathBuf;

use bevy::prelude::*;

use crate::replay::Replay;
use crate::replay::ReplayFeed;
use crate::sim::{SimSettings, StopAtTick};

/// A point on the timeline worth jumping to.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaybackEvent {
    /// The segment it happens in.
    pub segment: usize,
    /// The tick of that segment's run.
    pub tick: u64,
    /// What happens, for the event list.
    pub label: String,
}

/// The replay being played and where the playback is.
#[derive(Resource, Debug, Clone)]
pub struct Playback {
    /// The replay being played.
    pub(crate) replay: Replay,
    /// The file it was read from (shown in the title and the panel).
    pub(crate) path: PathBuf,
    /// The segment being simulated.
    pub(crate) segment: usize,
    /// The run generation the current segment's run will have once its restart is done.
    pub(crate) awaiting: Option<u64>,
    /// Run ahead to this tick of the current segment.
    pub(crate) seek_to: Option<u64>,
    /// The points worth jumping to, in timeline order.
    pub(crate) events: Vec<PlaybackEvent>,
    /// Recorded samples the playback found bit-identical so far.
    pub(crate) matched: usize,
    /// The first difference from the recording, if there was one.
    pub(crate) divergence: Option<String>,
    /// What went wrong last (a segment that could not be built), shown in the panel.
    pub(crate) message: String,
    /// Whether the virtual clock ran before a seek paused it.
    pub(super) resume_after_seek: bool,
    /// The timeline position to go to once the first run is up (`--at`, or the recording's start).
    pub(super) start_at: Option<u64>,
    /// Where the user drags the timeline slider to (the seek happens on release).
    pub(super) scrub_s: Option<f64>,
}

/// How to reach a timeline position from where the run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeekPlan {
    /// The position is ahead in the run under way: run the physics on to this tick.
    RunAhead(u64),
    /// Restart this segment and run ahead to this tick: a run can only be reproduced from its
    /// start, so going back (or to another segment) starts the segment over.
    Restart(usize, u64),
}

impl Playback {
    /// Playback of `replay` from `at_s` seconds into its timeline.
    pub fn new(replay: Replay, path: PathBuf, at_s: f64) -> Self {
        let events = events_of(&replay);
        let dt = SimSettings::new(replay.segments[0].header.scene.clone()).dt_s();
        Self {
            replay,
            path,
            segment: 0,
            awaiting: Some(1),
            seek_to: None,
            events,
            matched: 0,
            divergence: None,
            message: String::new(),
            resume_after_seek: true,
            start_at: Some(ticks_in(at_s.max(0.0), dt)),
            scrub_s: None,
        }
    }

    /// The resources the simulation needs to play segment `k`.
    pub(crate) fn feed(&self, k: usize) -> (ReplayFeed, StopAtTick) {
        let seg = &self.replay.segments[k];
        (
            ReplayFeed {
                commands: seg.commands.clone(),
            },
            StopAtTick(Some(seg.end_tick())),
        )
    }

    /// Timeline position (ticks from the start of playback) of a tick in a segment.
    pub(crate) fn position(&self, segment: usize, tick: u64) -> u64 {
        let before: u64 = self.replay.segments[..segment]
            .iter()
            .map(|s| s.end_tick().saturating_sub(s.header.play_from_tick))
            .sum();
        before + tick.saturating_sub(self.replay.segments[segment].header.play_from_tick)
    }

    /// Whether a restart or a run-ahead is under way.
    pub(crate) fn seeking(&self) -> bool {
        self.awaiting.is_some() || self.seek_to.is_some()
    }

    /// The timeline position to show: where a seek is going, else where the run is.
    pub(crate) fn shown_position(&self, clock_tick: u64) -> u64 {
        let tick = if self.seeking() {
            self.seek_to.unwrap_or(0)
        } else {
            clock_tick
        };
        self.position(self.segment, tick)
    }

    /// The segment and tick at a timeline position; a segment's end is the next one's start.
    pub(crate) fn locate(&self, mut position: u64) -> (usize, u64) {
        let last = self.replay.segments.len() - 1;
        for (k, s) in self.replay.segments.iter().enumerate() {
            let len = s.end_tick().saturating_sub(s.header.play_from_tick);
            if position < len || k == last {
                return (k, s.header.play_from_tick + position.min(len));
            }
            position -= len;
        }
        unreachable!("a replay has at least one segment")
    }

    /// How to reach timeline `position` with the current run at `clock_tick`.
    pub(crate) fn plan_seek(&self, position: u64, clock_tick: u64) -> SeekPlan {
        let (k, tick) = self.locate(position);
        if k == self.segment && self.awaiting.is_none() && tick >= clock_tick {
            SeekPlan::RunAhead(tick)
        } else {
            SeekPlan::Restart(k, tick)
        }
    }
}

/// The timeline position (ticks) nearest to `s` seconds, at `dt_s` a tick.
pub fn ticks_in(s: f64, dt_s: f64) -> u64 {
    (s / dt_s).round() as u64
}

/// Segment starts, the recording's start, actuator switches, throttle-mode changes and changes
/// of the target speed.
fn events_of(replay: &Replay) -> Vec<PlaybackEvent> {
    let mut events = Vec::new();
    for (k, seg) in replay.segments.iter().enumerate() {
        let from = seg.header.play_from_tick;
        events.push(PlaybackEvent {
            segment: k,
            tick: from,
            label: if k == 0 && from > 0 {
                "recording started".to_string()
            } else {
                format!("segment {}: {}", k + 1, seg.header.cause.describe())
            },
        });
        for pair in seg.commands.windows(2) {
            let ((_, a), (tick, b)) = (pair[0], pair[1]);
            if tick < from {
                continue;
            }
            let mut push = |label: String| {
                events.push(PlaybackEvent {
                    segment: k,
                    tick,
                    label,
                })
            };
            for i in 0..2 {
                if (a.actuator_n[i] > 0.0) != (b.actuator_n[i] > 0.0) {
                    let on = if b.actuator_n[i] > 0.0 { "on" } else { "off" };
                    push(format!("actuator {} {on}", i + 1));
                }
            }
            if a.throttle.is_some() != b.throttle.is_some() {
                let mode = if b.throttle.is_some() { "on" } else { "off" };
                push(format!("throttle mode {mode}"));
            }
            if a.target_speed_kmh != b.target_speed_kmh {
                push(format!("target {:.0} km/h", b.target_speed_kmh));
            }
        }
    }
    events
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::{Segment, SegmentHeader};
    use crate::scene::Scene;
    use crate::sim::RunCause;
    use crate::vehicle::DriveCommand;

    fn segment(
        cause: RunCause,
        from: u64,
        end: u64,
        commands: Vec<(u64, DriveCommand)>,
    ) -> Segment {
        Segment {
            header: SegmentHeader {
                scene: Scene::default(),
                cause,
                play_from_tick: from,
                end_tick: Some(end),
            },
            commands,
            samples: Vec::new(),
        }
    }

    fn two_segments() -> Playback {
        let on = DriveCommand {
            actuator_n: [7200.0, 0.0],
            ..DriveCommand::default()
        };
        let replay = Replay {
            tool_version: "test".into(),
            sample_every_ticks: 20,
            segments: vec![
                segment(
                    RunCause::Start,
                    100,
                    300,
                    vec![
                        (0, DriveCommand::default()),
                        (50, on),
                        (150, DriveCommand::default()),
                    ],
                ),
                segment(
                    RunCause::Reset,
                    0,
                    400,
                    vec![(0, DriveCommand::default()), (10, on)],
                ),
            ],
            files: Default::default(),
        };
        Playback::new(replay, "x.tvdr".into(), 0.0)
    }

    #[test]
    fn the_timeline_runs_over_segments_from_the_recording_start() {
        let pb = two_segments();
        assert_eq!(pb.replay.total_ticks(), 200 + 400);
        assert_eq!(pb.locate(0), (0, 100));
        assert_eq!(pb.locate(199), (0, 299));
        // a segment's end is the next one's start
        assert_eq!(pb.locate(200), (1, 0));
        assert_eq!(pb.locate(600), (1, 400));
        assert_eq!(pb.locate(10_000), (1, 400));
        for p in [0, 57, 199, 200, 201, 600] {
            let (k, t) = pb.locate(p);
            assert_eq!(pb.position(k, t), p);
        }
    }

    #[test]
    fn a_seek_runs_ahead_in_the_run_under_way_and_restarts_otherwise() {
        let mut pb = two_segments();
        // the first run is not up yet: everything restarts
        assert_eq!(pb.plan_seek(50, 0), SeekPlan::Restart(0, 150));
        pb.awaiting = None;
        assert_eq!(pb.plan_seek(50, 120), SeekPlan::RunAhead(150));
        assert_eq!(pb.plan_seek(50, 150), SeekPlan::RunAhead(150));
        // back in the same run, or into the next segment
        assert_eq!(pb.plan_seek(10, 150), SeekPlan::Restart(0, 110));
        assert_eq!(pb.plan_seek(250, 150), SeekPlan::Restart(1, 50));
        assert_eq!(ticks_in(0.5, 0.005), 100);
    }

    #[test]
    fn events_mark_the_recording_start_resets_and_switches_after_it() {
        let pb = two_segments();
        let labels: Vec<_> = pb
            .events
            .iter()
            .map(|e| (e.segment, e.tick, e.label.as_str()))
            .collect();
        // the actuator going on at tick 50 was before the recording started: not an event
        assert_eq!(
            labels,
            [
                (0, 100, "recording started"),
                (0, 150, "actuator 1 off"),
                (1, 0, "segment 2: reset"),
                (1, 10, "actuator 1 on"),
            ]
        );
    }
}
