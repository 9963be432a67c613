//! The replay file format (version 5), little-endian throughout:
//!
//! ```text
//! magic "TVDSIMRP" | format version u32 | header length u32 | header (JSON: tool version, sample
//! interval in ticks, per segment its full scene, what started it, the tick playback starts
//! at and the tick it ended, and the embedded files: role, path, SHA-256, length) | per embedded
//! file: length u64, bytes | per segment: command count u64, commands (tick u64, target km/h
//! f64, steer deg f64, actuator forces 2 x f64, flag byte u8 (bit 0: a throttle is given, bit 1:
//! the yaw controller is on, bit 2: a yaw-moment request follows, bit 3: a drive torque
//! follows) + throttle f64 [+ yaw moment N m f64 if bit 2] [+ drive torque N m f64 if bit 3]),
//! sample count u64, samples (tick u64 + 12 x f64) | CRC-32 of everything before it | end marker
//! "TVDSIMEN"
//! ```
//!
//! A drive is a list of segments: each starts a fresh run of its scene (the start, a reset, new
//! parameters or driveline from the UI, a loaded scene), so a drive with resets re-simulates as
//! one fresh run per segment. Commands are stored only when they change, so a long drive stays
//! small. Every file the scenes read (a .tir file) is embedded ([`super::embedded`]), so
//! re-simulation needs no file beside the replay. Version 1 files (one segment, header with a
//! single scene), version 2 files (the old driveline form), version 3 files (no yaw-moment request
//! or drive torque: every command record 49 bytes, only bits 0 and 1 of its flag byte read) and
//! version 4 files (no embedded files: [`ReplayFiles::OnDisk`]) are still read, and re-simulate
//! bit for bit.
//!
//! A file is accepted only whole: a wrong magic (foreign file), a newer version, a short read
//! anywhere (truncation), a bad checksum (corruption) or trailing bytes are each reported with the
//! byte offset.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::embedded::{
    FIRST_EMBEDDING_FORMAT, FileEntry, ReplayFiles, entries, missing_file, read_files, write_files,
};
use super::reader::Reader;
use crate::files::{Existing, write_atomic};
use crate::scene::Scene;
use crate::sim::RunCause;
use crate::vehicle::DriveCommand;

/// The first 8 bytes of every replay file.
pub const MAGIC: &[u8; 8] = b"TVDSIMRP";
/// The last 8 bytes of every complete replay file (after the CRC-32).
pub const END: &[u8; 8] = b"TVDSIMEN";
/// 5: the files the scenes read are embedded (the header's `files`, their bytes after it); 4: a
/// command may carry a yaw-moment request and a drive torque (`DriveCommand::yaw_moment_nm`,
/// `drive_torque_nm`: flag bits 2 and 3, each with its value after the throttle), so a build
/// that does not know them refuses the file instead of misreading its records; 3: the scene's
/// driveline in the tagged form (`kind` and that kind's fields); 1 and 2 hold the old form
/// (`kind`, `params`), converted on reading.
pub const FORMAT_VERSION: u32 = 5;
/// The smallest command record (no yaw moment, no drive torque), the only size before version 4.
const COMMAND_BYTES: usize = 8 + 4 * 8 + 1 + 8;
const SAMPLE_BYTES: usize = 8 + SAMPLE_FIELDS * 8;
/// Number of `f64` values in each verification sample (see [`SAMPLE_NAMES`]).
pub const SAMPLE_FIELDS: usize = 12;
/// Names of the sampled quantities, for divergence reports.
pub const SAMPLE_NAMES: [&str; SAMPLE_FIELDS] = [
    "x_m",
    "y_m",
    "heading_deg",
    "speed_kmh",
    "yaw_rate_degps",
    "fl_omega_radps",
    "fr_omega_radps",
    "rl_omega_radps",
    "rr_omega_radps",
    "actuator1_torque_nm",
    "actuator2_torque_nm",
    "drive_torque_nm",
];

/// One verification sample: the state after tick `tick`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleRecord {
    /// Physics tick the sample was taken after.
    pub tick: u64,
    /// The sampled quantities, in the order and units of [`SAMPLE_NAMES`].
    pub values: [f64; SAMPLE_FIELDS],
}

