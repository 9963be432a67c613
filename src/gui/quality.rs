//! The window's graphics quality: [`Quality`] Low, Medium or High, chosen on the command line
//! (`--quality`), with the G key or in the HUD, and by default from the adapter: Low on a software
//! rasterizer (Mesa's llvmpipe / lavapipe, which wgpu reports as a CPU device), High otherwise.
//!
//! Low keeps everything a user reads (the car and its wheels, the pad's lines and cones, the lever
//! diagram, the plots, the HUD) and drops what costs a software renderer most for least: shadows,
//! MSAA and tonemapping, the PBR shading of the pad, the 3-D view at half its pixels per side (egui stays sharp at the
//! window's own resolution), and the plots redrawn a few times a second instead of every frame.
//! The costs behind these choices were measured under Xvfb with llvmpipe (see the README's
//! frame-time breakdown).

use bevy::prelude::*;
use bevy::render::renderer::RenderAdapterInfo;

use super::WindowSet;
use crate::window_options::{Quality, QualityRequest};

/// What a quality level turns on; one place, so the level's meaning is read off one table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityKnobs {
    /// Shadow maps from the sun.
    pub shadows: bool,
    /// Multisample anti-aliasing samples (1 = off).
    pub msaa_samples: u32,
    /// Tonemapping and its deband dither (off: colors go out as rendered).
    pub tonemapping: bool,
    /// The pad (most of the view's pixels) is lit by the PBR shader; off, it is drawn unlit in
    /// its base color, which on a flat pad under one sun looks nearly the same.
    pub lit_pad: bool,
    /// The 3-D view's pixels per window pixel, per side (1 = full resolution).
    pub render_scale: f32,
    /// Plots are rebuilt at most this often (s); between rebuilds the last points are shown.
    pub plot_interval_s: f64,
    /// At most this many points per plotted line (each segment is a few triangles for the
    /// renderer to set up; 200 over a 10 s strip is still one every 2-3 pixels of the panel).
    pub max_plot_points: usize,
    /// Drop shadows under egui's windows (the HUD, Controls, Keys): a blurred rectangle drawn
    /// under each, more pixels to blend.
    pub ui_shadows: bool,
}

impl Quality {
    /// What this level draws.
    pub fn knobs(self) -> QualityKnobs {
        match self {
            Quality::Low => QualityKnobs {
                shadows: false,
                msaa_samples: 1,
                tonemapping: false,
                lit_pad: false,
                render_scale: 0.5,
                plot_interval_s: 0.25,
                max_plot_points: 200,
                ui_shadows: false,
            },
            Quality::Medium => QualityKnobs {
                shadows: true,
                msaa_samples: 1,
                tonemapping: true,
                lit_pad: true,
                render_scale: 0.75,
                plot_interval_s: 0.1,
                max_plot_points: 400,
                ui_shadows: true,
            },
            Quality::High => QualityKnobs {
                shadows: true,
                msaa_samples: 4,
                tonemapping: true,
                lit_pad: true,
                render_scale: 1.0,
                plot_interval_s: 0.0,
                max_plot_points: 600,
                ui_shadows: true,
            },
        }
    }
}

/// Why the window runs at its quality, in words for the HUD.
#[derive(Resource, Debug, Clone, Default)]
pub struct QualityReason(pub String);

/// The level `auto` picks for an adapter, and why: Low when wgpu reports a CPU device (a software
/// rasterizer such as llvmpipe or lavapipe draws every pixel on the CPU), High otherwise.
pub fn auto_quality(info: &wgpu_types::AdapterInfo) -> (Quality, String) {
    if info.device_type == wgpu_types::DeviceType::Cpu {
        (
            Quality::Low,
            format!("auto: {} is a software rasterizer", info.name),
        )
    } else {
        (
            Quality::High,
            format!("auto: {} ({:?})", info.name, info.device_type),
        )
    }
}

/// The quality setting: the startup choice, the G key, and the resource others read.
pub(super) struct QualityPlugin {
    /// What the command line asked for.
    pub request: QualityRequest,
}

impl Plugin for QualityPlugin {
    fn build(&self, app: &mut App) {
        // Low until the adapter is known: a first frame at High on a software renderer would
        // cost seconds.
        let (quality, reason) = match self.request {
            QualityRequest::Fixed(q) => (q, "--quality".to_string()),
            QualityRequest::Auto => (Quality::Low, "auto: adapter not known yet".to_string()),
        };
        app.insert_resource(quality)
            .insert_resource(QualityReason(reason))
            .add_systems(Update, cycle_key.in_set(WindowSet::Input))
            .add_systems(bevy_egui::EguiPrimaryContextPass, ui_follows_quality);
        if self.request == QualityRequest::Auto {
            app.add_systems(PreStartup, choose_from_adapter);
        } else {
            app.add_systems(PreStartup, |q: Res<Quality>, r: Res<QualityReason>| {
                info!("quality {} ({})", q.label(), r.0);
            });
        }
    }
}

