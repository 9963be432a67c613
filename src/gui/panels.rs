//! egui panels: the lever diagram, live plots of the last seconds, a HUD and the key help.

use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use super::camera::CameraMode;
use super::history::WindowHistory;
use super::input::KEYS;
use super::lever::lever_panel;
use super::quality::QualityReason;
use super::view::View3d;
use crate::analysis as metrics;
use crate::sim::{CommandSource, Sample};
use crate::sim::{SimClock, SimSettings, SimStatus};
use crate::vehicle::Car;
use crate::vehicle::DriveCommand;
use crate::window_options::Quality;

/// Seconds of history in the strip charts.
const PLOT_WINDOW_S: f64 = 10.0;
/// Wall seconds over which the HUD's real-time factor is taken.
const RTF_WINDOW_S: f64 = 3.0;
/// The HUD's circle is fitted over at most this many seconds of the steady part (the most
/// recent), and refitted at most every [`FIT_EVERY_S`] of scene time: a fit over the whole of a
/// long drive every frame grew with the drive.
const FIT_SPAN_S: f64 = 30.0;
/// Scene seconds between two circle fits.
const FIT_EVERY_S: f64 = 0.5;
/// The lever panel's widest default share of the window's width (the rest is the 3-D view).
const PANEL_SHARE: f32 = 0.38;

/// The lever diagram, the plots, the HUD and the key help.
pub fn plugin(app: &mut App) {
    if !app.is_plugin_added::<FrameTimeDiagnosticsPlugin>() {
        app.add_plugins(FrameTimeDiagnosticsPlugin::default());
    }
    app.init_resource::<HudBottom>()
        .add_systems(EguiPrimaryContextPass, draw_panels);
}

/// Where the HUD window ended last frame (egui points from the top), so the Controls window
/// below it starts under the HUD's last line however many lines the HUD has (a fixed offset let
/// a two-line quality reason push the physics line behind the Controls button).
#[derive(Resource, Debug, Clone, Copy)]
pub struct HudBottom(pub f32);

impl Default for HudBottom {
    /// About the HUD's height with one line per row, before it was first drawn.
    fn default() -> Self {
        HudBottom(200.0)
    }
}

/// Every `n`-th of `len` items so that at most `max_points` remain (the quality's
/// `max_plot_points`): a line costs the same to draw however densely it was sampled.
fn thin_step(len: usize, max_points: usize) -> usize {
    len.div_ceil(max_points.max(1)).max(1)
}

fn strip<'a>(
    recent: &[&Sample],
    max_points: usize,
    name: &str,
    f: impl Fn(&Sample) -> f64 + 'a,
) -> Line<'a> {
    let step = thin_step(recent.len(), max_points);
    Line::new(
        name.to_string(),
        PlotPoints::from_iter(recent.iter().step_by(step).map(move |s| [s.t_s, f(s)])),
    )
}

/// The HUD's circle radius, refitted over a bounded recent part of the drive.
#[derive(Default)]
struct FitCache {
    /// Scene time of the last fit, and the ring's push count then.
    at: Option<(f64, u64)>,
    radius_m: Option<f64>,
}

impl FitCache {
    fn radius(&mut self, scene: &crate::scene::Scene, history: &WindowHistory) -> Option<f64> {
        let now = history.last().map_or(0.0, |s| s.t_s);
        let stale = match self.at {
            None => true,
            // a restart rewinds the time
            Some((t, _)) => now < t || now - t >= FIT_EVERY_S,
        };
        if stale && self.at.map(|(_, n)| n) != Some(history.pushed()) {
            let recent: Vec<Sample> = history.recent(FIT_SPAN_S).cloned().collect();
            self.radius_m = metrics::radii(metrics::steady_part(scene, &recent)).circle_fit_m;
            self.at = Some((now, history.pushed()));
        }
        self.radius_m
    }
}

/// Plots are rebuilt at the quality's interval; in between the last frame's points are shown.
#[derive(Default)]
struct PlotCache {
    built_at_s: Option<f64>,
    recent: Vec<Sample>,
    path: Vec<[f64; 2]>,
}

