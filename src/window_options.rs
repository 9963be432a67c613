//! The window's command-line options, in every build: `tvdsim drive` and `tvdsim replay` take the
//! same flags with or without the `window` feature, so a headless build parses a window command
//! in full and then says which build opens it (rather than calling a valid flag unknown). The
//! window ([`crate::gui`]) adds what each option does.

use std::path::PathBuf;

use bevy::math::UVec2;
use bevy::prelude::Resource;

/// How the window session was asked to run.
#[derive(Resource, Debug, Clone, Default)]
pub struct DriveOptions {
    /// Save a PNG of the window at scene time `after_s` and exit.
    pub screenshot: Option<PathBuf>,
    /// When to take the screenshot: scene time when driving, timeline time in a replay (s).
    pub after_s: f64,
    /// Record from the start into this file (driving only).
    pub record: Option<PathBuf>,
    /// `--quality`: a level, or auto from the adapter.
    pub quality: QualityRequest,
    /// `--size`: the window's size; by default it fits the monitor it opens on.
    pub size: WindowSize,
}

/// How much the window draws; the visual plugins read it (a Resource, changed at run time).
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quality {
    /// For software renderers: no shadows, no MSAA, no tonemapping, an unlit pad, the 3-D view
    /// at half resolution, plots at 4 Hz with at most 200 points a line.
    Low,
    /// Shadows without MSAA, the 3-D view at three quarters resolution, plots at 10 Hz.
    Medium,
    /// Everything, at full resolution, plots every frame.
    High,
}

impl Quality {
    /// All levels, in the order the G key cycles them.
    pub const ALL: [Quality; 3] = [Quality::Low, Quality::Medium, Quality::High];

    /// Its name, as `--quality` takes it and the HUD shows it.
    pub fn label(self) -> &'static str {
        match self {
            Quality::Low => "low",
            Quality::Medium => "medium",
            Quality::High => "high",
        }
    }

    /// The level the G key goes to next.
    pub fn next(self) -> Self {
        match self {
            Quality::Low => Quality::Medium,
            Quality::Medium => Quality::High,
            Quality::High => Quality::Low,
        }
    }
}

/// `--quality`: a level, or `auto` (from the adapter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QualityRequest {
    /// Low on a software rasterizer, High on anything else.
    #[default]
    Auto,
    /// This level, whatever the adapter.
    Fixed(Quality),
}

impl std::str::FromStr for QualityRequest {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Ok(QualityRequest::Auto),
            other => Quality::ALL
                .into_iter()
                .find(|q| q.label() == other)
                .map(QualityRequest::Fixed)
                .ok_or_else(|| {
                    format!("{s:?} is not a quality (allowed: low, medium, high, auto)")
                }),
        }
    }
}

/// The size the window is designed for (logical pixels).
pub const DESIGN_SIZE: UVec2 = UVec2::new(1600, 900);
/// The size it opens at before the monitor is known, and the smallest a fit gives (the lever
/// panel and the HUD need about this much).
pub const MIN_SIZE: UVec2 = UVec2::new(640, 360);
/// `--size` may not exceed this per side (pixels; a larger surface is refused by most drivers).
pub const MAX_SIDE: u32 = 8192;

/// `--size`: exactly this many physical pixels, or fitted to the monitor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WindowSize {
    /// The design size, shrunk to fit the monitor with a margin.
    #[default]
    Fit,
    /// This size (physical pixels), whatever the monitor.
    Exact(UVec2),
}

impl std::str::FromStr for WindowSize {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let allowed = format!(
            "allowed: WIDTHxHEIGHT in pixels, each from {} / {} to {MAX_SIDE}, e.g. 1280x720",
            MIN_SIZE.x, MIN_SIZE.y
        );
        let (w, h) = s
            .split_once(['x', 'X'])
            .ok_or_else(|| format!("{s:?} is not a size ({allowed})"))?;
        let side = |v: &str, name: &str, min: u32| -> Result<u32, String> {
            let n: u32 = v.trim().parse().map_err(|_| {
                format!("{s:?}: the {name} {v:?} is not a whole number ({allowed})")
            })?;
            if !(min..=MAX_SIDE).contains(&n) {
                return Err(format!("{s:?}: the {name} {n} is out of range ({allowed})"));
            }
            Ok(n)
        };
        Ok(WindowSize::Exact(UVec2::new(
            side(w, "width", MIN_SIZE.x)?,
            side(h, "height", MIN_SIZE.y)?,
        )))
    }
}
