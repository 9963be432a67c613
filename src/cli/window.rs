//! What `drive` and `replay FILE` share: the checks before a window opens, and its end. Without
//! the `window` feature there is no window to open: both commands read and check their input as
//! in the window build, then exit 2 naming the build that has the window.

use std::path::PathBuf;

use super::Exit;
use crate::replay::Replay;
use crate::scene::Scene;
use crate::window_options::DriveOptions;

/// What the window opens on (read only by the window build's [`open_window`]; a headless build
/// still parses and checks it, so both builds refuse the same bad input the same way).
#[cfg_attr(not(feature = "window"), allow(dead_code))]
pub(super) enum Opening {
    /// The user drives the scene.
    Drive,
    /// A replay's recorded commands play, from `at_s` seconds into its timeline.
    Replay {
        /// The replay, read and checked.
        replay: Box<Replay>,
        /// The file it was read from (shown in the window).
        file: PathBuf,
        /// Where on the timeline playback starts (s).
        at_s: f64,
    },
}

/// The window needs a display (and, before that, a build with the window); --after must be a
/// time.
pub(super) fn check_window_args(after_s: f64) -> Result<(), Exit> {
    if !cfg!(feature = "window") {
        return Err(Exit::Usage(
            "this tvdsim was built without the window (`--no-default-features`), so `drive` and \
             `replay FILE` cannot open one: build the default features (`cargo build --release`) \
             for the window; every headless command (`run`, `check`, `paper`, `maneuvers`, \
             `sweep`, `replay verify`, ...) works here"
                .to_string(),
        ));
    }
    #[cfg(feature = "window")]
    if !crate::gui::display_available() {
        return Err(Exit::Failure(
            "no display (DISPLAY is not set), so no window: use the headless commands \
             `tvdsim run`, `tvdsim check`, `tvdsim paper`, `tvdsim replay verify` or `tvdsim configs`"
                .to_string(),
        ));
    }
    if !after_s.is_finite() {
        return Err(Exit::Usage(format!(
            "--after {after_s}: not allowed (allowed: a finite scene time in seconds)"
        )));
    }
    Ok(())
}

/// Opens the window on `scene` (a drive, or a replay's first segment for playback) and returns
/// when it closes, its exit as the command's.
#[cfg(feature = "window")]
pub(super) fn open_window(
    scene: Scene,
    options: DriveOptions,
    opening: Opening,
) -> Result<(), Exit> {
    let (car, playback) = match opening {
        Opening::Drive => (crate::sim::build_car(&scene)?, None),
        // A replay's car from its own files (embedded; on disk before format 5).
        Opening::Replay { replay, file, at_s } => (
            crate::sim::build_car_with(&scene, replay.files.source())?,
            Some(crate::gui::Playback::new(*replay, file, at_s)),
        ),
    };
    let exit = crate::gui::run_window(scene, car, options, playback);
    if exit.is_success() {
        Ok(())
    } else {
        Err(Exit::Failure("the window could not render".to_string()))
    }
}

/// Without the window feature [`check_window_args`] has refused already; this is never reached
/// with a valid command, and says the same if it is.
#[cfg(not(feature = "window"))]
pub(super) fn open_window(
    _scene: Scene,
    _options: DriveOptions,
    _opening: Opening,
) -> Result<(), Exit> {
    check_window_args(0.0)
}
