//! The window's size: `--size WxH`, or by default fitted to the monitor it opens on (the design
//! size, 1600x900 logical pixels, shrunk to leave a margin on a smaller screen, so a 1280x720
//! screen does not clip it).

use bevy::prelude::*;
use bevy::window::{Monitor, PrimaryMonitor, PrimaryWindow, WindowResolution};

use crate::window_options::{DESIGN_SIZE, MIN_SIZE, WindowSize};

/// Share of the monitor's width and height a fitted window may take: room for a title bar, a
/// task bar and the desktop's edges.
const MONITOR_SHARE: Vec2 = Vec2::new(0.92, 0.88);

/// Windows at least this wide (egui points) have room for the control panel beside the car; on
/// narrower ones it starts collapsed.
pub const ROOMY_WIDTH: f32 = 1500.0;

/// Whether the window has its final size (fitted, or `--size`), so panels that choose their
/// layout from the window's width once can be shown.
#[derive(Resource, Debug, Default)]
pub struct WindowSettled(pub bool);

/// Run condition: the window has its final size.
pub fn window_settled(settled: Res<WindowSettled>) -> bool {
    settled.0
}

impl WindowSize {
    /// The resolution the window opens at.
    pub fn initial(self) -> WindowResolution {
        match self {
            WindowSize::Exact(s) => WindowResolution::new(s.x, s.y),
            // fitted once winit has reported the monitor, a frame or two later
            WindowSize::Fit => WindowResolution::new(1024, 576),
        }
    }
}

/// The fitted window for a monitor of `monitor_px` physical pixels at `scale` physical pixels per
/// logical one: the design size, or less so that it leaves the margin, never below
/// `MIN_SIZE` (640x360 physical pixels).
pub fn fit_to_monitor(monitor_px: UVec2, scale: f64) -> UVec2 {
    let scale = if scale.is_finite() && scale > 0.0 {
        scale as f32
    } else {
        1.0
    };
    let design = DESIGN_SIZE.as_vec2() * scale;
    let room = monitor_px.as_vec2() * MONITOR_SHARE;
    design.min(room).round().as_uvec2().max(MIN_SIZE)
}

/// Fits the window to its monitor once the monitor is known (with `--size`, nothing to do).
pub(super) struct WindowSizePlugin {
    /// What the command line asked for.
    pub size: WindowSize,
}

impl Plugin for WindowSizePlugin {
    fn build(&self, app: &mut App) {
        // with --size the window opens at its size; a fit takes effect a frame after it is set
        app.insert_resource(WindowSettled(self.size != WindowSize::Fit));
        if self.size == WindowSize::Fit {
            app.add_systems(Update, fit_once);
        }
    }
}

fn fit_once(
    monitors: Query<&Monitor, With<PrimaryMonitor>>,
    mut windows: Query<&mut Window, With<PrimaryWindow>>,
    mut done: Local<bool>,
    mut settled: ResMut<WindowSettled>,
    mut frames: Local<u32>,
) {
    if *done {
        // egui sees the new size the frame after winit applied it
        if !settled.0 {
            *frames += 1;
            settled.0 = *frames >= 2;
        }
        return;
    }
    // no monitor reported (some virtual displays): keep the opening size
    *frames += 1;
    if *frames > 30 {
        *done = true;
        *frames = 0;
        return;
    }
    let (Ok(monitor), Ok(mut window)) = (monitors.single(), windows.single_mut()) else {
        return;
    };
    *done = true;
    *frames = 0;
    let size = fit_to_monitor(
        UVec2::new(monitor.physical_width, monitor.physical_height),
        monitor.scale_factor,
    );
    info!(
        "window {}x{} for the {}x{} monitor",
        size.x, size.y, monitor.physical_width, monitor.physical_height
    );
    window.resolution.set_physical_resolution(size.x, size.y);
    window.position = WindowPosition::Centered(MonitorSelection::Primary);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_fits_the_monitor_it_opens_on() {
        // a 1280x720 screen: the old fixed 1600x900 was clipped; now it fits with a margin
        let s = fit_to_monitor(UVec2::new(1280, 720), 1.0);
        assert!(s.x <= 1280 && s.y <= 720, "{s}");
        assert!(s.x >= 1100 && s.y >= 600, "uses most of the screen: {s}");
        // a large screen: the design size
        assert_eq!(fit_to_monitor(UVec2::new(2560, 1440), 1.0), DESIGN_SIZE);
        // HiDPI: the design size in logical pixels
        assert_eq!(
            fit_to_monitor(UVec2::new(3840, 2160), 2.0),
            UVec2::new(3200, 1800)
        );
        // a tiny or unknown monitor: never below the minimum
        assert_eq!(fit_to_monitor(UVec2::new(0, 0), f64::NAN), MIN_SIZE);
    }

    #[test]
    fn sizes_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!(
            "1280x720".parse(),
            Ok(WindowSize::Exact(UVec2::new(1280, 720)))
        );
        for (bad, says) in [
            ("1280", "not a size"),
            ("1280x", "height"),
            ("wide x720", "width"),
            ("100x720", "out of range"),
            ("1280x99999", "out of range"),
            ("-5x720", "width"),
        ] {
            let e = bad.parse::<WindowSize>().unwrap_err();
            assert!(e.contains(says) && e.contains("allowed"), "{bad}: {e}");
        }
    }
}
