//! The file: schemas and channels registered once, every sample's messages at its log time, the
//! metadata, and the summary section (chunk and message indexes, statistics) that lets a reader
//! seek. Written into memory and returned whole, so the caller writes it atomically.
//!
//! Log time is simulation time: nanoseconds since the run's start (the car at rest, scene time
//! `-launch_s`), so the file's time range is the run's and a sample's scene time is
//! `start_time_s + log_time / 1e9`. Publish time equals log time.
//!
//! Chunks of 1 MiB (the `mcap` crate's default), LZ4-compressed: MCAP's two codecs are Zstd and
//! LZ4, both C libraries; LZ4's builds in a seventh of Zstd's time, and every MCAP reader
//! (Foxglove, Lichtblick, Rerun, the Python and C++ libraries) reads both.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Cursor;

use foxglove::Encode;
use foxglove::schemas::{FrameTransforms, SceneUpdate, Timestamp};

use super::entities::{static_entities, tick_entities};
use super::frames::{frame_transforms, spin_angles_rad};
use super::input::{CORNERS, McapRun};
use super::metadata::metadata_records;
use super::plots::{
    ActuatorState, BodyState, CommandState, ShaftState, WheelState, YawControlState, topic_segment,
};

/// The frame tree's topic.
pub const TF_TOPIC: &str = "/tf";
/// The 3-D scene's topic.
pub const SCENE_TOPIC: &str = "/scene";

/// Why an export failed: the run's data cannot be placed in time, or the MCAP library refused.
#[derive(Debug, thiserror::Error)]
pub enum McapError {
    /// There is nothing to export.
    #[error("the run has no samples to export")]
    NoSamples,
    /// A sample's time is not finite, lies before the run's start or before the sample ahead of it.
    #[error(
        "sample {index} has scene time {t_s} s, which is not a finite time at or after the run's \
         start ({start_s} s) and the sample before it"
    )]
    BadTime {
        /// The sample's index.
        index: usize,
        /// Its scene time (s).
        t_s: f64,
        /// The run's start (s).
        start_s: f64,
    },
    /// A sample does not carry one speed per shaft name.
    #[error("sample {index} has {found} shaft speeds for {expected} shaft names")]
    ShaftCount {
        /// The sample's index.
        index: usize,
        /// Speeds it carries.
        found: usize,
        /// Shaft names.
        expected: usize,
    },
    /// A message did not encode.
    #[error("encoding a message on {topic}: {what}")]
    Encode {
        /// The topic.
        topic: String,
        /// The encoder's error.
        what: String,
    },
    /// The MCAP library refused.
    #[error("writing MCAP: {0}")]
    Mcap(#[from] ::mcap::McapError),
}

/// What was written, for the caller's message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct McapStats {
    /// Every channel's topic, in the order registered.
    pub topics: Vec<String>,
    /// Messages written.
    pub messages: u64,
    /// First and last log time (ns since the run's start).
    pub time_range_ns: (u64, u64),
}

/// One registered channel: its id, topic and the message sequence so far.
struct Channel {
    id: u16,
    topic: String,
    sequence: u32,
}

/// The MCAP writer with the channels of one run.
struct Out {
    writer: ::mcap::Writer<Cursor<Vec<u8>>>,
    topics: Vec<String>,
    used: BTreeSet<String>,
    buf: Vec<u8>,
    messages: u64,
}

impl Out {
    /// Registers `T`'s schema (once per type; the library coalesces equal schemas) and a channel
    /// on `topic` (made unique with a `_2`, `_3`... should two names meet).
    fn channel<T: Encode>(&mut self, topic: &str) -> Result<Channel, McapError> {
        let mut name = topic.to_string();
        let mut n = 2;
        while !self.used.insert(name.clone()) {
            name = format!("{topic}_{n}");
            n += 1;
        }
        let schema = T::get_schema().ok_or_else(|| McapError::Encode {
            topic: name.clone(),
            what: "the message type has no schema".into(),
        })?;
        let schema_id = self
            .writer
            .add_schema(&schema.name, &schema.encoding, &schema.data)?;
        let id = self.writer.add_channel(
            schema_id,
            &name,
            &T::get_message_encoding(),
            &BTreeMap::new(),
        )?;
        self.topics.push(name.clone());
        Ok(Channel {
            id,
            topic: name,
            sequence: 0,
        })
    }

