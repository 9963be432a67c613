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

/// The window's own exit as the command's.
pub(super) fn window_result(exit: bevy::app::AppExit) -> Result<(), Exit> {
    if exit.is_success() {
        Ok(())
    } else {
        Err(Exit::Failure("the window could not render".to_string()))
    }
}
