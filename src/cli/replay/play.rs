//! `tvdsim replay FILE`: playback in the window, with a timeline.

use super::read_replay;
use crate::cli::Exit;
use crate::cli::args::PlayArgs;
use crate::cli::window::{Opening, check_window_args, open_window};

/// Opens the window on the replay's first segment; the file is read (and refused if broken)
/// before the display is looked for.
pub(super) fn run(args: &PlayArgs) -> Result<(), Exit> {
    let Some(file) = &args.file else {
        return Err(Exit::Usage(
            "replay: give a FILE to play, or `verify FILE`, or `export FILE --csv OUT`".to_string(),
        ));
    };
    let replay = read_replay(file)?;
    check_window_args(args.after)?;
    let at_s = args.at;
    if !at_s.is_finite() || at_s < 0.0 {
        return Err(Exit::Usage(format!(
            "--at {at_s}: not allowed (allowed: seconds into the replay, 0 or more)"
        )));
    }
    let scene = replay.segments[0].header.scene.clone();
    let options = crate::window_options::DriveOptions {
        screenshot: args.screenshot.clone(),
        after_s: args.after,
        record: None,
        quality: args.quality,
        size: args.size.unwrap_or_default(),
    };
    let opening = Opening::Replay {
        replay: Box::new(replay),
        file: file.to_path_buf(),
        at_s,
    };
    open_window(scene, options, opening)
}
