//! The control panel: driveline and Rav-TVD configuration (with each arrangement's verdict and
//! why), the main parameters, actuator-force sliders, the yaw controller's toggle and status,
//! loading a scene file, and restart.

use std::path::{Path, PathBuf};

use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};

use super::file_browser::FileBrowser;
use super::input::{Manual, take_over};
use crate::driveline::{DrivelineKind, DrivelineSpec, RavConfig, RavRatios, analyse};
use crate::scene::Scene;
use crate::sim::{CommandSource, build_car};
use crate::sim::{Restart, RunCause, SimSettings};
use crate::vehicle::{Car, ControlStatus, DriveCommand};

/// What the panel edits before it is applied with a restart.
#[derive(Resource, Debug, Clone)]
pub struct Editor {
    /// The scene as edited (applied on restart).
    pub scene: Scene,
    /// The scene file typed or picked for loading.
    pub scene_path: String,
    /// The last restart or load, or why it failed.
    pub message: String,
    /// The file browser for picking a scene.
    pub browser: FileBrowser,
}

/// The control panel and its editor, in the window that drives.
pub fn plugin(app: &mut App) {
    app.add_systems(Startup, init_editor).add_systems(
        EguiPrimaryContextPass,
        control_panel.run_if(super::window_size::window_settled),
    );
}

fn init_editor(mut commands: Commands, settings: Res<SimSettings>) {
    commands.insert_resource(Editor {
        scene: settings.scene.clone(),
        scene_path: String::new(),
        message: String::new(),
        browser: FileBrowser::new(
            if Path::new("scenes").is_dir() {
                PathBuf::from("scenes")
            } else {
                PathBuf::from(".")
            },
            &["ron"],
        ),
    });
}

/// Builds the car for the edited scene and restarts, or says why it cannot.
fn apply(editor: &mut Editor, restarts: &mut MessageWriter<Restart>, cause: RunCause) {
    if let Err(e) = crate::scene::validate_scene(&editor.scene) {
        editor.message = e.to_string();
        return;
    }
    match build_car(&editor.scene) {
        Ok(car) => {
            restarts.write(Restart::new(editor.scene.clone(), car, cause));
            editor.message = format!("restarted: {}", editor.scene.name);
        }
        Err(e) => editor.message = crate::files::error_chain(&*e),
    }
}

