//! Design sweeps (`tvdsim sweep`): a plan file names a base scene and the scene parameters to
//! vary; it expands into points, each a scene with a stable index and hash, which run on all
//! cores (or in shards on a cluster, [`Shard`]) into one results table ([`results_csv`]), kept
//! in a sweep folder ([`SweepDir`]) chunk by chunk so a killed sweep resumes where it stopped.
//!
//! [`run_points`] runs the points in memory instead (the Python package's `tvdsim.sweep`), the
//! same rows a folder gets; [`results_table`] is the results table cell by cell, which
//! [`results_csv`] writes. [`set_parameters`] sets parameters of one scene by the same paths, with
//! the same checks and messages (`Scene.with_params` in Python).
//!
//! # Plan files
//!
//! A plan is read by [`load_plan`] (or [`parse_plan`]) into a [`SweepPlan`], whose
//! [`points`](SweepPlan::points) are the expanded [`SweepPoint`]s; a mistake is a [`PlanError`]
//! at the plan's line and column. [`stream`](SweepPlan::stream) gives the same points one at a
//! time, each scene built when it is asked for: `tvdsim sweep` holds no more scenes than it runs
//! at once, whatever the plan's size.
//!
//! RON, read like the scenes (`ron_options`: `Some` may be left out). The smallest plan:
//!
//! ```text
//! Sweep(base: "scenes/paper/rav_b1_no_steer.ron", parameters: [(path: "driveline.i_sl", values: [1.35, 1.5, 1.65])])
//! ```
//!
//! - `base`: a scene file, relative to the plan file's folder (read by the scene reader, so its
//!   tire file resolves against the scene's own folder), or an inline scene, `base: Scene(...)`
//!   or `base: (...)` (its tire file relative to the plan's folder).
//! - `parameters`: a list of `(path: "SCENE.PATH", FORM)`. The path addresses a scene field as the
//!   scene file writes it (`vehicle.cg_to_front_axle_m`, `maneuver.steer_deg.initial`,
//!   `tire.file`, list elements by number: `maneuver.actuator1_n.points.0.1`); `driveline.i_sl` is
//!   the short form of `driveline.ratios.i_sl`: a `driveline.X` that is no field of the driveline
//!   but of exactly one of its sub-structs means that one (`i_sl`, `i_ss`, `mu_kinetic`,
//!   `mu_static`, `effective_radius_m`, `friction_faces`); the full path works too. Sweeping
//!   `driveline.kind` sets that kind with its defaults, before the other driveline parameters.
//!   A path that does not exist is refused at its `path:` string, with the names allowed where
//!   it failed and a "did you mean". FORM is one of
//!   - `values: [1.35, 1.5]`: the values as written, numbers or strings (`"Rav-TVD"`, a tire file
//!     relative to the plan's folder);
//!   - `linear: (from, to, count)`: `count` evenly spaced values, `from` and `to` exact;
//!   - `log: (from, to, count)`: `count` values evenly spaced in the logarithm (both ends > 0),
//!     the ends exact;
//!   - `random: (distribution: D, count: N, seed: S)`: N draws of D, one of `Uniform(lo, hi)`,
//!     `Normal(mean, sd)`, `LogUniform(lo, hi)` (log-uniform on [lo, hi], 0 < lo < hi), from the
//!     in-house SplitMix64 generator seeded with S (Steele, Lea and Flood, OOPSLA 2014; normals
//!     by Box-Muller): the same seed, the same draws.
//! - `combine` (default `Grid`):
//!   - `Grid`: the full factorial, the LAST parameter varying fastest (nested loops in plan
//!     order);
//!   - `Zip`: the i-th values of every parameter together; all lists must be equally long;
//!   - `OneAtATime`: each parameter varies alone, in plan order, the others at the base's value
//!     (a sensitivity study such as the paper's Table 3);
//!   - `LatinHypercube(points: N, seed: S)`: N points; each parameter's range is split into N
//!     equally probable strata, one draw in each, and the strata are matched across parameters by
//!     a seeded permutation per parameter (McKay, Beckman and Conover, Technometrics 21, 239,
//!     1979). `linear`/`log` give the range by (from, to) (uniform, resp. uniform in the
//!     logarithm) and `random` by its distribution (through its quantile function); their
//!     `count` must be N. A `values` list must hold exactly N values: each is used once, in a
//!     seeded order. Parameter k's draws come from SplitMix64 stream k of S (for `random`, of S
//!     xor its own seed).
//! - `blocks` (instead of `parameters` and `combine`): a list of `(base: ..., parameters: [...],
//!   combine: ...)`, each block's `base` optional (the plan's by default); the points are the
//!   blocks' points one after the other. The CSV's parameter columns are every block's paths, in
//!   first-appearance order; a point shows its base's value in a column its block does not vary
//!   (an empty cell where its base has no such field).
//! - `skip_invalid` (default `false`): a point whose scene fails the scene validation (a value out
//!   of range, such as i_ss <= i_sl) is left out, and the indices count the points kept; by
//!   default such a point is an error. A value of the wrong type is always an error.
//!
//! At most [`MAX_POINTS`] points.

mod draws;
mod paths;
mod plan;
mod plot;
mod point;
mod run;
mod set;
mod shard;
mod store;
mod table;
mod text;

#[cfg(test)]
mod tests;

pub use plan::{
    Combine, Distribution, MAX_POINTS, PlanError, PointStream, SweepPlan, load_plan, parse_plan,
};
pub use plot::{PlotAxes, ResultsTable, plot_results, read_results};
pub use point::{ParameterValue, SweepPoint, scene_hash};
pub use run::{ShardRun, run_points, run_shard};
pub use set::{ParameterError, parameter_at, set_parameters};
pub use shard::Shard;
pub use store::{Coverage, PlanRecord, PlannedPoint, SweepDir, coverage, index_ranges};
pub use table::{ResultCell, ResultRow, results_csv, results_table};
