//! Recording drives from the window: the V key and a button start and stop a recording.
//!
//! The simulation logs the current run all the time (commands when they change, samples every
//! 0.1 s), so recording can start at any moment: re-simulation needs the run from its start, so a
//! recording keeps that and marks where the user pressed record (playback starts there). While
//! recording, resets and new settings start new segments instead of dropping the log. Stopping
//! writes `recordings/drive-<UTC date>-<time>.tvdr` (or the `--record` file), never over an
//! existing file; closing the window while recording saves too.

use std::path::PathBuf;

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};

use super::WindowSet;
use crate::replay::{Recording, new_recording_path, sample_every_ticks};
use crate::sim::{SimClock, SimSettings};

/// Where recordings go unless `--record` names a file.
pub const RECORDINGS_DIR: &str = "recordings";

/// The window's recording state.
#[derive(Resource, Debug, Default)]
pub struct RecordState {
    /// The segment and tick at which recording started.
    pub started: Option<(usize, u64)>,
    /// The file the next recording goes to (`--record`); otherwise a new name is chosen.
    pub target: Option<PathBuf>,
    /// The last thing recording did (saved where, or why not), shown in the panel.
    pub message: String,
}

/// Recording in the window that drives: the recorder, the V key, the panel and the save on exit.
pub(super) struct RecordingPlugin {
    /// Record from the first run on into this file (`--record`); otherwise recording starts on V.
    pub target: Option<PathBuf>,
}

impl Plugin for RecordingPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(RecordState {
            started: None,
            target: self.target.clone(),
            message: String::new(),
        })
        .add_systems(Startup, start_recorder)
        .add_systems(Update, record_key.in_set(WindowSet::Input))
        .add_systems(EguiPrimaryContextPass, record_panel)
        .add_systems(Last, save_on_exit);
        if self.target.is_some() {
            app.add_systems(Update, start_at_launch.in_set(WindowSet::Input));
        }
    }
}

/// The recorder, sampling as the scene the window opened on asks; it logs the current run only
/// until recording starts. Made at startup, before the first run begins, from the settings then
/// in force, so it does not depend on the order plugins are added in.
fn start_recorder(mut commands: Commands, settings: Res<SimSettings>) {
    let mut log = Recording::new(sample_every_ticks(&settings.scene));
    log.keep_finished = false;
    commands.insert_resource(log);
}

fn start(rec: &mut Recording, state: &mut RecordState, clock: &SimClock) {
    rec.keep_finished = true;
    state.started = Some((rec.segments.len().saturating_sub(1), clock.tick));
    state.message = "recording".into();
}

/// Writes what was recorded and goes back to logging the current run only.
fn stop(rec: &mut Recording, state: &mut RecordState, clock: &SimClock) {
    let Some((first_segment, from_tick)) = state.started.take() else {
        return;
    };
    let mut replay = rec.to_replay(clock.tick);
    replay
        .segments
        .drain(..first_segment.min(replay.segments.len()));
    if let Some(first) = replay.segments.first_mut() {
        first.header.play_from_tick = from_tick;
    }
    replay.retain_referenced_files();
    rec.keep_finished = false;
    let keep_from = rec.segments.len().saturating_sub(1);
    rec.segments.drain(..keep_from);
    let path = state.target.take().unwrap_or_else(|| {
        new_recording_path(
            std::path::Path::new(RECORDINGS_DIR),
            std::time::SystemTime::now(),
        )
    });
    let written = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map_or(Ok(()), std::fs::create_dir_all)
        .map_err(|e| format!("{}: {e}", path.display()))
        .and_then(|()| replay.write_new(&path).map_err(|e| e.to_string()));
    state.message = match written {
        Ok(()) => {
            let size = std::fs::metadata(&path).map_or(0, |m| m.len());
            let msg = format!(
                "saved {} ({} segment(s), {:.1} kB)",
                path.display(),
                replay.segments.len(),
                size as f64 / 1000.0
            );
            eprintln!("{msg}");
            msg
        }
        Err(e) => {
            eprintln!("error: the recording could not be saved: {e}");
            format!("NOT saved: {e}")
        }
    };
}

fn toggle(rec: &mut Recording, state: &mut RecordState, clock: &SimClock) {
    if state.started.is_some() {
        stop(rec, state, clock);
    } else {
        start(rec, state, clock);
    }
}

fn record_key(
    keys: Res<ButtonInput<KeyCode>>,
    mut rec: ResMut<Recording>,
    mut state: ResMut<RecordState>,
    clock: Res<SimClock>,
) {
    if keys.just_pressed(KeyCode::KeyV) {
        toggle(&mut rec, &mut state, &clock);
    }
}

/// `tvdsim drive --record FILE` records from the first run on.
fn start_at_launch(
    mut rec: ResMut<Recording>,
    mut state: ResMut<RecordState>,
    clock: Res<SimClock>,
    mut done: Local<bool>,
) {
    if !*done && !rec.segments.is_empty() {
        *done = true;
        start(&mut rec, &mut state, &clock);
    }
}

/// Nothing recorded is lost when the window closes (Esc, the close button, a screenshot run).
fn save_on_exit(
    mut exits: MessageReader<AppExit>,
    mut rec: ResMut<Recording>,
    mut state: ResMut<RecordState>,
    clock: Res<SimClock>,
) {
    if exits.read().next().is_some() && state.started.is_some() {
        stop(&mut rec, &mut state, &clock);
    }
}

fn record_panel(
    mut contexts: EguiContexts,
    mut rec: ResMut<Recording>,
    mut state: ResMut<RecordState>,
    clock: Res<SimClock>,
    settings: Res<SimSettings>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    egui::Window::new("Recording")
        .anchor(egui::Align2::LEFT_TOP, [880.0, 10.0])
        .resizable(false)
        .title_bar(false)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                let recording = state.started.is_some();
                let label = if recording {
                    "Stop and save (V)"
                } else {
                    "Record (V)"
                };
                if ui.button(label).clicked() {
                    toggle(&mut rec, &mut state, &clock);
                }
                if let Some((seg, from)) = state.started {
                    let segments = rec.segments.len() - seg;
                    let since_s = if segments == 1 {
                        (clock.tick - from) as f64 * settings.dt_s()
                    } else {
                        clock.tick as f64 * settings.dt_s()
                    };
                    ui.colored_label(
                        egui::Color32::from_rgb(230, 60, 60),
                        format!("REC {since_s:.1} s, {segments} segment(s)"),
                    );
                } else if !state.message.is_empty() {
                    ui.label(&state.message);
                }
            });
        });
    Ok(())
}