fn control_panel(
    mut contexts: EguiContexts,
    mut editor: ResMut<Editor>,
    mut restarts: MessageWriter<Restart>,
    mut source: ResMut<CommandSource>,
    mut command: ResMut<DriveCommand>,
    mut manual: ResMut<Manual>,
    // the HUD's bottom: the Controls window starts below it
    (cars, hud_bottom): (Query<&Car>, Res<super::panels::HudBottom>),
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let control_status = cars
        .single()
        .map_or(ControlStatus::Off, |c| c.yaw_control.state.status);
    // On a narrow window the open panel would cover the car in the middle of the 3-D view: it
    // starts collapsed there (its state is egui's from then on).
    let roomy = ctx.viewport_rect().width() >= super::window_size::ROOMY_WIDTH;
    egui::Window::new("Controls")
        .anchor(egui::Align2::RIGHT_TOP, [-10.0, hud_bottom.0 + 8.0])
        .default_width(330.0)
        .default_open(roomy)
        .show(ctx, |ui| {
            let ed = &mut *editor;
            ui.horizontal(|ui| {
                ui.label("driveline");
                let mut kind = ed.scene.driveline.kind();
                egui::ComboBox::from_id_salt("driveline")
                    .selected_text(kind.code())
                    .show_ui(ui, |ui| {
                        for k in DrivelineKind::ALL {
                            ui.selectable_value(&mut kind, k, k.code());
                        }
                    });
                // Another kind starts from that kind's own defaults.
                if kind != ed.scene.driveline.kind() {
                    ed.scene.driveline = DrivelineSpec::default_for(kind);
                }
            });
            if let DrivelineSpec::RavTvd(params) = &mut ed.scene.driveline {
                ui.horizontal(|ui| {
                    ui.label("i_sl");
                    ui.add(
                        egui::DragValue::new(&mut params.ratios.i_sl)
                            .speed(0.01)
                            .range(1.01..=5.0),
                    );
                    ui.label("i_ss");
                    ui.add(
                        egui::DragValue::new(&mut params.ratios.i_ss)
                            .speed(0.01)
                            .range(1.02..=8.0),
                    );
                });
                match RavRatios::new(params.ratios.i_sl, params.ratios.i_ss) {
                    Ok(ratios) => {
                        egui::ComboBox::from_id_salt("config")
                            .selected_text(format!("configuration {}", params.config))
                            .show_ui(ui, |ui| {
                                for c in RavConfig::all() {
                                    let a = analyse(c, &ratios);
                                    let text = format!(
                                        "{:>2}: IN {} W1 {} B1 {} B2 {} - {}",
                                        c.no,
                                        c.input,
                                        c.w1,
                                        c.b1,
                                        c.b2,
                                        if a.feasible { "TVD" } else { "not a TVD" }
                                    );
                                    ui.selectable_value(&mut params.config, c.no, text)
                                        .on_hover_text(a.reason());
                                }
                            });
                        if let Ok(c) = RavConfig::table1(params.config) {
                            let a = analyse(c, &ratios);
                            ui.label(format!(
                                "{}: {}",
                                if a.feasible {
                                    "works as a TVD"
                                } else {
                                    "not a TVD"
                                },
                                a.reason()
                            ));
                        }
                    }
                    Err(e) => {
                        ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
                    }
                }
            }
            ui.horizontal(|ui| {
                ui.label("scene speed km/h");
                let sched = &mut ed.scene.maneuver.target_speed_kmh;
                ui.add(egui::DragValue::new(&mut sched.initial).range(0.0..=200.0));
            });
            if ui.button("Apply and restart").clicked() {
                apply(ed, &mut restarts, RunCause::Settings);
            }
            ui.separator();
            ui.label("drive (takes over from the scene timeline)");
            drive_controls(ui, &mut source, &mut command, &mut manual);
            ui.label(format!("yaw controller: {}", control_status.label()));
            ui.separator();
            ui.horizontal(|ui| {
                ui.label("scene file");
                ui.text_edit_singleline(&mut ed.scene_path);
                if ui.button("Browse...").clicked() {
                    ed.browser.open = true;
                }
                if ui.button("Load").clicked() {
                    load(ed, &mut restarts);
                }
            });
            if !ed.message.is_empty() {
                ui.label(&ed.message);
            }
        });
    if let Some(path) = editor.browser.show(ctx, "Open a scene") {
        editor.scene_path = path.display().to_string();
        load(&mut editor, &mut restarts);
    }
    Ok(())
}

/// The driving sliders: they show the command in force and edit copies, so the command is written
/// only by the driver: a change takes the command over first (carrying the actuators in force),
/// then applies.
fn drive_controls(
    ui: &mut egui::Ui,
    source: &mut CommandSource,
    command: &mut DriveCommand,
    manual: &mut Manual,
) {
    let mut edit = *command;
    let mut on = if *source == CommandSource::Driver {
        manual.actuator_on
    } else {
        command.actuator_n.map(|f| f > 0.0)
    };
    let mut force_n = manual.actuator_force_n;
    let mut changed = false;
    changed |= ui
        .add(egui::Slider::new(&mut edit.target_speed_kmh, 0.0..=150.0).text("target km/h"))
        .changed();
    changed |= ui
        .add(egui::Slider::new(&mut edit.steer_deg, -30.0..=30.0).text("steer deg"))
        .changed();
    for a in 0..2 {
        ui.horizontal(|ui| {
            changed |= ui.checkbox(&mut on[a], format!("act {}", a + 1)).changed();
            changed |= ui
                .add(egui::Slider::new(&mut force_n[a], 0.0..=9000.0).text("N"))
                .changed();
        });
    }
    changed |= ui
        .checkbox(&mut edit.yaw_control, "yaw controller")
        .on_hover_text(
            "closed-loop yaw-rate control: the controller sets the actuator forces, following \
             r_ref (plotted beside the yaw rate); SA and OD have no actuator",
        )
        .changed();
    if !changed {
        return;
    }
    take_over(source, command, manual);
    if *source == CommandSource::Driver {
        command.target_speed_kmh = edit.target_speed_kmh;
        command.steer_deg = edit.steer_deg;
        command.yaw_control = edit.yaw_control;
        manual.actuator_on = on;
        manual.actuator_force_n = force_n;
    }
}

/// Loads the scene file named in the editor and restarts on it, or says what is wrong with it.
fn load(editor: &mut Editor, restarts: &mut MessageWriter<Restart>) {
    let path = Path::new(&editor.scene_path).to_path_buf();
    match crate::scene::load_scene(&path) {
        Ok(scene) => {
            editor.scene = scene;
            apply(editor, restarts, RunCause::Scene);
        }
        Err(e) => editor.message = e.to_string(),
    }
}
