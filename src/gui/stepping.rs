//! Keeps the simulation at real time (times the time scale) whatever the frame rate, within a
//! wall-time budget of physics per frame, and reports how the window kept up.
//!
//! Bevy's fixed loop runs as many physics ticks per frame as the virtual clock advanced. A slow
//! frame (software rendering draws 1-2 a second) therefore makes the next frame catch up, so the
//! simulation never falls behind because of the UI; but a very long frame at a 10x time scale
//! would ask for thousands of ticks at once and freeze the window. So the clock may advance at
//! most as far as [`PHYSICS_BUDGET`] of physics can simulate, from the measured cost of a tick:
//! beyond that the simulation runs slower than asked (shown in the HUD) instead of stalling the UI.

use std::time::{Duration, Instant};

use bevy::app::{FixedFirst, FixedLast};
use bevy::prelude::*;

use crate::sim::{SimClock, SimSettings};

/// Wall time of physics a frame may spend.
pub const PHYSICS_BUDGET: Duration = Duration::from_millis(60);
/// Frames kept for the exit report.
const REPORTED_FRAMES: usize = 10_000;
/// The clock never advances less than this per frame, so the simulation cannot stop.
const MIN_ADVANCE: Duration = Duration::from_millis(50);
/// Nor more than this: beyond it a frame was a hiccup (a pipeline compile), not a rate.
const MAX_ADVANCE: Duration = Duration::from_secs(2);

/// How the physics kept up with the window.
#[derive(Resource, Debug, Default)]
pub struct PhysicsTiming {
    tick_started: Option<Instant>,
    this_frame: Duration,
    /// Smoothed wall time of one tick (s).
    pub tick_cost_s: f64,
    /// Physics wall time of the last frame (s).
    pub last_frame_physics_s: f64,
    /// Whether the last frame's clock advance was cut to the budget.
    pub budget_limited: bool,
    /// The last [`REPORTED_FRAMES`] frames (a long session must not grow without bound).
    frames: std::collections::VecDeque<FrameRecord>,
    sim_start: Option<(Instant, u64)>,
    /// Process CPU seconds and frames recorded when the report's frames start.
    cpu_start: Option<(f64, u64)>,
    /// Frames recorded since the simulation started (the report keeps only the last ones).
    frames_total: u64,
}

/// The process's CPU seconds so far (user + system, all threads: the software renderer's too),
/// from /proc/self/stat; `None` where there is no /proc. On a shared machine the CPU time a frame
/// takes is a steadier measure of its work than its wall time.
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // fields after the command name (which may hold spaces) in parentheses; utime and stime
    // are the 14th and 15th fields, in clock ticks of (on Linux, always) 1/100 s
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
    Some((ticks(11)? + ticks(12)?) / 100.0)
}

#[derive(Debug, Clone, Copy)]
struct FrameRecord {
    frame_s: f64,
    physics_s: f64,
}

/// The physics budget per frame and the timing report on exit.
pub fn plugin(app: &mut App) {
    app.init_resource::<PhysicsTiming>()
        .add_systems(FixedFirst, tick_start)
        .add_systems(FixedLast, tick_end)
        .add_systems(Last, (end_frame, report_on_exit).chain());
}

fn tick_start(mut timing: ResMut<PhysicsTiming>) {
    timing.tick_started = Some(Instant::now());
}

fn tick_end(mut timing: ResMut<PhysicsTiming>) {
    if let Some(t0) = timing.tick_started.take() {
        let cost = t0.elapsed();
        timing.this_frame += cost;
        let c = cost.as_secs_f64();
        timing.tick_cost_s = if timing.tick_cost_s == 0.0 {
            c
        } else {
            0.95 * timing.tick_cost_s + 0.05 * c
        };
    }
}

/// How far the virtual clock may advance in one frame (real time, before the time scale).
pub fn max_advance(tick_cost_s: f64, dt_s: f64, time_scale: f64) -> Duration {
    if tick_cost_s <= 0.0 || time_scale <= 0.0 {
        return MAX_ADVANCE;
    }
    let ticks = PHYSICS_BUDGET.as_secs_f64() / tick_cost_s;
    Duration::from_secs_f64(ticks * dt_s / time_scale).clamp(MIN_ADVANCE, MAX_ADVANCE)
}