#[allow(clippy::too_many_arguments)]
fn draw_panels(
    mut contexts: EguiContexts,
    cars: Query<&Car>,
    history: Res<WindowHistory>,
    quality_res: (ResMut<Quality>, ResMut<QualityReason>),
    (mut view, mut hud_bottom): (ResMut<View3d>, ResMut<HudBottom>),
    settings: Res<SimSettings>,
    status: Res<SimStatus>,
    command: Res<DriveCommand>,
    source: Res<CommandSource>,
    view_toggles: (
        ResMut<CameraMode>,
        ResMut<super::vehicle_visual::ShowForces>,
    ),
    times: (Res<Time<Virtual>>, Res<Time<Real>>),
    clock: Res<SimClock>,
    diagnostics: Res<DiagnosticsStore>,
    timing: Res<super::stepping::PhysicsTiming>,
    mut recent_ticks: Local<std::collections::VecDeque<(f64, u64)>>,
    mut caches: Local<(FitCache, PlotCache)>,
) -> Result {
    let (mut quality, mut reason) = quality_res;
    let (time, real) = times;
    let (mut camera, mut forces) = view_toggles;
    let (fit, plots) = &mut *caches;
    // real-time factor of the window: simulated over wall seconds in the last few wall seconds
    let now_s = real.elapsed_secs_f64();
    if recent_ticks.back().is_some_and(|&(_, t)| t > clock.tick) {
        recent_ticks.clear(); // a restart
    }
    recent_ticks.push_back((now_s, clock.tick));
    while recent_ticks.len() > 2 && recent_ticks[0].0 < now_s - RTF_WINDOW_S {
        recent_ticks.pop_front();
    }
    let rtf = match (recent_ticks.front(), recent_ticks.back()) {
        (Some(&(t0, k0)), Some(&(t1, k1))) if t1 > t0 => {
            (k1 - k0) as f64 * settings.dt_s() / (t1 - t0)
        }
        _ => 0.0,
    };
    let ctx = contexts.ctx_mut()?;
    // between the two frames of a restart there is no car: the panels stay, without the lever
    let car = cars.single().ok();
    let now = history.last().map_or(0.0, |s| s.t_s);
    let interval = quality.knobs().plot_interval_s;
    let max_points = quality.knobs().max_plot_points;
    if plots
        .built_at_s
        .is_none_or(|t| now < t || now - t >= interval)
    {
        plots.built_at_s = Some(now);
        plots.recent.clear();
        plots.recent.extend(history.recent(PLOT_WINDOW_S).cloned());
        let all = history.samples();
        plots.path.clear();
        plots.path.extend(
            all.iter()
                .step_by(thin_step(all.len(), max_points))
                .chain(all.back())
                .map(|s| [s.x_m, s.y_m]),
        );
    }
    let recent: Vec<&Sample> = plots.recent.iter().collect();
    let recent = &recent[..];

    // egui 0.36 panels live in a Ui: one covering the whole viewport, behind everything.
    let mut viewport = egui::Ui::new(
        ctx.clone(),
        "viewport".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let panel_width = (PANEL_SHARE * ctx.viewport_rect().width()).min(560.0);
    egui::Panel::left("lever")
        .default_size(panel_width)
        .show(&mut viewport, |ui| {
            match car {
                Some(car) => {
                    ui.heading(format!("{} driveline", car.driveline.kind()));
                    lever_panel(ui, &car.driveline);
                }
                None => {
                    ui.heading("restarting...");
                }
            }
            ui.separator();
            // `span`: the y range always shown, so numerical noise around zero is not blown up
            // to fill the strip
            let plot = |ui: &mut egui::Ui, id: &str, span: Option<[f64; 2]>, lines: Vec<Line>| {
                let mut p = Plot::new(id.to_string())
                    .height(120.0)
                    .legend(Legend::default());
                if let Some([lo, hi]) = span {
                    p = p.include_y(lo).include_y(hi);
                }
                p.show(ui, |p| {
                    for l in lines {
                        p.line(l);
                    }
                });
            };
            ui.label("wheel speeds (rad/s)");
            plot(
                ui,
                "omega",
                None,
                ["fl", "fr", "rl", "rr"]
                    .iter()
                    .enumerate()
                    .map(|(k, n)| strip(recent, max_points, n, move |s| s.wheels[k].omega_radps))
                    .collect(),
            );
            ui.label("traction Fx and normal load Fz, rear (N)");
            plot(
                ui,
                "forces",
                None,
                vec![
                    strip(recent, max_points, "rl Fx", |s| s.wheels[2].fx_n),
                    strip(recent, max_points, "rr Fx", |s| s.wheels[3].fx_n),
                    strip(recent, max_points, "rl Fz", |s| s.wheels[2].fz_n),
                    strip(recent, max_points, "rr Fz", |s| s.wheels[3].fz_n),
                ],
            );
            ui.label(
                "yaw rate and the controller's reference r_ref (deg/s), lateral acceleration \
                 (m/s^2), actuator torque / 10 (N m)",
            );
            plot(
                ui,
                "yaw",
                Some([-1.0, 1.0]),
                vec![
                    strip(recent, max_points, "yaw rate", |s| s.yaw_rate_degps),
                    strip(recent, max_points, "r_ref", |s| s.yaw_rate_ref_degps),
                    strip(recent, max_points, "a_y", |s| s.lateral_accel_mps2),
                    strip(recent, max_points, "act1 / 10", |s| {
                        s.actuators[0].torque_nm / 10.0
                    }),
                    strip(recent, max_points, "act2 / 10", |s| {
                        s.actuators[1].torque_nm / 10.0
                    }),
                ],
            );
            ui.label("trajectory (m)");
            Plot::new("map")
                .height(200.0)
                .data_aspect(1.0)
                .show(ui, |p| {
                    p.line(Line::new(
                        "path",
                        PlotPoints::from_iter(plots.path.iter().copied()),
                    ));
                });
        });
    // the 3-D view fills what the panel leaves
    super::view::paint(ctx, &mut view, viewport.available_rect_before_wrap());

    let last = history.last().cloned().unwrap_or_default();
    let radius = fit.radius(&settings.scene, &history);
    let fps = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FPS)
        .and_then(|d| d.smoothed())
        .unwrap_or(0.0);
    let hud = egui::Window::new("HUD")
        .anchor(egui::Align2::RIGHT_TOP, [-10.0, 10.0])
        .resizable(false)
        .show(ctx, |ui| {
            ui.monospace(format!(
                "t {:7.2} s   speed {:6.1} km/h (target {:.0})",
                last.t_s, last.speed_kmh, command.target_speed_kmh
            ));
            ui.monospace(format!(
                "steer {:+5.1} deg   radius {}",
                command.steer_deg,
                radius.map_or("-".to_string(), |r| format!("{r:.1} m"))
            ));
            ui.monospace(format!(
                "actuators {:.0} / {:.0} N   input {}",
                command.actuator_n[0],
                command.actuator_n[1],
                match *source {
                    CommandSource::Timeline => "scene",
                    CommandSource::Driver => "keyboard",
                    CommandSource::Replay => "replay",
                }
            ));
            ui.horizontal(|ui| {
                ui.label("camera (C)");
                for mode in [CameraMode::Chase, CameraMode::TopDown, CameraMode::orbit()] {
                    let on = camera.label() == mode.label();
                    if ui.selectable_label(on, mode.label()).clicked() && !on {
                        *camera = mode;
                    }
                }
                ui.checkbox(&mut forces.0, "force arrows (F)");
            });
            ui.horizontal(|ui| {
                ui.label("quality (G)");
                for q in Quality::ALL {
                    if ui.selectable_label(*quality == q, q.label()).clicked() && *quality != q {
                        *quality = q;
                        reason.0 = "chosen in the HUD".to_string();
                    }
                }
            });
            ui.monospace(format!("quality {}: {}", quality.label(), reason.0));
            ui.monospace(format!(
                "{:.1} fps   time x{:.2}{}   real time x{:.2}",
                fps,
                time.relative_speed_f64(),
                if time.is_paused() { " (paused)" } else { "" },
                rtf
            ));
            ui.monospace(format!(
                "physics {:.1} ms/frame, {:.0} us/tick{}",
                timing.last_frame_physics_s * 1e3,
                timing.tick_cost_s * 1e6,
                if timing.budget_limited {
                    "  (at its budget: slower than asked)"
                } else {
                    ""
                }
            ));
            let outcome = if status.diverged_at_s.is_some() {
                "diverged"
            } else if status.rollover_at_s.is_some() {
                "rollover"
            } else if status.spin_at_s.is_some() {
                "spin"
            } else if radius.is_some() {
                "circle"
            } else {
                "straight"
            };
            ui.monospace(format!("outcome so far: {outcome}"));
            if status.finished {
                ui.colored_label(
                    egui::Color32::YELLOW,
                    format!("run over: {}", status.stop_reason),
                );
            }
        });
    if let Some(hud) = hud {
        hud_bottom.0 = hud.response.rect.bottom();
    }
    egui::Window::new("Keys")
        .anchor(egui::Align2::RIGHT_BOTTOM, [-10.0, -10.0])
        .default_open(false)
        .show(ctx, |ui| {
            for (k, what) in KEYS {
                ui.monospace(format!("{k:<14} {what}"));
            }
            ui.separator();
            ui.label("gamepad");
            for (b, what) in super::gamepad::BUTTONS {
                ui.monospace(format!("{b:<14} {what}"));
            }
        });
    Ok(())
}
