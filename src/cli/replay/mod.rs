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
use crate::replay::Replay;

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
/// byte offset).
fn read_replay(file: &Path) -> Result<Replay, Exit> {
    Replay::read(file).map_err(|e| Exit::Usage(e.to_string()))
}
