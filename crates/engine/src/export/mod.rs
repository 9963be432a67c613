//! The engine's file writers, one format per submodule: [`csv`], a run's telemetry as the CSV
//! time series (the columns of `tvdsim run`, `tvdsim maneuvers` and `tvdsim replay export --csv`);
//! [`mcap`], a run as MCAP bytes for Foxglove, Lichtblick and Rerun; [`plot`], PNG line plots and
//! heatmaps. Each writes what it is given and knows nothing of the commands: the CSV reads sim's
//! [`Sample`](crate::sim::Sample)s, the MCAP writer and the plots take plain data, and the caller
//! names the file. A file that belongs to one command (a run's JSON summary, a study's table, a
//! sweep's results, a check's JUnit report, a replay) is written by that command's module.
//!
//! The formats are public submodules, each with its own API (`export::mcap::Tick` is an MCAP
//! input, not a CSV one), rather than one list re-exported here.

pub mod csv;
pub mod mcap;
pub mod plot;
