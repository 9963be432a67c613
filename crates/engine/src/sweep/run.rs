//! Running a shard of a sweep on all cores, chunk by chunk, each finished chunk written to the
//! sweep folder before the next starts.

use rayon::prelude::*;

use super::point::SweepPoint;
use super::shard::Shard;
use super::store::SweepDir;
use super::table::ResultRow;

/// Points run as the cars of one app ([`crate::analysis::run_scenes`]), one such batch per worker
/// thread at a time, so the batch shares Bevy's and rapier's per-tick cost between its cars.
const BATCH_SIZE: usize = crate::sim::BATCH_CARS;

/// What one invocation did.
#[derive(Debug, Clone)]
pub struct ShardRun {
    /// Every row of this shard now in the folder (resumed ones and new ones).
    pub rows: Vec<ResultRow>,
    /// How many points were already there (resumed) and not run again.
    pub resumed: usize,
    /// How many points ran now.
    pub ran: usize,
}

impl ShardRun {
    /// Simulated seconds per wall-clock second of one core, over the points that ran now.
    pub fn real_time_factor_per_core(&self, new_rows: &[ResultRow]) -> Option<f64> {
        let (sim, wall) = new_rows
            .iter()
            .fold((0.0, 0.0), |(s, w), r| (s + r.simulated_s, w + r.wall_s));
        (wall > 0.0).then(|| sim / wall)
    }
}

/// Runs this shard's points that the folder does not hold yet (all of them unless `resume`),
/// writing each chunk's rows as a part file when the chunk ends; `progress(done, total)` after
/// each chunk, counting resumed points as done.
pub fn run_shard(
    points: &[SweepPoint],
    shard: Shard,
    dir: &SweepDir,
    resume: bool,
    mut progress: impl FnMut(usize, usize),
) -> anyhow::Result<(ShardRun, Vec<ResultRow>)> {
    let mine: Vec<&SweepPoint> = points.iter().filter(|p| shard.owns(p.index)).collect();
    let mut rows: Vec<ResultRow> = if resume {
        // A row counts when it is one of this shard's points with that point's scene (a lookup
        // by index, so resuming a large plan stays linear).
        let hashes: std::collections::HashMap<usize, &str> =
            mine.iter().map(|p| (p.index, p.hash.as_str())).collect();
        dir.read_rows()?
            .into_iter()
            .filter(|r| hashes.get(&r.index) == Some(&r.hash.as_str()))
            .collect()
    } else {
        Vec::new()
    };
    rows.sort_by_key(|r| r.index);
    rows.dedup_by_key(|r| r.index);
    let resumed = rows.len();
    let todo: Vec<&SweepPoint> = mine
        .iter()
        .copied()
        .filter(|p| rows.binary_search_by_key(&p.index, |r| r.index).is_err())
        .collect();
    let total = mine.len();
    progress(resumed, total);
    let new_rows = run_chunks(&todo, |chunk, done| {
        dir.write_part(shard, chunk)?;
        progress(resumed + done, total);
        Ok(())
    })?;
    let ran = new_rows.len();
    rows.extend(new_rows.iter().cloned());
    rows.sort_by_key(|r| r.index);
    Ok((ShardRun { rows, resumed, ran }, new_rows))
}

/// Runs every point on all cores, as [`run_shard`] runs a shard's but keeping the rows in memory
/// (no sweep folder): the rows by index, each the one `tvdsim sweep` writes for that point. Under
/// a requested [`crate::sim::Interrupt`] it stops at the next chunk with the error
/// [`crate::sim::Interrupted`].
pub fn run_points(points: &[SweepPoint]) -> anyhow::Result<Vec<ResultRow>> {
    let todo: Vec<&SweepPoint> = points.iter().collect();
    let mut rows = run_chunks(&todo, |_, _| Ok(()))?;
    rows.sort_by_key(|r| r.index);
    Ok(rows)
}

/// Runs the points chunk by chunk on all cores, handing each finished chunk's rows (in the
/// chunk's order) to `chunk_done`, with the count of rows done so far, before the next starts;
/// all the rows at the end. A chunk cut short by a requested [`crate::sim::Interrupt`] is not
/// handed on (its rows are the runs' errors): the call ends with [`crate::sim::Interrupted`].
fn run_chunks(
    todo: &[&SweepPoint],
    mut chunk_done: impl FnMut(&[ResultRow], usize) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<ResultRow>> {
    // At least two chunks per worker, so that a sweep killed part way has kept its first ones;
    // at most a full batch per worker.
    let threads = rayon::current_num_threads().max(1);
    let chunk = threads * todo.len().div_ceil(2 * threads).clamp(1, BATCH_SIZE);
    let mut new_rows = Vec::new();
    for points in todo.chunks(chunk) {
        // One batch per worker: the chunk split evenly, so the last chunk keeps every core busy.
        let per_batch = points.len().div_ceil(threads);
        let done: Vec<ResultRow> = points
            .par_chunks(per_batch.max(1))
            .flat_map_iter(|batch| {
                let scenes: Vec<_> = batch.iter().map(|p| p.scene.clone()).collect();
                let runs = crate::analysis::run_scenes(&scenes);
                batch
                    .iter()
                    .zip(runs)
                    .map(|(p, run)| ResultRow::new(p, &run))
                    .collect::<Vec<_>>()
            })
            .collect();
        if crate::sim::interrupt_requested() {
            return Err(crate::sim::Interrupted.into());
        }
        let start = new_rows.len();
        new_rows.extend(done);
        chunk_done(&new_rows[start..], new_rows.len())?;
    }
    Ok(new_rows)
}