/// What the JSON header says about one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentHeader {
    /// The scene exactly as it was when the segment started (UI edits included).
    pub scene: Scene,
    /// What started the segment's run (start, reset, settings change, scene load).
    pub cause: RunCause,
    /// Where playback of this segment starts (a recording begun mid-drive keeps the drive from
    /// its start, since re-simulation needs it, and marks where the user pressed record).
    pub play_from_tick: u64,
    /// The last tick of the segment; `None`: until the scene's run ends by itself.
    pub end_tick: Option<u64>,
}

/// One fresh run of a scene within a replay.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The segment's scene, cause and tick range, as stored in the JSON header.
    pub header: SegmentHeader,
    /// (tick from which it holds, command), in tick order.
    pub commands: Vec<(u64, DriveCommand)>,
    /// Verification samples, one every `sample_every_ticks` ticks, in tick order.
    pub samples: Vec<SampleRecord>,
}

/// A whole replay in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Version of the tvdsim that recorded it (its `CARGO_PKG_VERSION`).
    pub tool_version: String,
    /// Interval between verification samples, in physics ticks.
    pub sample_every_ticks: u64,
    /// The drive's runs, in the order they were driven.
    pub segments: Vec<Segment>,
    /// The files the segments' scenes read: embedded, or (before format 5) on disk.
    pub files: ReplayFiles,
}

#[derive(Serialize, Deserialize)]
struct HeaderV2 {
    tool_version: String,
    sample_every_ticks: u64,
    segments: Vec<SegmentHeader>,
    /// Format 5 on (absent before: no file embedded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    files: Option<Vec<FileEntry>>,
}

#[derive(Deserialize)]
struct HeaderV1 {
    tool_version: String,
    scene: Scene,
    sample_every_ticks: u64,
}

/// What is wrong with a replay file, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayError {
    /// The file read or written.
    pub path: PathBuf,
    /// Byte offset in the file where the problem was found (0 for file-system errors).
    pub offset: usize,
    /// The problem in words.
    pub what: String,
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: byte {}: {}",
            self.path.display(),
            self.offset,
            self.what
        )
    }
}

impl std::error::Error for ReplayError {}

