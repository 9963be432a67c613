//! `tvdsim replay FILE`: plays a recording in the window by re-simulating it live (the recorded
//! commands fed to the same simulation), so the car, the lever diagram and the plots are the real
//! state at every tick. A timeline panel plays and pauses, scrubs, sets the speed (0.1x-10x) and
//! jumps to events; every recorded sample the playback passes is compared bit for bit.
//!
//! Scrubbing forward runs the physics ahead as fast as it goes (a time budget per frame keeps the
//! window responsive); scrubbing back restarts the segment and runs ahead to the spot, since a
//! run can only be reproduced from its start.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};

use crate::replay::Replay;
use crate::replay::{ReplayFeed, SAMPLE_NAMES, first_bit_difference, sample_values};
use crate::sim::build_car;
use crate::sim::{
    Restart, RunGeneration, SimClock, SimSettings, SimStatus, SimSystems, StopAtTick, Telemetry,
};

/// Wall time a frame may spend running the physics ahead while seeking.
const SEEK_BUDGET: Duration = Duration::from_millis(120);

/// A point on the timeline worth jumping to.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaybackEvent {
    pub segment: usize,
    pub tick: u64,
    pub label: String,
}

/// The replay being played and where the playback is.
#[derive(Resource, Debug)]
pub struct Playback {
    pub replay: Replay,
    pub path: PathBuf,
    /// The segment being simulated.
    pub segment: usize,
    /// The run generation the current segment's run will have once its restart is done.
    pub awaiting: Option<u64>,
    /// Run ahead to this tick of the current segment.
    pub seek_to: Option<u64>,
    pub events: Vec<PlaybackEvent>,
    /// Recorded samples the playback found bit-identical so far, and the first difference.
    pub matched: usize,
    pub divergence: Option<String>,
    pub message: String,
    /// Whether the virtual clock ran before a seek paused it.
    resume_after_seek: bool,
    /// The timeline position to go to once the first run is up (`--at`, or the recording's start).
    start_at: Option<u64>,
    /// Where the user drags the timeline slider to (the seek happens on release).
    scrub_s: Option<f64>,
}

impl Playback {
    /// Playback of `replay` from `at_s` seconds into its timeline.
    pub fn new(replay: Replay, path: PathBuf, at_s: f64) -> Self {
        let events = events_of(&replay);
        let mut pb = Self {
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
            start_at: None,
            scrub_s: None,
        };
        let dt = SimSettings::new(pb.replay.segments[0].header.scene.clone()).dt_s();
        pb.start_at = Some((at_s.max(0.0) / dt).round() as u64);
        pb
    }

    /// The resources the simulation needs to play segment `k`.
    pub fn feed(&self, k: usize) -> (ReplayFeed, StopAtTick) {
        let seg = &self.replay.segments[k];
        (
            ReplayFeed {
                commands: seg.commands.clone(),
            },
            StopAtTick(Some(seg.end_tick())),
        )
    }

    /// Timeline position (ticks from the start of playback) of a tick in a segment.
    pub fn position(&self, segment: usize, tick: u64) -> u64 {
        let before: u64 = self.replay.segments[..segment]
            .iter()
            .map(|s| s.end_tick().saturating_sub(s.header.play_from_tick))
            .sum();
        before + tick.saturating_sub(self.replay.segments[segment].header.play_from_tick)
    }

    /// Whether a restart or a run-ahead is under way.
    pub fn seeking(&self) -> bool {
        self.awaiting.is_some() || self.seek_to.is_some()
    }

    /// The timeline position to show: where a seek is going, else where the run is.
    pub fn shown_position(&self, clock_tick: u64) -> u64 {
        let tick = if self.seeking() {
            self.seek_to.unwrap_or(0)
        } else {
            clock_tick
        };
        self.position(self.segment, tick)
    }

