//! Running a shard of a sweep on all cores, chunk by chunk, each finished chunk written to the
//! sweep folder before the next starts. The points come from an iterator and are built a chunk
//! at a time, so a sweep holds at most one chunk's scenes and rows, whatever the plan's size.

use rayon::prelude::*;

use super::plan::PlanError;
use super::point::SweepPoint;
use super::shard::Shard;
use super::store::{PlanRecord, SweepDir};
use super::table::ResultRow;

/// Points run as the cars of one app ([`crate::analysis::run_scenes`]), one such batch per worker
/// thread at a time, so the batch shares Bevy's and rapier's per-tick cost between its cars.
const BATCH_SIZE: usize = crate::sim::BATCH_CARS;

/// What one invocation did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ShardRun {
    /// How many of this shard's points the folder now holds (resumed ones and new ones).
    pub shard_points: usize,
    /// How many points were already there (resumed) and not run again.
    pub resumed: usize,
    /// How many points ran now.
    pub ran: usize,
    /// The indices of this shard's points whose run failed (resumed ones too), ascending.
    pub failed: Vec<usize>,
    /// Simulated time of the points that ran now, launches included (s).
    pub simulated_s: f64,
    /// Wall-clock time of the points that ran now, summed over the cores (s).
    pub wall_s: f64,
}

impl ShardRun {
    /// Simulated seconds per wall-clock second of one core, over the points that ran now.
    pub fn real_time_factor_per_core(&self) -> Option<f64> {
        (self.wall_s > 0.0).then(|| self.simulated_s / self.wall_s)
    }
}

/// Runs this shard's points that the folder does not hold yet (all of them unless `resume`),
/// writing each chunk's rows as a part file when the chunk ends; `progress(done, total)` after
/// each chunk, counting resumed points as done. `plan` is the folder's record of the plan and
/// `points` the plan's points in order ([`crate::sweep::SweepPlan::stream`]), of which only this
/// shard's points not yet done are built into runs, a chunk at a time.
pub fn run_shard(
    plan: &PlanRecord,
    points: impl IntoIterator<Item = Result<SweepPoint, PlanError>>,
    shard: Shard,
    dir: &SweepDir,
    resume: bool,
    mut progress: impl FnMut(usize, usize),
) -> anyhow::Result<ShardRun> {
    let total = plan.points.iter().filter(|p| shard.owns(p.index)).count();
    // A row counts when it is one of this shard's points with that point's scene (a lookup by
    // index, so resuming a large plan stays linear). Only the indices are kept.
    let mut done: Vec<(usize, bool)> = Vec::new();
    if resume {
        for r in dir.read_rows()? {
            let ours = plan
                .points
                .get(r.index)
                .is_some_and(|p| p.index == r.index && p.hash == r.hash);
            if ours && shard.owns(r.index) {
                done.push((r.index, r.failed()));
            }
        }
    }
    done.sort_by_key(|&(i, _)| i);
    done.dedup_by_key(|&mut (i, _)| i);
    let resumed = done.len();
    let mut run = ShardRun {
        shard_points: resumed,
        resumed,
        failed: done.iter().filter(|d| d.1).map(|d| d.0).collect(),
        ..ShardRun::default()
    };
    progress(resumed, total);
    let todo = points.into_iter().filter(|p| match p {
        Ok(p) => shard.owns(p.index) && done.binary_search_by_key(&p.index, |d| d.0).is_err(),
        Err(_) => true,
    });
    run_chunks(todo, total - resumed, |rows| {
        dir.write_part(shard, rows)?;
        for r in rows {
            run.simulated_s += r.simulated_s;
            run.wall_s += r.wall_s;
            if r.failed() {
                run.failed.push(r.index);
            }
        }
        run.ran += rows.len();
        run.shard_points += rows.len();
        progress(resumed + run.ran, total);
        Ok(())
    })?;
    run.failed.sort_unstable();
    Ok(run)
}

/// Runs every point on all cores, as [`run_shard`] runs a shard's but keeping the rows in memory
/// (no sweep folder): the rows by index, each the one `tvdsim sweep` writes for that point. Under
/// a requested [`crate::sim::Interrupt`] it stops at the next chunk with the error
/// [`crate::sim::Interrupted`].
pub fn run_points(points: &[SweepPoint]) -> anyhow::Result<Vec<ResultRow>> {
    let mut rows = Vec::with_capacity(points.len());
    run_chunks(points.iter().cloned().map(Ok), points.len(), |chunk| {
        rows.extend_from_slice(chunk);
        Ok(())
    })?;
    rows.sort_by_key(|r| r.index);
    Ok(rows)
}

/// Runs the points (`count` of them) chunk by chunk on all cores, taking each chunk's points from
/// the iterator when the chunk starts and handing its rows (in the chunk's order) to
/// `chunk_done` before the next starts; a point the iterator could not build ends the call with
/// its error. A chunk cut short by a requested [`crate::sim::Interrupt`] is not handed on (its
/// rows are the runs' errors): the call ends with [`crate::sim::Interrupted`].
fn run_chunks(
    todo: impl Iterator<Item = Result<SweepPoint, PlanError>>,
    count: usize,
    mut chunk_done: impl FnMut(&[ResultRow]) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    // At least two chunks per worker, so that a sweep killed part way has kept its first ones;
    // at most a full batch per worker.
    let threads = rayon::current_num_threads().max(1);
    let chunk = threads * count.div_ceil(2 * threads).clamp(1, BATCH_SIZE);
    let mut todo = todo.fuse();
    loop {
        let points: Vec<SweepPoint> = todo.by_ref().take(chunk).collect::<Result<_, _>>()?;
        if points.is_empty() {
            return Ok(());
        }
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
        chunk_done(&done)?;
    }
}