impl Replay {
    /// The whole file in the version-[`FORMAT_VERSION`] format, checksum and end marker included.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        let no_files = Default::default();
        let files = self.files.embedded().unwrap_or(&no_files);
        let header = HeaderV2 {
            tool_version: self.tool_version.clone(),
            sample_every_ticks: self.sample_every_ticks,
            segments: self.segments.iter().map(|s| s.header.clone()).collect(),
            files: Some(entries(files)),
        };
        let header = serde_json::to_vec(&header).expect("the header serialises");
        b.extend_from_slice(&(header.len() as u32).to_le_bytes());
        b.extend_from_slice(&header);
        write_files(&mut b, files);
        for seg in &self.segments {
            write_records(&mut b, &seg.commands, &seg.samples);
        }
        let crc = crc32fast::hash(&b);
        b.extend_from_slice(&crc.to_le_bytes());
        b.extend_from_slice(END);
        b
    }

    /// Writes atomically (a temporary file renamed into place), and never over an existing file.
    /// A replay that does not hold every file its scenes read is refused (it could not be
    /// re-simulated): one from before format 5 gets them with [`Self::embed_from_disk`].
    pub fn write_new(&self, path: &Path) -> Result<(), ReplayError> {
        let refuse = |what: String| ReplayError {
            path: path.to_path_buf(),
            offset: 0,
            what: format!("not written: {what}"),
        };
        let scenes = self.segments.iter().map(|s| &s.header.scene);
        match &self.files {
            ReplayFiles::Embedded(files) => {
                if let Some(what) = missing_file(files, scenes) {
                    return Err(refuse(what));
                }
            }
            ReplayFiles::OnDisk { .. } => {
                if let Some(f) = self.file_refs().first() {
                    return Err(refuse(format!(
                        "{} ({}) is not embedded (the replay is from before format \
                         {FIRST_EMBEDDING_FORMAT}); embed the files first",
                        f.role, f.path
                    )));
                }
            }
        }
        let bytes = self.to_bytes();
        write_atomic(path, Existing::Refuse, |w| w.write_all(&bytes)).map_err(|e| ReplayError {
            path: path.to_path_buf(),
            offset: 0,
            what: if e.kind() == std::io::ErrorKind::AlreadyExists {
                "exists already; a recording is never overwritten (choose another name)".into()
            } else {
                e.to_string()
            },
        })
    }

    /// Reads and checks a replay file; see [`Self::from_bytes`].
    pub fn read(path: &Path) -> Result<Self, ReplayError> {
        let bytes = std::fs::read(path).map_err(|e| ReplayError {
            path: path.to_path_buf(),
            offset: 0,
            what: e.to_string(),
        })?;
        Self::from_bytes(&bytes, path)
    }

    /// Parses a whole replay file (version 1 to [`FORMAT_VERSION`]); `path` is only named in
    /// errors. Any flaw
    /// (wrong magic, newer version, truncation, bad checksum, trailing bytes) is an error with its
    /// byte offset.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, ReplayError> {
        let mut r = Reader {
            bytes,
            pos: 0,
            path,
        };
        if r.take(8, "the file magic")? != MAGIC {
            return Err(r.error(0, "not a tvdsim replay (wrong magic bytes)".into()));
        }
        let version = r.u32("the format version")?;
        if version == 0 || version > FORMAT_VERSION {
            return Err(r.error(
                8,
                format!(
                    "format version {version} is not supported (this build reads versions 1 to {FORMAT_VERSION}{})",
                    if version > FORMAT_VERSION { "; the file is from a newer tvdsim" } else { "" }
                ),
            ));
        }
        // Check the frame (end marker, checksum) before trusting any length field.
        // Where the frame is broken, the embedded files are looked at first: a file cut inside
        // one, or a change of its bytes, is named.
        if bytes.len() < 8 + 4 + 4 + 8 + 8 + 4 + 8 || &bytes[bytes.len() - 8..] != END {
            let what = "the file is truncated (no end marker): it was not written completely";
            return Err(Self::damaged_file(bytes, path, version)
                .unwrap_or_else(|| r.error(bytes.len(), what.into())));
        }
        let body_end = bytes.len() - 12;
        let stored = u32::from_le_bytes(bytes[body_end..body_end + 4].try_into().expect("4 bytes"));
        if crc32fast::hash(&bytes[..body_end]) != stored {
            return Err(Self::damaged_file(bytes, path, version).unwrap_or_else(|| {
                r.error(body_end, "checksum mismatch: the file is corrupted".into())
            }));
        }
        let header_len = r.u32("the header length")? as usize;
        let header_at = r.pos;
        let header_bytes = r.take(header_len, "the header")?;
        let bad_header =
            |e: serde_json::Error| r.error(header_at, format!("the header is not valid: {e}"));
        // Formats 1 and 2 hold the old driveline form: converted in the JSON before it is read.
        // (Format 3 is read from the bytes: a JSON value would lose the order of the keys, and
        // the driveline's `kind` comes first.)
        let header = if version >= 3 {
            serde_json::from_slice(header_bytes).map_err(bad_header)?
        } else {
            Self::old_header(version, header_bytes).map_err(|e| r.error(header_at, e))?
        };
        if header.segments.is_empty() {
            return Err(r.error(
                header_at,
                "the header lists no segment: nothing to replay".into(),
            ));
        }
        if header.sample_every_ticks == 0 {
            return Err(r.error(
                header_at,
                "the header's sample_every_ticks is 0 (allowed: 1 or more ticks)".into(),
            ));
        }
        // A replay is a scene file someone else wrote, in other clothes: its scenes pass the
        // same validation as a scene file, so a crafted header (with a valid checksum) cannot
        // run what a scene file could not.
        for (k, seg) in header.segments.iter().enumerate() {
            crate::scene::validate_scene(&seg.scene).map_err(|e| {
                r.error(
                    header_at,
                    format!("the header's segment {k} has a scene that is not valid: {e}"),
                )
            })?;
        }
        let files = match &header.files {
            Some(entries) if version >= FIRST_EMBEDDING_FORMAT => {
                ReplayFiles::Embedded(read_files(&mut r, entries, header_at)?)
            }
            None if version < FIRST_EMBEDDING_FORMAT => ReplayFiles::OnDisk {
                format_version: version,
            },
            _ => {
                let what = if version < FIRST_EMBEDDING_FORMAT {
                    "has `files`, which only files of format"
                } else {
                    "has no `files`, which every file of format"
                };
                return Err(r.error(
                    header_at,
                    format!(
                        "the header {what} {FIRST_EMBEDDING_FORMAT} on has (this one says \
                         format {version})"
                    ),
                ));
            }
        };
        if let Some(what) = files
            .embedded()
            .and_then(|f| missing_file(f, header.segments.iter().map(|s| &s.scene)))
        {
            return Err(r.error(header_at, what));
        }
        let mut segments = Vec::with_capacity(header.segments.len().min(1024));
        for seg in header.segments {
            let (commands, samples) = r.records(version)?;
            segments.push(Segment {
                header: seg,
                commands,
                samples,
            });
        }
        if r.pos != body_end {
            return Err(r.error(r.pos, "unexpected bytes after the samples".into()));
        }
        Ok(Self {
            tool_version: header.tool_version,
            sample_every_ticks: header.sample_every_ticks,
            segments,
            files,
        })
    }

    /// A file whose frame is broken (cut, or its checksum wrong), read as far as its embedded
    /// files: the error naming one that is cut or whose bytes do not match their hash, if so.
    fn damaged_file(bytes: &[u8], path: &Path, version: u32) -> Option<ReplayError> {
        if version < FIRST_EMBEDDING_FORMAT {
            return None;
        }
        let mut r = Reader {
            bytes,
            pos: 12,
            path,
        };
        let header_len = r.u32("the header length").ok()? as usize;
        let header_at = r.pos;
        let header: HeaderV2 = serde_json::from_slice(r.take(header_len, "").ok()?).ok()?;
        read_files(&mut r, &header.files?, header_at).err()
    }

    /// The header of a format 1 or 2 file: the old driveline form made readable first (see
    /// `scene::upgrade_old_drivelines`), then a format 1 header made one segment.
    fn old_header(version: u32, bytes: &[u8]) -> Result<HeaderV2, String> {
        let bad = |e: String| format!("the header is not valid: {e}");
        let mut json: serde_json::Value =
            serde_json::from_slice(bytes).map_err(|e| bad(e.to_string()))?;
        let scenes: Vec<&mut serde_json::Value> = match json.get_mut("segments") {
            Some(serde_json::Value::Array(segs)) => segs
                .iter_mut()
                .filter_map(|seg| seg.get_mut("scene"))
                .collect(),
            _ => json.get_mut("scene").into_iter().collect(),
        };
        for scene in scenes {
            crate::scene::upgrade_old_drivelines(scene).map_err(bad)?;
        }
        Ok(if version == 1 {
            let v1: HeaderV1 = serde_json::from_value(json).map_err(|e| bad(e.to_string()))?;
            HeaderV2 {
                tool_version: v1.tool_version,
                sample_every_ticks: v1.sample_every_ticks,
                segments: vec![SegmentHeader {
                    scene: v1.scene,
                    cause: RunCause::Start,
                    play_from_tick: 0,
                    end_tick: None,
                }],
                files: None,
            }
        } else {
            serde_json::from_value(json).map_err(|e| bad(e.to_string()))?
        })
    }

    /// Playback length over all segments, in ticks from each segment's playback start.
    pub fn total_ticks(&self) -> u64 {
        self.segments
            .iter()
            .map(|s| s.end_tick().saturating_sub(s.header.play_from_tick))
            .sum()
    }
}