    /// The segment and tick at a timeline position; a segment's end is the next one's start.
    pub fn locate(&self, mut position: u64) -> (usize, u64) {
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
}

/// Segment starts, the recording's start, actuator switches, throttle-mode changes and changes
/// of the target speed.
pub fn events_of(replay: &Replay) -> Vec<PlaybackEvent> {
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

pub fn plugin(app: &mut App) {
    let (feed, stop) = {
        let pb = app.world().resource::<Playback>();
        pb.feed(0)
    };
    app.insert_resource(feed)
        .insert_resource(stop)
        .insert_resource(crate::sim::CommandSource::Replay)
        .add_systems(FixedUpdate, compare_sample.in_set(SimSystems::Sampled))
        .add_systems(Update, (await_restart, next_segment, run_ahead).chain())
        .add_systems(EguiPrimaryContextPass, timeline_panel)
        .add_systems(Last, report_on_exit);
}

/// Restarts the simulation on segment `k`, then runs ahead to `tick`.
fn start_segment(
    pb: &mut Playback,
    k: usize,
    tick: u64,
    generation: &RunGeneration,
    restarts: &mut MessageWriter<Restart>,
    commands: &mut Commands,
) {
    let seg = &pb.replay.segments[k];
    let car = match build_car(&seg.header.scene) {
        Ok(car) => car,
        Err(e) => {
            pb.message = format!("segment {}: {e:#}", k + 1);
            return;
        }
    };
    restarts.write(Restart::new(
        seg.header.scene.clone(),
        car,
        seg.header.cause,
    ));
    let (feed, stop) = pb.feed(k);
    commands.insert_resource(feed);
    commands.insert_resource(stop);
    pb.segment = k;
    pb.awaiting = Some(generation.0 + 1);
    pb.seek_to = Some(tick).filter(|&t| t > 0);
}

/// Goes to a timeline position: ahead in the same run, or a restart of the segment.
fn seek(
    pb: &mut Playback,
    position: u64,
    clock: &SimClock,
    generation: &RunGeneration,
    restarts: &mut MessageWriter<Restart>,
    commands: &mut Commands,
) {
    let (k, tick) = pb.locate(position);
    if k == pb.segment && pb.awaiting.is_none() && tick >= clock.tick {
        pb.seek_to = Some(tick);
    } else {
        start_segment(pb, k, tick, generation, restarts, commands);
    }
}

fn await_restart(
    mut pb: ResMut<Playback>,
    generation: Res<RunGeneration>,
    clock: Res<SimClock>,
    mut restarts: MessageWriter<Restart>,
    mut commands: Commands,
) {
    if pb.awaiting.is_some_and(|g| generation.0 >= g) {
        pb.awaiting = None;
        if let Some(p) = pb.start_at.take() {
            seek(
                &mut pb,
                p,
                &clock,
                &generation,
                &mut restarts,
                &mut commands,
            );
        }
    }
}

/// One line on the way out: where playback was and whether it matched the recording.
fn report_on_exit(
    mut exits: MessageReader<AppExit>,
    pb: Res<Playback>,
    clock: Res<SimClock>,
    settings: Res<SimSettings>,
) {
    if exits.read().next().is_none() {
        return;
    }
    eprintln!(
        "playback: segment {}/{} at {:.2} s of {:.2} s, {} recorded samples matched, {}",
        pb.segment + 1,
        pb.replay.segments.len(),
        pb.shown_position(clock.tick) as f64 * settings.dt_s(),
        pb.replay.total_ticks() as f64 * settings.dt_s(),
        pb.matched,
        pb.divergence
            .as_deref()
            .map_or("no difference".to_string(), |d| format!("differs: {d}"))
    );
}

/// At the end of a segment the next one starts.
fn next_segment(
    mut pb: ResMut<Playback>,
    status: Res<SimStatus>,
    clock: Res<SimClock>,
    generation: Res<RunGeneration>,
    mut restarts: MessageWriter<Restart>,
    mut commands: Commands,
) {
    let k = pb.segment;
    if pb.awaiting.is_none()
        && status.finished
        && clock.tick >= pb.replay.segments[k].end_tick()
        && k + 1 < pb.replay.segments.len()
    {
        let from = pb.replay.segments[k + 1].header.play_from_tick;
        start_segment(
            &mut pb,
            k + 1,
            from,
            &generation,
            &mut restarts,
            &mut commands,
        );
    }
}

/// Runs physics ticks directly, within a wall-time budget, until the seek target is reached; the
/// virtual clock is held meanwhile so Bevy's own fixed loop adds nothing.
fn run_ahead(world: &mut World) {
    let target = {
        let pb = world.resource::<Playback>();
        match (pb.awaiting, pb.seek_to) {
            (None, Some(t)) => t,
            _ => return,
        }
    };
    {
        let paused = world.resource::<Time<Virtual>>().is_paused();
        let mut time = world.resource_mut::<Time<Virtual>>();
        if !paused {
            time.pause();
            world.resource_mut::<Playback>().resume_after_seek = true;
        }
    }
    let started = Instant::now();
    loop {
        let tick = world.resource::<SimClock>().tick;
        let finished = world.resource::<SimStatus>().finished;
        if tick >= target || finished {
            let mut pb = world.resource_mut::<Playback>();
            pb.seek_to = None;
            let resume = std::mem::take(&mut pb.resume_after_seek);
            if resume {
                world.resource_mut::<Time<Virtual>>().unpause();
            }
            return;
        }
        if started.elapsed() > SEEK_BUDGET {
            return;
        }
        world.run_schedule(bevy::app::FixedMain);
    }
}

/// Compares this tick's state with the recorded sample at the same tick, if there is one.
fn compare_sample(
    mut pb: ResMut<Playback>,
    clock: Res<SimClock>,
    telemetry: Res<Telemetry>,
    settings: Res<SimSettings>,
) {
    let seg = &pb.replay.segments[pb.segment];
    let Ok(i) = seg.samples.binary_search_by_key(&clock.tick, |s| s.tick) else {
        return;
    };
    let Some(latest) = &telemetry.latest else {
        return;
    };
    let recorded = seg.samples[i].values;
    let now = sample_values(latest);
    match first_bit_difference(&recorded, &now) {
        None => pb.matched += 1,
        Some(q) if pb.divergence.is_none() => {
            pb.divergence = Some(format!(
                "segment {}, t = {:.3} s: {} recorded {:e}, now {:e}",
                pb.segment + 1,
                settings.time_at(clock.tick),
                SAMPLE_NAMES[q],
                recorded[q],
                now[q]
            ));
        }
        Some(_) => {}
    }
}

#[allow(clippy::too_many_arguments)]
fn timeline_panel(
    mut contexts: EguiContexts,
    mut pb: ResMut<Playback>,
    clock: Res<SimClock>,
    settings: Res<SimSettings>,
    generation: Res<RunGeneration>,
    mut time: ResMut<Time<Virtual>>,
    mut restarts: MessageWriter<Restart>,
    mut commands: Commands,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let dt = settings.dt_s();
    let total = pb.replay.total_ticks();
    let here = pb.shown_position(clock.tick);
    let mut goto: Option<u64> = None;
    egui::Window::new("Replay")
        .anchor(egui::Align2::CENTER_BOTTOM, [280.0, -10.0])
        .default_width(620.0)
        .resizable(false)
        .show(ctx, |ui| {
            let seg = &pb.replay.segments[pb.segment];
            ui.label(format!(
                "{}   segment {}/{} ({}, {})",
                pb.path.display(),
                pb.segment + 1,
                pb.replay.segments.len(),
                seg.header.cause.describe(),
                seg.header.scene.driveline.kind().code()
            ));
            ui.horizontal(|ui| {
                let playing = !time.is_paused() || pb.resume_after_seek;
                if ui
                    .button(if playing { "Pause (P)" } else { "Play (P)" })
                    .clicked()
                {
                    if !playing && here >= total {
                        goto = Some(0);
                        time.unpause();
                    } else if playing {
                        time.pause();
                        pb.resume_after_seek = false;
                    } else {
                        time.unpause();
                    }
                }
                let mut speed = time.relative_speed_f64();
                if ui
                    .add(
                        egui::Slider::new(&mut speed, 0.1..=10.0)
                            .logarithmic(true)
                            .text("speed x"),
                    )
                    .changed()
                {
                    time.set_relative_speed_f64(speed);
                }
                if ui.button("|<").on_hover_text("back to the start").clicked() {
                    goto = Some(0);
                }
            });
            // Only the user moves the timeline: a seek on release of a drag, or on a click or
            // typed value; the value shown otherwise follows the playback.
            let shown = pb.scrub_s.unwrap_or(here as f64 * dt);
            let mut at_s = shown;
            ui.spacing_mut().slider_width = 500.0;
            let slider = ui.add(
                egui::Slider::new(&mut at_s, 0.0..=total as f64 * dt)
                    .text("s of replay")
                    .fixed_decimals(2)
                    .trailing_fill(true),
            );
            if slider.drag_stopped() {
                pb.scrub_s = None;
                goto = Some((at_s / dt).round() as u64);
            } else if slider.dragged() {
                pb.scrub_s = Some(at_s);
            } else if (at_s - shown).abs() > 0.5 * dt {
                goto = Some((at_s / dt).round() as u64);
            }
            ui.horizontal(|ui| {
                egui::ComboBox::from_id_salt("events")
                    .selected_text("jump to event")
                    .width(260.0)
                    .show_ui(ui, |ui| {
                        for e in &pb.events {
                            let p = pb.position(e.segment, e.tick);
                            if ui
                                .selectable_label(
                                    false,
                                    format!("{:8.2} s  {}", p as f64 * dt, e.label),
                                )
                                .clicked()
                            {
                                goto = Some(p);
                            }
                        }
                    });
                if pb.seeking() {
                    ui.label("seeking...");
                }
            });
            match &pb.divergence {
                None => ui.colored_label(
                    egui::Color32::from_rgb(90, 200, 90),
                    format!(
                        "re-simulation matches the recording bit for bit ({} samples so far)",
                        pb.matched
                    ),
                ),
                Some(d) => ui.colored_label(
                    egui::Color32::from_rgb(240, 90, 90),
                    format!("differs from the recording: {d}"),
                ),
            };
            if !pb.message.is_empty() {
                ui.colored_label(egui::Color32::YELLOW, &pb.message);
            }
        });
    if let Some(p) = goto {
        seek(
            &mut pb,
            p.min(total),
            &clock,
            &generation,
            &mut restarts,
            &mut commands,
        );
    }
    Ok(())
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
