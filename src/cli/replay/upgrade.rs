//! `tvdsim replay upgrade FILE --out NEW.tvdr`: a recording re-simulated with this build, written
//! to a new file with how far its samples moved; a recording from before format 5 gets the files
//! its scenes read embedded.

use super::read_replay;
use crate::cli::Exit;
use crate::cli::args::UpgradeArgs;

/// How many of the most-changed quantities the report lists.
const LISTED: usize = 8;

/// Re-simulates, reports the change, writes `--out` (refused before anything runs if it exists,
/// so neither file is ever replaced).
pub(super) fn run(args: &UpgradeArgs) -> Result<(), Exit> {
    let replay = read_replay(&args.file)?;
    if args.out.exists() {
        return Err(Exit::Usage(format!(
            "--out {}: exists already; a recording is never overwritten (choose another name)",
            args.out.display()
        )));
    }
    let up = crate::replay::upgrade(&replay)?;
    let (old, new) = up.samples_old_new;
    match &up.first_divergence {
        None => println!(
            "{}: already re-simulates bit for bit ({old} samples); the new file has the same samples",
            args.file.display()
        ),
        Some(d) => {
            println!(
                "{}: recorded by tvdsim {}, first difference: {d}",
                args.file.display(),
                replay.tool_version
            );
            println!("samples: {old} recorded, {new} re-simulated; largest changes:");
            for c in up.changes.iter().take(LISTED) {
                println!(
                    "  {:<28} {:>12.3e} ({:.2e} of its largest magnitude)",
                    c.name, c.largest_abs, c.largest_rel
                );
            }
        }
    }
    for f in &up.newly_embedded {
        println!("embedded {} ({}, read from disk now)", f.role, f.path);
    }
    up.replay
        .write_new(&args.out)
        .map_err(|e| Exit::Usage(e.to_string()))?;
    println!("wrote {}", args.out.display());
    Ok(())
}