impl Segment {
    /// The last tick of the segment, from the header or else its last sample.
    pub fn end_tick(&self) -> u64 {
        self.header
            .end_tick
            .or_else(|| self.samples.last().map(|s| s.tick))
            .unwrap_or(0)
    }
}

/// Bit of the command's flag byte: a throttle follows (else the speed controller holds the target).
const FLAG_THROTTLE: u8 = 1;
/// Bit of the command's flag byte: the yaw-rate controller drives the actuators. Files written
/// before it existed have only 0 or 1 in the byte, so they read as off, unchanged.
const FLAG_YAW_CONTROL: u8 = 2;
/// Bit of the command's flag byte (version 4 on): a yaw-moment request follows the throttle.
const FLAG_YAW_MOMENT: u8 = 4;
/// Bit of the command's flag byte (version 4 on): a drive torque follows (after the yaw moment,
/// when there is one).
const FLAG_DRIVE_TORQUE: u8 = 8;
/// Every bit a version 4 flag byte may have; another is a file this build cannot read.
const FLAGS_V4: u8 = FLAG_THROTTLE | FLAG_YAW_CONTROL | FLAG_YAW_MOMENT | FLAG_DRIVE_TORQUE;

/// The command's flag byte: [`FLAG_THROTTLE`], [`FLAG_YAW_CONTROL`], [`FLAG_YAW_MOMENT`] and
/// [`FLAG_DRIVE_TORQUE`].
fn flag_byte(c: &DriveCommand) -> u8 {
    let mut flags = 0;
    if c.throttle.is_some() {
        flags |= FLAG_THROTTLE;
    }
    if c.yaw_control {
        flags |= FLAG_YAW_CONTROL;
    }
    if c.yaw_moment_nm.is_some() {
        flags |= FLAG_YAW_MOMENT;
    }
    if c.drive_torque_nm.is_some() {
        flags |= FLAG_DRIVE_TORQUE;
    }
    flags
}