    /// Writes `msg` on `ch` at `log_time_ns`.
    fn write<T: Encode>(
        &mut self,
        ch: &mut Channel,
        msg: &T,
        log_time_ns: u64,
    ) -> Result<(), McapError> {
        self.buf.clear();
        msg.encode(&mut self.buf).map_err(|e| McapError::Encode {
            topic: ch.topic.clone(),
            what: e.to_string(),
        })?;
        ch.sequence = ch.sequence.wrapping_add(1);
        self.writer.write_to_known_channel(
            &::mcap::records::MessageHeader {
                channel_id: ch.id,
                sequence: ch.sequence,
                log_time: log_time_ns,
                publish_time: log_time_ns,
            },
            &self.buf,
        )?;
        self.messages += 1;
        Ok(())
    }
}

/// Every sample's log time (ns since the run's start), checked: finite, not before the start,
/// never going back.
fn log_times_ns(run: &McapRun) -> Result<Vec<u64>, McapError> {
    let mut out = Vec::with_capacity(run.ticks.len());
    let mut last = 0u64;
    for (index, t) in run.ticks.iter().enumerate() {
        let since_start_s = t.body.t_s - run.start_time_s;
        let bad = || McapError::BadTime {
            index,
            t_s: t.body.t_s,
            start_s: run.start_time_s,
        };
        // u32 seconds bound the Timestamps (136 years); far beyond any run, and refused.
        if !(since_start_s.is_finite() && (0.0..4.0e9).contains(&since_start_s)) {
            return Err(bad());
        }
        let ns = (since_start_s * 1e9).round() as u64;
        if ns < last {
            return Err(bad());
        }
        last = ns;
        out.push(ns);
    }
    Ok(out)
}

fn stamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

