//! The systems that drive the simulation through a replay: the first segment's feed, restarts
//! onto a segment, running the physics ahead to a seek target, the next segment at a segment's
//! end, the command source held at `Replay`, and every recorded sample compared bit for bit.

use std::time::{Duration, Instant};

use bevy::prelude::*;

use super::timeline::{Playback, SeekPlan};
use crate::replay::{SAMPLE_NAMES, first_bit_difference, sample_values};
use crate::sim::{
    CommandSource, Restart, RunGeneration, SimClock, SimSettings, SimStatus, Telemetry,
    build_car_with,
};

/// Wall time a frame may spend running the physics ahead while seeking.
const SEEK_BUDGET: Duration = Duration::from_millis(120);

/// The first run plays the first segment's commands and ends where its recording did.
pub(super) fn feed_first_segment(mut commands: Commands, pb: Res<Playback>) {
    let (feed, stop) = pb.feed(0);
    commands.insert_resource(feed);
    commands.insert_resource(stop);
    // Only the recording writes the command, from the first tick; each later segment's restart
    // names the replay as its source too.
    commands.insert_resource(CommandSource::Replay);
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
    let car = match build_car_with(&seg.header.scene, pb.replay.files.source()) {
        Ok(car) => car,
        Err(e) => {
            pb.message = format!("segment {}: {}", k + 1, crate::files::error_chain(&*e));
            return;
        }
    };
    restarts.write(
        Restart::new(seg.header.scene.clone(), car, seg.header.cause)
            .with_source(CommandSource::Replay),
    );
    let (feed, stop) = pb.feed(k);
    commands.insert_resource(feed);
    commands.insert_resource(stop);
    pb.segment = k;
    pb.awaiting = Some(generation.0 + 1);
    pb.seek_to = Some(tick).filter(|&t| t > 0);
}

/// Goes to a timeline position: ahead in the same run, or a restart of the segment.
pub(super) fn seek(
    pb: &mut Playback,
    position: u64,
    clock: &SimClock,
    generation: &RunGeneration,
    restarts: &mut MessageWriter<Restart>,
    commands: &mut Commands,
) {
    match pb.plan_seek(position, clock.tick) {
        SeekPlan::RunAhead(tick) => pb.seek_to = Some(tick),
        SeekPlan::Restart(k, tick) => start_segment(pb, k, tick, generation, restarts, commands),
    }
}

/// Once the awaited restart is done, goes to the start position (`--at`, or the recording's
/// start) if it has not been gone to yet.
pub(super) fn await_restart(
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
pub(super) fn report_on_exit(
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
pub(super) fn next_segment(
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
pub(super) fn run_ahead(world: &mut World) {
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
pub(super) fn compare_sample(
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
