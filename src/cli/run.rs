//! `tvdsim run`: scenes headless, each writing `<scene>.csv` and `<scene>.json` and printing its
//! summary (one line of text, or one line of JSON with `--json`). With `--record` it is
//! [`super::record`]; with `--mcap FILE` (one scene) the run is also written as MCAP
//! ([`super::mcap`]).

use super::Exit;
use super::args::RunArgs;
use super::output::{format_summary, json_line, write_run_outputs};
use super::scenes::{load_scenes, run_all};
use crate::scene::Disk;

/// Runs every scene; a scene that fails to run is reported and the others still run (exit code 1
/// at the end), a scene that does not load stops everything before it starts (exit code 2).
pub(super) fn run(args: &RunArgs) -> Result<(), Exit> {
    if let Some(file) = &args.record {
        return super::record::run(args, file);
    }
    if let Some(file) = &args.mcap {
        if args.scenes.len() != 1 {
            return Err(Exit::Usage(format!(
                "--mcap {}: exports exactly one scene ({} given)",
                file.display(),
                args.scenes.len()
            )));
        }
        super::mcap::refuse_existing("--mcap", file)?;
    }
    let scenes = load_scenes(&args.scenes)?;
    let results = run_all(scenes, args.quiet || args.json);
    let mut failed = None;
    for (path, r) in args.scenes.iter().zip(results) {
        let r = match r {
            Ok(r) => r,
            Err(e) => {
                eprintln!(
                    "error: {}: {}",
                    path.display(),
                    crate::files::error_chain(&*e)
                );
                failed = Some(Exit::Failure(format!("{} could not run", path.display())));
                continue;
            }
        };
        for f in write_run_outputs(&r, &args.out)? {
            if !args.quiet && !args.json {
                eprintln!("wrote {}", f.display());
            }
        }
        if let Some(file) = &args.mcap {
            super::mcap::write_run_mcap(&r, file, args.quiet || args.json, &Disk)?;
        }
        if args.json {
            let v = serde_json::to_value(&r.summary).map_err(|e| Exit::Failure(e.to_string()))?;
            println!("{}", json_line(&v)?);
        } else {
            print!("{}", format_summary(&r.summary));
        }
    }
    failed.map_or(Ok(()), Err)
}