fn end_frame(
    mut timing: ResMut<PhysicsTiming>,
    mut virtual_time: ResMut<Time<Virtual>>,
    real: Res<Time<Real>>,
    settings: Res<SimSettings>,
    clock: Res<SimClock>,
) {
    let limit = virtual_time.max_delta();
    timing.budget_limited = !virtual_time.is_paused() && real.delta() > limit;
    timing.last_frame_physics_s = timing.this_frame.as_secs_f64();
    let record = FrameRecord {
        frame_s: real.delta_secs_f64(),
        physics_s: timing.last_frame_physics_s,
    };
    if clock.tick > 0 {
        if timing.frames.len() == REPORTED_FRAMES {
            timing.frames.pop_front();
        }
        timing.frames.push_back(record);
        timing.sim_start.get_or_insert((Instant::now(), clock.tick));
        // from the second frame on, as the report's rates (the first compiles pipelines)
        timing.frames_total += 1;
        if timing.frames_total == 2 && timing.cpu_start.is_none() {
            timing.cpu_start = process_cpu_s().map(|c| (c, 2));
        }
    }
    timing.this_frame = Duration::ZERO;
    let next = max_advance(
        timing.tick_cost_s,
        settings.dt_s(),
        virtual_time.relative_speed_f64(),
    );
    virtual_time.set_max_delta(next);
}

/// One line when the window closes: frame times, physics per frame, and the real-time factor.
fn report_on_exit(
    mut exits: MessageReader<AppExit>,
    timing: Res<PhysicsTiming>,
    settings: Res<SimSettings>,
    clock: Res<SimClock>,
) {
    if exits.read().next().is_none() || timing.frames.len() < 2 {
        return;
    }
    // the first frame compiles pipelines: leave it out of the rates
    let frames: Vec<FrameRecord> = timing.frames.iter().skip(1).copied().collect();
    let mut frame_ms: Vec<f64> = frames.iter().map(|f| f.frame_s * 1e3).collect();
    frame_ms.sort_by(f64::total_cmp);
    let mean = frame_ms.iter().sum::<f64>() / frame_ms.len() as f64;
    let p95 = frame_ms[((frame_ms.len() as f64 * 0.95) as usize).min(frame_ms.len() - 1)];
    let physics_ms: Vec<f64> = frames.iter().map(|f| f.physics_s * 1e3).collect();
    let physics_mean = physics_ms.iter().sum::<f64>() / physics_ms.len() as f64;
    let physics_max = physics_ms.iter().copied().fold(0.0, f64::max);
    let rtf = timing.sim_start.map_or(0.0, |(t0, tick0)| {
        (clock.tick.saturating_sub(tick0)) as f64 * settings.dt_s() / t0.elapsed().as_secs_f64()
    });
    eprintln!(
        "window: {} frames, frame time mean {mean:.0} ms, p95 {p95:.0} ms; physics {physics_mean:.1} ms per frame (max {physics_max:.1}), {:.0} us per tick; simulated x{rtf:.2} real time",
        frames.len(),
        timing.tick_cost_s * 1e6
    );
    if let (Some((c0, n0)), Some(c1)) = (timing.cpu_start, process_cpu_s())
        && timing.frames_total > n0
    {
        let n = timing.frames_total - n0;
        eprintln!(
            "cpu: {:.0} ms per frame over {n} frames (process user + system time)",
            (c1 - c0) * 1e3 / n as f64
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_advance_fits_the_physics_budget() {
        // 0.2 ms a tick at 5 ms steps: 300 ticks in the 60 ms budget = 1.5 s of simulation
        let a = max_advance(2e-4, 0.005, 1.0).as_secs_f64();
        assert!((a - 1.5).abs() < 1e-9, "{a}");
        // at 10x the same budget covers a tenth of the real time
        let a = max_advance(2e-4, 0.005, 10.0).as_secs_f64();
        assert!((a - 0.15).abs() < 1e-9, "{a}");
        // cheap ticks: capped; costly ones: never below the floor
        assert_eq!(max_advance(1e-7, 0.005, 1.0), MAX_ADVANCE);
        assert_eq!(max_advance(1.0, 0.005, 1.0), MIN_ADVANCE);
        assert_eq!(max_advance(0.0, 0.005, 1.0), MAX_ADVANCE);
    }
}