fn choose_from_adapter(
    adapter: Option<Res<RenderAdapterInfo>>,
    mut quality: ResMut<Quality>,
    mut reason: ResMut<QualityReason>,
) {
    if let Some(info) = adapter {
        let (q, why) = auto_quality(&info);
        *quality = q;
        reason.0 = why;
    }
    info!("quality {} ({})", quality.label(), reason.0);
}

/// egui's window shadows follow the quality (set when it changes: an egui-wide option, kept by
/// the context).
fn ui_follows_quality(
    mut contexts: bevy_egui::EguiContexts,
    quality: Res<Quality>,
    mut applied: Local<Option<Quality>>,
) -> Result {
    if *applied == Some(*quality) {
        return Ok(());
    }
    let knobs = quality.knobs();
    let ctx = contexts.ctx_mut()?;
    ctx.global_style_mut(|s| {
        let shadow = |on: bool, default: bevy_egui::egui::Shadow| {
            if on {
                default
            } else {
                bevy_egui::egui::Shadow::NONE
            }
        };
        // the theme's own shadows when on
        let theme = if s.visuals.dark_mode {
            bevy_egui::egui::Visuals::dark()
        } else {
            bevy_egui::egui::Visuals::light()
        };
        s.visuals.window_shadow = shadow(knobs.ui_shadows, theme.window_shadow);
        s.visuals.popup_shadow = shadow(knobs.ui_shadows, theme.popup_shadow);
    });
    *applied = Some(*quality);
    Ok(())
}

/// G cycles the quality.
fn cycle_key(
    keys: Res<ButtonInput<KeyCode>>,
    mut quality: ResMut<Quality>,
    mut reason: ResMut<QualityReason>,
) {
    if keys.just_pressed(KeyCode::KeyG) {
        *quality = quality.next();
        reason.0 = "G key".to_string();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn adapter(name: &str, device_type: wgpu_types::DeviceType) -> wgpu_types::AdapterInfo {
        wgpu_types::AdapterInfo {
            name: name.to_string(),
            vendor: 0,
            device: 0,
            device_type,
            device_pci_bus_id: String::new(),
            driver: String::new(),
            driver_info: String::new(),
            backend: wgpu_types::Backend::Vulkan,
            subgroup_min_size: 8,
            subgroup_max_size: 8,
            transient_saves_memory: false,
        }
    }

    #[test]
    fn auto_is_low_on_a_software_rasterizer_and_high_on_a_gpu() {
        let (q, why) = auto_quality(&adapter(
            "llvmpipe (LLVM 15.0.6, 256 bits)",
            wgpu_types::DeviceType::Cpu,
        ));
        assert_eq!(q, Quality::Low);
        assert!(why.contains("llvmpipe"), "{why}");
        for gpu in [
            wgpu_types::DeviceType::DiscreteGpu,
            wgpu_types::DeviceType::IntegratedGpu,
        ] {
            assert_eq!(auto_quality(&adapter("gpu", gpu)).0, Quality::High);
        }
    }

    #[test]
    fn quality_requests_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!("auto".parse(), Ok(QualityRequest::Auto));
        assert_eq!("LOW".parse(), Ok(QualityRequest::Fixed(Quality::Low)));
        assert_eq!("high".parse(), Ok(QualityRequest::Fixed(Quality::High)));
        let e = "ultra".parse::<QualityRequest>().unwrap_err();
        assert!(
            e.contains("ultra") && e.contains("low, medium, high, auto"),
            "{e}"
        );
    }

    #[test]
    fn each_level_draws_no_more_than_the_next() {
        for w in Quality::ALL.windows(2) {
            let (lo, hi) = (w[0].knobs(), w[1].knobs());
            assert!(lo.render_scale <= hi.render_scale);
            assert!(lo.msaa_samples <= hi.msaa_samples);
            assert!(lo.plot_interval_s >= hi.plot_interval_s);
            assert!(lo.max_plot_points <= hi.max_plot_points);
            assert!(!lo.shadows || hi.shadows);
            assert!(!lo.lit_pad || hi.lit_pad);
            assert!(!lo.ui_shadows || hi.ui_shadows);
        }
    }
}
