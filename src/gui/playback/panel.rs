//! The replay's timeline panel (egui): play and pause, the speed, the timeline slider, the event
//! list, and whether the re-simulation matches the recording.

use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

use super::systems::seek;
use super::timeline::{Playback, ticks_in};
use crate::gui::palette;
use crate::sim::{Restart, RunGeneration, SimClock, SimSettings};

/// Draws the panel and seeks where the user asks to.
#[allow(clippy::too_many_arguments)]
pub(super) fn timeline_panel(
    mut contexts: EguiContexts,
    mut pb: ResMut<Playback>,
    clock: Res<SimClock>,
    settings: Res<SimSettings>,
    generation: Res<RunGeneration>,
    mut time: ResMut<Time<Virtual>>,
    mut restarts: MessageWriter<Restart>,
    mut commands: Commands,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let dt = settings.dt_s();
    let total = pb.replay.total_ticks();
    let here = pb.shown_position(clock.tick);
    let mut goto: Option<u64> = None;
    egui::Window::new("Replay")
        .anchor(egui::Align2::CENTER_BOTTOM, [280.0, -10.0])
        .default_width(620.0)
        .resizable(false)
        .show(ctx, |ui| {
            let seg = &pb.replay.segments[pb.segment];
            ui.label(format!(
                "{}   segment {}/{} ({}, {})",
                pb.path.display(),
                pb.segment + 1,
                pb.replay.segments.len(),
                seg.header.cause.describe(),
                seg.header.scene.driveline.kind().code()
            ));
            ui.horizontal(|ui| {
                let playing = !time.is_paused() || pb.resume_after_seek;
                if ui
                    .button(if playing { "Pause (P)" } else { "Play (P)" })
                    .clicked()
                {
                    if !playing && here >= total {
                        goto = Some(0);
                        time.unpause();
                    } else if playing {
                        time.pause();
                        pb.resume_after_seek = false;
                    } else {
                        time.unpause();
                    }
                }
                let mut speed = time.relative_speed_f64();
                if ui
                    .add(
                        egui::Slider::new(&mut speed, 0.1..=10.0)
                            .logarithmic(true)
                            .text("speed x"),
                    )
                    .changed()
                {
                    time.set_relative_speed_f64(speed);
                }
                if ui.button("|<").on_hover_text("back to the start").clicked() {
                    goto = Some(0);
                }
            });
            // Only the user moves the timeline: a seek on release of a drag, or on a click or
            // typed value; the value shown otherwise follows the playback.
            let shown = pb.scrub_s.unwrap_or(here as f64 * dt);
            let mut at_s = shown;
            ui.spacing_mut().slider_width = 500.0;
            let slider = ui.add(
                egui::Slider::new(&mut at_s, 0.0..=total as f64 * dt)
                    .text("s of replay")
                    .fixed_decimals(2)
                    .trailing_fill(true),
            );
            if slider.drag_stopped() {
                pb.scrub_s = None;
                goto = Some(ticks_in(at_s, dt));
            } else if slider.dragged() {
                pb.scrub_s = Some(at_s);
            } else if (at_s - shown).abs() > 0.5 * dt {
                goto = Some(ticks_in(at_s, dt));
            }
            ui.horizontal(|ui| {
                egui::ComboBox::from_id_salt("events")
                    .selected_text("jump to event")
                    .width(260.0)
                    .show_ui(ui, |ui| {
                        for e in &pb.events {
                            let p = pb.position(e.segment, e.tick);
                            if ui
                                .selectable_label(
                                    false,
                                    format!("{:8.2} s  {}", p as f64 * dt, e.label),
                                )
                                .clicked()
                            {
                                goto = Some(p);
                            }
                        }
                    });
                if pb.seeking() {
                    ui.label("seeking...");
                }
            });
            match &pb.divergence {
                None => ui.colored_label(
                    palette::GOOD.egui(),
                    format!(
                        "re-simulation matches the recording bit for bit ({} samples so far)",
                        pb.matched
                    ),
                ),
                Some(d) => ui.colored_label(
                    palette::BAD.egui(),
                    format!("differs from the recording: {d}"),
                ),
            };
            if !pb.message.is_empty() {
                ui.colored_label(egui::Color32::YELLOW, &pb.message);
            }
        });
    if let Some(p) = goto {
        seek(
            &mut pb,
            p.min(total),
            &clock,
            &generation,
            &mut restarts,
            &mut commands,
        );
    }
    Ok(())
}
