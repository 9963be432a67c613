//! `tvdsim replay`: a recorded run played in the window ([`play`]), verified to re-simulate bit for
//! bit ([`verify`]), exported to CSV and MCAP ([`export`]), or re-simulated into a new file after a
//! physics change ([`upgrade`]).

mod export;
mod play;
mod upgrade;
mod verify;

use std::path::Path;

use super::Exit;
use super::args::{ReplayAction, ReplayArgs};
use crate::replay::{Replay, ReplayFiles};
use crate::scene::{Disk, FileSource};

/// Dispatches to the subcommand, or plays the file when there is none.
pub(super) fn run(args: &ReplayArgs) -> Result<(), Exit> {
    match &args.action {
        Some(ReplayAction::Verify(a)) => verify::run(a),
        Some(ReplayAction::Export(a)) => export::run(a),
        Some(ReplayAction::Upgrade(a)) => upgrade::run(a),
        None => play::run(&args.play),
    }
}

/// Reads a replay file; one that does not read is bad input (the message names the file and the
/// byte offset). A replay from before format 5, whose files are not embedded, gets a warning per
/// file it reads from disk, and one of those that cannot be read is bad input too, naming it.
fn read_replay(file: &Path) -> Result<Replay, Exit> {
    let replay = Replay::read(file).map_err(|e| Exit::Usage(e.to_string()))?;
    if let ReplayFiles::OnDisk { format_version } = replay.files {
        for f in replay.file_refs() {
            if let Err(e) = Disk.read_text(&f.path) {
                return Err(Exit::Usage(format!(
                    "{}: format {format_version} (before replays embedded their files) reads {} \
                     from disk at {}, which cannot be read: {e}",
                    file.display(),
                    f.role,
                    f.path
                )));
            }
            eprintln!(
                "warning: {}: format {format_version}, before replays embedded their files: {} is \
                 read from disk at {} and may have changed since the recording; `tvdsim replay \
                 upgrade {} --out NEW.tvdr` embeds it",
                file.display(),
                f.role,
                f.path,
                file.display()
            );
        }
    }
    Ok(replay)
}
