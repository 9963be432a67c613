//! `tvdsim replay export FILE --csv OUT --mcap OUT.mcap`: the same CSV columns and MCAP file as
//! `tvdsim run`, one file per segment.

use super::read_replay;
use crate::cli::Exit;
use crate::cli::args::ExportArgs;
use crate::cli::mcap::{refuse_existing, write_run_mcap};
use crate::cli::output::{segment_csv_path, write_run_csv};

/// Re-simulates every segment and writes each one's CSV and MCAP (see [`segment_csv_path`]),
/// saying which. An existing MCAP file is refused before anything runs.
pub(super) fn run(args: &ExportArgs) -> Result<(), Exit> {
    let replay = read_replay(&args.file)?;
    if let Some(mcap) = &args.mcap {
        for k in 0..replay.segments.len() {
            refuse_existing("--mcap", &segment_csv_path(mcap, k))?;
        }
    }
    let runs = crate::replay::resimulate(&replay)?;
    for (k, (result, _)) in runs.iter().enumerate() {
        let cause = replay.segments[k].header.cause.describe();
        if let Some(csv) = &args.csv {
            let path = segment_csv_path(csv, k);
            write_run_csv(result, &path)?;
            eprintln!("wrote {} (segment {}: {cause})", path.display(), k + 1);
        }
        if let Some(mcap) = &args.mcap {
            let path = segment_csv_path(mcap, k);
            write_run_mcap(result, &path, false, replay.files.source())?;
        }
    }
    Ok(())
}
