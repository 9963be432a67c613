//! `tvdsim drive SCENE --screenshot FILE --after SECONDS`: save the window at a scene time, then
//! exit; exit with an error if nothing could be captured in time.

use std::time::Duration;

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};

use super::playback::Playback;
use super::{DriveOptions, WindowSet};
use crate::sim::{SimClock, SimSettings, SimStatus};

/// Give up if no frame could be captured within this much wall time after it was requested.
const CAPTURE_TIMEOUT: Duration = Duration::from_secs(120);

/// Frames drawn after a run has ended before its last frame is captured. The HUD's line saying
/// why the run ended first appears in the frame that sees the end, and egui lays out a glyph it
/// has not drawn before into its font atlas in that frame while the texture reaches the GPU a
/// frame later: captured at once, the new letters are blank ("r n o er: reac ed t e ...").
/// Nothing moves once the run has ended, so waiting changes nothing else in the picture.
const SETTLE_FRAMES: u32 = 3;

#[derive(Resource, Default)]
struct Capture {
    requested_at: Option<std::time::Instant>,
    /// Frames still to draw before the last frame of an ended run is captured.
    settling: Option<u32>,
    done: Option<Result<(), String>>,
}

/// `--screenshot`: capture at `--after`, save, exit.
pub fn plugin(app: &mut App) {
    app.init_resource::<Capture>()
        .add_systems(Update, request_capture.in_set(WindowSet::Views))
        .add_observer(save_capture);
}

fn request_capture(
    mut commands: Commands,
    options: Res<DriveOptions>,
    (settings, clock, status): (Res<SimSettings>, Res<SimClock>, Res<SimStatus>),
    playback: Option<Res<Playback>>,
    mut capture: ResMut<Capture>,
    mut exit: MessageWriter<AppExit>,
) {
    if options.screenshot.is_none() {
        return;
    }
    match (&capture.done, capture.requested_at) {
        (Some(Ok(())), _) => {
            exit.write(AppExit::Success);
        }
        (Some(Err(e)), _) => {
            eprintln!("error: {e}");
            exit.write(AppExit::error());
        }
        (None, Some(t)) if t.elapsed() > CAPTURE_TIMEOUT => {
            eprintln!("error: the window produced no frame to capture within {CAPTURE_TIMEOUT:?}");
            exit.write(AppExit::error());
        }
        (None, None) if now_s(&settings, &clock, playback.as_deref()) >= Some(options.after_s) => {
            capture.requested_at = Some(std::time::Instant::now());
            commands.spawn(Screenshot::primary_window());
        }
        // A drive whose run has ended (a stop reason, not a restart's hold) never reaches a later
        // --after: its time stands still, so waiting would keep the window open for ever.
        (None, None) if playback.is_none() && status.finished && !status.stop_reason.is_empty() => {
            match capture.settling {
                None => {
                    eprintln!(
                        "note: the run ended at t = {:.2} s ({}), before --after {} s: capturing its last frame",
                        settings.time_at(clock.tick),
                        status.stop_reason,
                        options.after_s
                    );
                    capture.settling = Some(SETTLE_FRAMES);
                }
                Some(0) => {
                    capture.requested_at = Some(std::time::Instant::now());
                    commands.spawn(Screenshot::primary_window());
                }
                Some(n) => capture.settling = Some(n - 1),
            }
        }
        _ => {}
    }
}

/// The time `--after` refers to: scene time when driving, the timeline's time in a replay (once
/// it is not seeking).
fn now_s(settings: &SimSettings, clock: &SimClock, playback: Option<&Playback>) -> Option<f64> {
    match playback {
        None => Some(settings.time_at(clock.tick)),
        Some(pb) if !pb.seeking() => Some(pb.shown_position(clock.tick) as f64 * settings.dt_s()),
        Some(_) => None,
    }
}

fn save_capture(
    captured: On<ScreenshotCaptured>,
    options: Res<DriveOptions>,
    mut capture: ResMut<Capture>,
) {
    let Some(path) = &options.screenshot else {
        return;
    };
    let result = captured
        .image
        .clone()
        .try_into_dynamic()
        .map_err(|e| format!("captured frame has an unusable format: {e}"))
        .and_then(|img| {
            img.to_rgb8()
                .save(path)
                .map_err(|e| format!("{}: {e}", path.display()))
        });
    if result.is_ok() {
        eprintln!("wrote {}", path.display());
    }
    capture.done = Some(result);
}