fn write_records(b: &mut Vec<u8>, commands: &[(u64, DriveCommand)], samples: &[SampleRecord]) {
    b.extend_from_slice(&(commands.len() as u64).to_le_bytes());
    for (tick, c) in commands {
        b.extend_from_slice(&tick.to_le_bytes());
        for v in [
            c.target_speed_kmh,
            c.steer_deg,
            c.actuator_n[0],
            c.actuator_n[1],
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        b.push(flag_byte(c));
        b.extend_from_slice(&c.throttle.unwrap_or(0.0).to_le_bytes());
        for v in [c.yaw_moment_nm, c.drive_torque_nm].into_iter().flatten() {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    b.extend_from_slice(&(samples.len() as u64).to_le_bytes());
    for s in samples {
        b.extend_from_slice(&s.tick.to_le_bytes());
        for v in s.values {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
}

type Records = (Vec<(u64, DriveCommand)>, Vec<SampleRecord>);

impl Reader<'_> {
    /// One segment's commands and samples, in a file of format `version`.
    fn records(&mut self, version: u32) -> Result<Records, ReplayError> {
        let n = self.count("the command count", COMMAND_BYTES)?;
        let mut commands = Vec::with_capacity(n);
        for _ in 0..n {
            let tick = self.u64("a command tick")?;
            let [target_speed_kmh, steer_deg, a1, a2] = [0; 4].map(|_| self.f64("a command"));
            let flags_at = self.pos;
            let flags = self.take(1, "a throttle flag")?[0];
            let throttle = self.f64("a throttle")?;
            // Before version 4 a record is always 49 bytes and only bits 0 and 1 were written:
            // the byte is read exactly as those builds read it.
            let (yaw_moment_nm, drive_torque_nm) = if version >= 4 {
                if flags & !FLAGS_V4 != 0 {
                    return Err(self.error(
                        flags_at,
                        format!(
                            "command flag byte {flags:#04x} has unknown bits (allowed: bits 0 to                              3, {FLAGS_V4:#04x})"
                        ),
                    ));
                }
                let mut optional =
                    |bit: u8, what: &str| (flags & bit != 0).then(|| self.f64(what)).transpose();
                let moment = optional(FLAG_YAW_MOMENT, "a yaw-moment request")?;
                let torque = optional(FLAG_DRIVE_TORQUE, "a drive torque")?;
                (moment, torque)
            } else {
                (None, None)
            };
            commands.push((
                tick,
                DriveCommand {
                    target_speed_kmh: target_speed_kmh?,
                    steer_deg: steer_deg?,
                    actuator_n: [a1?, a2?],
                    throttle: (flags & FLAG_THROTTLE != 0).then_some(throttle),
                    yaw_control: flags & FLAG_YAW_CONTROL != 0,
                    yaw_moment_nm,
                    drive_torque_nm,
                },
            ));
        }
        let n = self.count("the sample count", SAMPLE_BYTES)?;
        let mut samples = Vec::with_capacity(n);
        for _ in 0..n {
            let tick = self.u64("a sample tick")?;
            let mut values = [0.0; SAMPLE_FIELDS];
            for v in &mut values {
                *v = self.f64("a sample value")?;
            }
            samples.push(SampleRecord { tick, values });
        }
        Ok((commands, samples))
    }
}
