//! Recording a headless run, and re-simulating a replay to verify or export it: every segment of a
//! replay is a fresh run, so each is re-simulated in a fresh headless app, its car built from the
//! replay's embedded files (no path the replay names is opened; a replay from before format 5
//! reads them from disk once, before the first segment).

use super::embedded::ReplayFiles;
use super::format::{Replay, SAMPLE_NAMES, SampleRecord, Segment};
use super::record::{Recording, ReplayFeed, ReplayPlugin};
use crate::analysis::{RunResult, run_scene_from};
use crate::scene::{Disk, EmbeddedFiles, FileSource, Scene, scene_files};
use crate::sim::{CommandSource, SimClock, SimSettings, StopAtTick};

/// Verification samples every this many seconds of simulated time.
pub const SAMPLE_EVERY_S: f64 = 0.1;

/// Sample interval (ticks) for a scene's step.
pub fn sample_every_ticks(scene: &Scene) -> u64 {
    ((SAMPLE_EVERY_S / SimSettings::new(scene.clone()).dt_s()).round() as u64).max(1)
}

/// Runs a scene headless and returns its result with the replay of it. The scene's files are
/// read once, first: the car is built from those bytes and the replay embeds them.
pub fn record_scene(scene: &Scene) -> anyhow::Result<(RunResult, Replay)> {
    let every = sample_every_ticks(scene);
    let files = EmbeddedFiles::read(&scene_files(scene), &Disk)?;
    let (result, mut app) = run_scene_from(
        scene,
        &files,
        |_| {},
        |app| {
            app.add_plugins(ReplayPlugin)
                .insert_resource(Recording::new(every).with_files(files.clone()));
        },
    )?;
    let last_tick = app.world().resource::<SimClock>().tick;
    let rec = app
        .world_mut()
        .remove_resource::<Recording>()
        .expect("recorder");
    Ok((result, rec.to_replay(last_tick)))
}

/// Re-simulates one segment: its scene (its files from `files`) driven by its commands up to its
/// end, sampled the same way.
pub fn resimulate_segment(
    segment: &Segment,
    sample_every_ticks: u64,
    files: &dyn FileSource,
) -> anyhow::Result<(RunResult, Vec<SampleRecord>)> {
    let (result, mut app) = run_scene_from(
        &segment.header.scene,
        files,
        |_| {},
        |app| {
            app.add_plugins(ReplayPlugin)
                .insert_resource(CommandSource::Replay)
                .insert_resource(ReplayFeed {
                    commands: segment.commands.clone(),
                })
                .insert_resource(StopAtTick(segment.header.end_tick))
                .insert_resource(Recording::new(sample_every_ticks));
        },
    )?;
    let mut rec = app
        .world_mut()
        .remove_resource::<Recording>()
        .expect("recorder");
    let samples = rec.segments.pop().map(|s| s.samples).unwrap_or_default();
    Ok((result, samples))
}

/// Re-simulates every segment of a replay, its cars built from its embedded files ([`Replay::files`]);
/// a replay from before format 5 has its files read from disk once, first (an unreadable one is
/// the error, naming its role and path).
pub fn resimulate(replay: &Replay) -> anyhow::Result<Vec<(RunResult, Vec<SampleRecord>)>> {
    let from_disk;
    let files: &dyn FileSource = match &replay.files {
        ReplayFiles::Embedded(files) => files,
        ReplayFiles::OnDisk { .. } => {
            from_disk = EmbeddedFiles::read(&replay.file_refs(), &Disk)?;
            &from_disk
        }
    };
    replay
        .segments
        .iter()
        .map(|s| resimulate_segment(s, replay.sample_every_ticks, files))
        .collect()
}

/// The index of the first value whose bits differ (so -0.0 differs from 0.0, and a NaN from any
/// other NaN bit pattern): the one comparison behind "bit for bit".
pub fn first_bit_difference(recorded: &[f64], now: &[f64]) -> Option<usize> {
    recorded
        .iter()
        .zip(now)
        .position(|(a, b)| a.to_bits() != b.to_bits())
}

/// The first place the re-simulation differs from the recording, in words; `None` if bit-identical.
pub fn first_divergence(replay: &Replay, resimulated: &[Vec<SampleRecord>]) -> Option<String> {
    if resimulated.len() != replay.segments.len() {
        return Some(format!(
            "{} segments re-simulated for {} recorded",
            resimulated.len(),
            replay.segments.len()
        ));
    }
    let many = replay.segments.len() > 1;
    replay
        .segments
        .iter()
        .zip(resimulated)
        .enumerate()
        .find_map(|(k, (seg, new))| {
            segment_divergence(seg, new).map(|d| {
                if many {
                    format!("segment {} ({}): {d}", k + 1, seg.header.cause.describe())
                } else {
                    d
                }
            })
        })
}

fn segment_divergence(segment: &Segment, resimulated: &[SampleRecord]) -> Option<String> {
    let settings = SimSettings::new(segment.header.scene.clone());
    for (k, rec) in segment.samples.iter().enumerate() {
        let Some(new) = resimulated.get(k) else {
            return Some(format!(
                "the re-simulation ended at t = {:.3} s, before the recorded sample at t = {:.3} s",
                resimulated
                    .last()
                    .map_or(f64::NAN, |s| settings.time_at(s.tick)),
                settings.time_at(rec.tick)
            ));
        };
        let t = settings.time_at(rec.tick);
        if new.tick != rec.tick {
            return Some(format!(
                "sample {k}: recorded at tick {}, re-simulated at tick {}",
                rec.tick, new.tick
            ));
        }
        if let Some(i) = first_bit_difference(&rec.values, &new.values) {
            let (a, b) = (rec.values[i], new.values[i]);
            return Some(format!(
                "t = {t:.3} s: {} recorded {a:e}, re-simulated {b:e} (difference {:e})",
                SAMPLE_NAMES[i],
                b - a
            ));
        }
    }
    if resimulated.len() > segment.samples.len() {
        return Some(format!(
            "the re-simulation produced {} samples, the recording {}",
            resimulated.len(),
            segment.samples.len()
        ));
    }
    None
}
