//! Recording and feeding back drive commands inside the simulation plugin's tick: [`ReplayPlugin`]
//! joins sim's hook sets (it never reaches into sim's own systems).

use bevy::prelude::*;

use super::embedded::{ReplayFiles, files_of};
use super::format::{Replay, SAMPLE_FIELDS, SampleRecord, Segment, SegmentHeader};
use crate::scene::{Disk, EmbeddedFiles, Scene, scene_files};
use crate::sim::{CommandSource, RunCause, RunStarted, Sample, SimClock, SimSystems, Telemetry};
use crate::vehicle::DriveCommand;

/// Records while a [`Recording`] resource is present, and feeds recorded commands while a
/// [`ReplayFeed`] is present and the command source is [`CommandSource::Replay`].
pub struct ReplayPlugin;

impl Plugin for ReplayPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(
            PreUpdate,
            open_segment
                .in_set(SimSystems::RunStarted)
                .run_if(resource_exists::<Recording>),
        )
        .add_systems(
            FixedUpdate,
            (
                feed_command
                    .in_set(SimSystems::Command)
                    .run_if(resource_exists::<ReplayFeed>)
                    .run_if(resource_equals(CommandSource::Replay)),
                record_command
                    .in_set(SimSystems::CommandReady)
                    .run_if(resource_exists::<Recording>),
                record_sample
                    .in_set(SimSystems::Sampled)
                    .run_if(resource_exists::<Recording>),
            ),
        );
    }
}

/// Each run started opens a segment of the recording.
fn open_segment(mut started: MessageReader<RunStarted>, mut recording: ResMut<Recording>) {
    for run in started.read() {
        recording.begin_segment(run.scene.clone(), run.cause, run.previous_run_ticks);
    }
}

/// Present while runs are logged: per run (segment) every change of the command, and samples at
/// a lower rate. The simulation plugin's restart opens a new segment.
#[derive(Resource, Debug, Clone, Default)]
pub struct Recording {
    /// A state sample is kept every this many ticks.
    pub sample_every_ticks: u64,
    /// Finished segments, then the current one.
    pub segments: Vec<Segment>,
    /// Keep finished segments when a new one starts (recording a drive); otherwise only the
    /// current one is kept (the window's log while not recording, so it can start any time).
    pub keep_finished: bool,
    /// The files the segments' scenes read, each read once as its segment began (or handed in
    /// with [`Self::with_files`]); the replay embeds them.
    pub files: EmbeddedFiles,
}

impl Recording {
    /// An empty recording that keeps every segment, sampling every `sample_every_ticks` ticks.
    pub fn new(sample_every_ticks: u64) -> Self {
        Self {
            sample_every_ticks,
            segments: Vec::new(),
            keep_finished: true,
            files: EmbeddedFiles::default(),
        }
    }

    /// The recording with `files` held already: the bytes the run's car was built from, so the
    /// replay embeds exactly those (a file is read from disk only if it is not among them).
    pub fn with_files(mut self, files: EmbeddedFiles) -> Self {
        self.files = files;
        self
    }

    /// Closes the current segment after `last_tick` ticks and opens one for a fresh run.
    pub fn begin_segment(&mut self, scene: Scene, cause: RunCause, last_tick: u64) {
        if let Some(current) = self.segments.last_mut() {
            current.header.end_tick = Some(last_tick);
        }
        if !self.keep_finished {
            self.segments.clear();
            self.files.retain_referenced(&scene_files(&scene));
        }
        // Read as the run starts, when its car has just been built from the same files. One
        // that cannot be read stays out: the replay then refuses to be written, naming it.
        let _ = self.files.capture(&scene_files(&scene), &Disk);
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
        let mut files = self.files.clone();
        files.retain_referenced(&files_of(segments.iter().map(|s| &s.header.scene)));
        Replay {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            sample_every_ticks: self.sample_every_ticks,
            segments,
            files: ReplayFiles::Embedded(files),
        }
    }
}

/// Present while a replay drives the run: the recorded commands, fed at their ticks.
#[derive(Resource, Debug, Clone, Default)]
pub struct ReplayFeed {
    /// (tick, command) at every change, in tick order; each holds until the next.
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

fn feed_command(feed: Res<ReplayFeed>, clock: Res<SimClock>, mut command: ResMut<DriveCommand>) {
    if let Some(c) = command_at(&feed.commands, clock.tick) {
        *command = c;
    }
}

fn record_command(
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

fn record_sample(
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

/// A path in `dir` for a new recording that exists nowhere yet: `drive-YYYYMMDD-HHMMSS.tvdr`
/// (UTC), with `-2`, `-3`, ... appended when that name is taken.
pub fn new_recording_path(dir: &std::path::Path, now: std::time::SystemTime) -> std::path::PathBuf {
    let secs = now
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, m, d) = civil_from_days((secs / 86_400) as i64);
    let s = secs % 86_400;
    let stem = format!(
        "drive-{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        s / 3600,
        s / 60 % 60,
        s % 60
    );
    let mut path = dir.join(format!("{stem}.tvdr"));
    let mut n = 2;
    while path.exists() {
        path = dir.join(format!("{stem}-{n}.tvdr"));
        n += 1;
    }
    path
}

/// Calendar date of a day count since 1970-01-01 (H. Hinnant's `civil_from_days`).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recording_names_are_dated_and_never_taken() {
        // 2026-12-14 21:35:24 UTC
        let t = std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_797_284_124);
        let dir = tempfile::tempdir().unwrap();
        let first = new_recording_path(dir.path(), t);
        assert_eq!(first.file_name().unwrap(), "drive-20261214-213524.tvdr");
        std::fs::write(&first, b"x").unwrap();
        let second = new_recording_path(dir.path(), t);
        assert_eq!(second.file_name().unwrap(), "drive-20261214-213524-2.tvdr");
    }

    #[test]
    fn civil_dates_match_known_days() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
    }
}
