//! Recorded runs: a compact binary file holding everything re-simulation needs (the scene as it was
//! at the start, every change of the per-tick drive command, every file the scenes read) plus
//! state samples for verification.
//! [`ReplayPlugin`] records and feeds back inside sim's tick through sim's hook sets.

mod embedded;
mod format;
mod reader;
mod record;
mod upgrade;
mod verify;

pub use embedded::{FIRST_EMBEDDING_FORMAT, ReplayFiles, files_of};
pub use format::{
    FORMAT_VERSION, Replay, ReplayError, SAMPLE_FIELDS, SAMPLE_NAMES, SampleRecord, Segment,
    SegmentHeader,
};
pub use record::{Recording, ReplayFeed, ReplayPlugin, new_recording_path, sample_values};
pub use upgrade::{SampleChange, Upgrade, upgrade};
pub use verify::{
    SAMPLE_EVERY_S, first_bit_difference, first_divergence, record_scene, resimulate,
    resimulate_segment, sample_every_ticks,
};
