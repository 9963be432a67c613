//! `tvdsim replay export FILE --csv OUT`: the same columns as `tvdsim run`, one file per segment.

use super::read_replay;
use crate::cli::Exit;
use crate::cli::args::ExportArgs;
use crate::cli::output::{segment_csv_path, write_run_csv};

/// Re-simulates every segment and writes each one's CSV (see [`segment_csv_path`]), saying which.
pub(super) fn run(args: &ExportArgs) -> Result<(), Exit> {
    let replay = read_replay(&args.file)?;
    let runs = crate::replay::resimulate(&replay)?;
    for (k, (result, _)) in runs.iter().enumerate() {
        let path = segment_csv_path(&args.csv, k);
        write_run_csv(result, &path)?;
        eprintln!(
            "wrote {} (segment {}: {})",
            path.display(),
            k + 1,
            replay.segments[k].header.cause.describe()
        );
    }
    Ok(())
}
