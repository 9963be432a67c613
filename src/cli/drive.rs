//! `tvdsim drive` (and `tvdsim` alone): the window on a scene or on the test pad, or one line
//! saying why it cannot open.

use super::Exit;
use super::args::DriveArgs;
use super::scenes::load_scenes;
use super::window::{Opening, check_window_args, open_window};

/// Opens the window; an existing `--record` file is refused before anything else, so it is kept.
pub(super) fn run(args: &DriveArgs) -> Result<(), Exit> {
    if let Some(f) = &args.record
        && f.exists()
    {
        return Err(Exit::Usage(format!(
            "--record {}: the file exists already; a recording is never overwritten",
            f.display()
        )));
    }
    // The scene first: a bad scene file is bad input (exit 2) whether or not a window can open.
    let scene = match &args.scene {
        Some(p) => load_scenes(std::slice::from_ref(p))?.remove(0),
        None => crate::scene::Scene {
            name: "test pad".to_string(),
            duration_s: 3600.0,
            ..Default::default()
        },
    };
    check_window_args(args.after)?;
    let options = crate::window_options::DriveOptions {
        screenshot: args.screenshot.clone(),
        after_s: args.after,
        record: args.record.clone(),
        quality: args.quality,
        size: args.size.unwrap_or_default(),
    };
    open_window(scene, options, Opening::Drive)
}
