//! What `drive` and `replay FILE` share: the checks before a window opens, and its end.

use super::Exit;

/// The window needs a display; --after must be a time.
pub(super) fn check_window_args(after_s: f64) -> Result<(), Exit> {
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

/// Opens the window on `scene` (a drive, or a replay's first segment when `playback` is given) and
/// returns when it closes, its exit as the command's.
pub(super) fn open_window(
    scene: crate::scene::Scene,
    options: crate::gui::DriveOptions,
    playback: Option<crate::gui::Playback>,
) -> Result<(), Exit> {
    let car = crate::sim::build_car(&scene)?;
    let exit = crate::gui::run_window(scene, car, options, playback);
    if exit.is_success() {
        Ok(())
    } else {
        Err(Exit::Failure("the window could not render".to_string()))
    }
}
