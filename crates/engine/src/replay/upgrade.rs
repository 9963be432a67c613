//! A recording carried across a deliberate change of the physics: re-simulated from its own scenes
//! and commands with this build, so it verifies again, while the original file is kept.
//!
//! A replay stores what re-simulation needs (scenes, every command change) plus samples of the
//! state that `tvdsim replay verify` compares bit for bit. A change of arithmetic (a closed-form
//! tire slope, another linear solve) moves the last bits of those samples: the recording's inputs
//! are still valid, only its samples are stale. Upgrading keeps the inputs, replaces the samples,
//! and says how far they moved, so the user sees whether the change was one of rounding.
//!
//! A replay from before format 5 names its files (a .tir) without carrying them: upgrading reads
//! them from disk once, re-simulates from those bytes and embeds them, so the new file needs
//! nothing beside it.

use super::format::{Replay, SAMPLE_NAMES, SampleRecord};
use super::verify::{first_divergence, resimulate};

/// The largest change of one sampled quantity between a recording and its re-simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleChange {
    /// The quantity's name (one of [`SAMPLE_NAMES`]).
    pub name: &'static str,
    /// Its largest absolute change, in the quantity's own unit.
    pub largest_abs: f64,
    /// That change relative to the quantity's largest magnitude in the recording (0 when the
    /// quantity is zero throughout).
    pub largest_rel: f64,
}

/// A re-simulated recording and what changed.
#[derive(Clone, Debug)]
pub struct Upgrade {
    /// The same tool-independent content (scenes, commands, segment ends, sample interval) with
    /// this build's samples and version.
    pub replay: Replay,
    /// Where the old samples first differ from the new, in words; `None` if they are identical
    /// (then there was nothing to upgrade).
    pub first_divergence: Option<String>,
    /// Per quantity, the largest change over the samples both have, largest relative change first.
    pub changes: Vec<SampleChange>,
    /// Samples recorded and re-simulated (they differ when a run now stops earlier or later).
    pub samples_old_new: (usize, usize),
    /// The files embedded now that the old replay did not embed (role and path).
    pub newly_embedded: Vec<crate::scene::FileRef>,
}

/// Re-simulates every segment of `replay` with this build's physics; see [`Upgrade`].
pub fn upgrade(replay: &Replay) -> anyhow::Result<Upgrade> {
    let mut embedded = replay.clone();
    embedded.embed_from_disk()?;
    let newly_embedded = match replay.files {
        super::ReplayFiles::OnDisk { .. } => replay.file_refs(),
        super::ReplayFiles::Embedded(_) => Vec::new(),
    };
    let new_samples: Vec<Vec<SampleRecord>> =
        resimulate(&embedded)?.into_iter().map(|(_, s)| s).collect();
    let first_divergence = first_divergence(replay, &new_samples);
    let changes = largest_changes(replay, &new_samples);
    let count = |s: &[Vec<SampleRecord>]| s.iter().map(Vec::len).sum::<usize>();
    let old_count: usize = replay.segments.iter().map(|s| s.samples.len()).sum();
    let new_count = count(&new_samples);
    let mut upgraded = embedded;
    upgraded.tool_version = env!("CARGO_PKG_VERSION").to_string();
    for (seg, samples) in upgraded.segments.iter_mut().zip(new_samples) {
        seg.samples = samples;
    }
    Ok(Upgrade {
        replay: upgraded,
        first_divergence,
        changes,
        samples_old_new: (old_count, new_count),
        newly_embedded,
    })
}

/// The largest change of every quantity over the samples at the same tick in both.
fn largest_changes(replay: &Replay, new_samples: &[Vec<SampleRecord>]) -> Vec<SampleChange> {
    let mut abs = [0.0_f64; SAMPLE_NAMES.len()];
    let mut magnitude = [0.0_f64; SAMPLE_NAMES.len()];
    for (seg, new) in replay.segments.iter().zip(new_samples) {
        for (old, new) in seg
            .samples
            .iter()
            .zip(new)
            .filter(|(o, n)| o.tick == n.tick)
        {
            for (i, (a, b)) in old.values.iter().zip(&new.values).enumerate() {
                magnitude[i] = magnitude[i].max(a.abs());
                // A NaN on either side counts as an infinite change, never as none.
                let d = (b - a).abs();
                abs[i] = abs[i].max(if d.is_nan() && a.to_bits() != b.to_bits() {
                    f64::INFINITY
                } else if d.is_nan() {
                    0.0
                } else {
                    d
                });
            }
        }
    }
    let mut changes: Vec<SampleChange> = SAMPLE_NAMES
        .iter()
        .enumerate()
        .filter(|&(i, _)| abs[i] > 0.0)
        .map(|(i, &name)| SampleChange {
            name,
            largest_abs: abs[i],
            largest_rel: if magnitude[i] > 0.0 {
                abs[i] / magnitude[i]
            } else {
                0.0
            },
        })
        .collect();
    changes.sort_by(|a, b| b.largest_rel.total_cmp(&a.largest_rel));
    changes
}