/// The whole run as MCAP bytes: the frame tree (`/tf`), the 3-D scene (`/scene`), the plot topics
/// (`/body`, `/command`, `/wheel/<corner>`, `/actuator/<name>`, `/shaft/<name>`, `/yaw_control`),
/// one message per sample on each, and the metadata records `scene`, `summary`, `tvdsim` and `files`.
pub fn encode_mcap(run: &McapRun) -> Result<(Vec<u8>, McapStats), McapError> {
    if run.ticks.is_empty() {
        return Err(McapError::NoSamples);
    }
    let times = log_times_ns(run)?;
    for (index, t) in run.ticks.iter().enumerate() {
        if t.shafts_radps.len() != run.shaft_names.len() {
            return Err(McapError::ShaftCount {
                index,
                found: t.shafts_radps.len(),
                expected: run.shaft_names.len(),
            });
        }
    }
    let options = ::mcap::WriteOptions::new()
        .compression(Some(::mcap::Compression::Lz4))
        .library(format!("tvdsim {}", env!("CARGO_PKG_VERSION")));
    let mut out = Out {
        writer: options.create(Cursor::new(Vec::new()))?,
        topics: Vec::new(),
        used: BTreeSet::new(),
        buf: Vec::new(),
        messages: 0,
    };
    let mut tf = out.channel::<FrameTransforms>(TF_TOPIC)?;
    let mut scene = out.channel::<SceneUpdate>(SCENE_TOPIC)?;
    let mut body = out.channel::<BodyState>("/body")?;
    let mut command = out.channel::<CommandState>("/command")?;
    let mut wheels = Vec::new();
    for c in CORNERS {
        wheels.push(out.channel::<WheelState>(&format!("/wheel/{c}"))?);
    }
    let mut actuators = Vec::new();
    for a in run.actuator_names {
        actuators.push(out.channel::<ActuatorState>(&format!("/actuator/{}", topic_segment(a)))?);
    }
    let mut shafts = Vec::new();
    for s in run.shaft_names {
        shafts.push(out.channel::<ShaftState>(&format!("/shaft/{}", topic_segment(s)))?);
    }
    let mut yaw = out.channel::<YawControlState>("/yaw_control")?;

    let spins = spin_angles_rad(run.ticks);
    for (i, t) in run.ticks.iter().enumerate() {
        let ns = times[i];
        let st = stamp(ns);
        out.write(&mut tf, &frame_transforms(&run.car, t, spins[i], st), ns)?;
        if i == 0 {
            out.write(&mut scene, &static_entities(&run.car, run.ticks, st), ns)?;
        }
        out.write(&mut scene, &tick_entities(run.ticks, i, st), ns)?;
        out.write(&mut body, &t.body, ns)?;
        out.write(&mut command, &t.command, ns)?;
        for (ch, w) in wheels.iter_mut().zip(&t.wheels) {
            out.write(ch, w, ns)?;
        }
        for (ch, a) in actuators.iter_mut().zip(&t.actuators) {
            out.write(ch, a, ns)?;
        }
        for (ch, &speed_radps) in shafts.iter_mut().zip(&t.shafts_radps) {
            out.write(ch, &ShaftState { speed_radps }, ns)?;
        }
        out.write(&mut yaw, &t.yaw_control, ns)?;
    }
    for record in metadata_records(run) {
        out.writer.write_metadata(&record)?;
    }
    out.writer.finish()?;
    let stats = McapStats {
        topics: out.topics,
        messages: out.messages,
        time_range_ns: (times[0], times[times.len() - 1]),
    };
    Ok((out.writer.into_inner().into_inner(), stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::mcap::{CarShape, Tick};

    fn tick(t_s: f64, shafts: usize) -> Tick {
        Tick {
            body: BodyState {
                t_s,
                ..Default::default()
            },
            command: CommandState::default(),
            wheels: [WheelState::default(); 4],
            wheel_steer_deg: [0.0; 4],
            actuators: [ActuatorState::default(); 2],
            shafts_radps: vec![0.0; shafts],
            yaw_control: YawControlState::default(),
        }
    }

    fn run<'a>(ticks: &'a [Tick], names: &'a [String], actuators: &'a [String; 2]) -> McapRun<'a> {
        McapRun {
            scene_name: "t",
            scene_ron: "Scene()",
            summary_json: "{}",
            files: &[],
            start_time_s: -1.0,
            car: CarShape {
                wheel_centres_m: [
                    [1.0, 0.9, -0.2],
                    [1.0, -0.9, -0.2],
                    [-1.0, 0.9, -0.2],
                    [-1.0, -0.9, -0.2],
                ],
                wheel_radius_m: 0.31,
                wheel_width_m: 0.22,
                body_centre_m: [0.0; 3],
                body_half_extents_m: [2.0, 0.8, 0.5],
                cg_height_m: 0.55,
            },
            shaft_names: names,
            actuator_names: actuators,
            ticks,
        }
    }

    #[test]
    fn times_before_the_start_backwards_or_not_finite_are_refused_naming_the_sample() {
        let names = vec!["a".to_string()];
        let act = ["B1".to_string(), "B2".to_string()];
        for bad in [-1.5, f64::NAN, f64::INFINITY] {
            let ticks = [tick(0.0, 1), tick(bad, 1)];
            let e = encode_mcap(&run(&ticks, &names, &act)).unwrap_err();
            assert!(
                matches!(e, McapError::BadTime { index: 1, .. }),
                "{bad}: {e}"
            );
        }
        let ticks = [tick(0.5, 1), tick(0.4, 1)];
        let e = encode_mcap(&run(&ticks, &names, &act)).unwrap_err();
        assert!(e.to_string().contains("sample 1"), "{e}");
        assert!(matches!(
            encode_mcap(&run(&[], &names, &act)),
            Err(McapError::NoSamples)
        ));
        let ticks = [tick(0.0, 2)];
        let e = encode_mcap(&run(&ticks, &names, &act)).unwrap_err();
        assert!(
            matches!(
                e,
                McapError::ShaftCount {
                    found: 2,
                    expected: 1,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn log_time_is_nanoseconds_since_the_runs_start() {
        let names = vec!["a".to_string()];
        let act = ["B1".to_string(), "B1".to_string()];
        let ticks = [tick(-0.99, 1), tick(0.25, 1)];
        let (bytes, stats) = encode_mcap(&run(&ticks, &names, &act)).unwrap();
        assert_eq!(stats.time_range_ns, (10_000_000, 1_250_000_000));
        assert!(bytes.starts_with(b"\x89MCAP0\r\n"));
        // Two actuators of one name still get a topic each.
        assert!(stats.topics.contains(&"/actuator/B1".to_string()));
        assert!(stats.topics.contains(&"/actuator/B1_2".to_string()));
    }
}
