//! `tvdsim replay FILE`: plays a recording in the window by re-simulating it live (the recorded
//! commands fed to the same simulation), so the car, the lever diagram and the plots are the real
//! state at every tick. A timeline panel plays and pauses, scrubs, sets the speed (0.1x-10x) and
//! jumps to events; every recorded sample the playback passes is compared bit for bit.
//!
//! Scrubbing forward runs the physics ahead as fast as it goes (a time budget per frame keeps the
//! window responsive); scrubbing back restarts the segment and runs ahead to the spot, since a
//! run can only be reproduced from its start.
//!
//! [`timeline`] is the model (positions, events, seek plans), [`systems`] drives the simulation
//! through it, [`panel`] draws it.

mod panel;
mod systems;
mod timeline;

use bevy::prelude::*;
use bevy_egui::EguiPrimaryContextPass;

pub use timeline::Playback;

use super::WindowSet;
use crate::sim::SimSystems;

/// Playback of one replay: the window's replay mode.
pub(super) struct PlaybackPlugin {
    /// The replay and where to start in it.
    pub playback: Playback,
}

impl Plugin for PlaybackPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(self.playback.clone())
            .add_systems(Startup, systems::feed_first_segment)
            .add_systems(
                FixedUpdate,
                systems::compare_sample.in_set(SimSystems::Sampled),
            )
            .add_systems(
                Update,
                (
                    systems::await_restart,
                    systems::next_segment,
                    systems::run_ahead,
                )
                    .chain()
                    .in_set(WindowSet::Simulate),
            )
            .add_systems(EguiPrimaryContextPass, panel::timeline_panel)
            .add_systems(Last, systems::report_on_exit);
    }
}
