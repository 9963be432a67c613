//! The 3-D view as an image: the 3-D camera renders into a texture sized to the part of the window
//! the lever panel leaves, times the quality's render scale, and egui paints that texture there.
//!
//! So a software renderer shades only the pixels a user sees (nothing behind the lever panel),
//! and at Low a quarter of them (half per side), while egui, drawn by its own window camera,
//! stays sharp at the window's resolution.

use bevy::camera::RenderTarget;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy_egui::{
    EguiGlobalSettings, EguiTextureHandle, EguiUserTextures, PrimaryEguiContext, egui,
};

use super::WindowSet;
use crate::window_options::Quality;

/// The texture the 3-D camera renders into and where egui shows it.
#[derive(Resource, Debug)]
pub struct View3d {
    /// The 3-D camera's target.
    pub image: Handle<Image>,
    texture: egui::TextureId,
    /// Where the view was painted last frame (egui points), `None` before the first paint.
    rect: Option<egui::Rect>,
    /// Physical pixels per egui point.
    pixels_per_point: f32,
}

/// The layer nothing is on: the window camera draws egui only.
const UI_ONLY_LAYER: usize = 31;

/// The view's texture, the window camera egui draws with, and the texture's resizing.
pub fn plugin(app: &mut App) {
    // egui goes on the window camera spawned here, not on the first camera (the 3-D one, which
    // renders into a texture)
    app.insert_resource(EguiGlobalSettings {
        auto_create_primary_context: false,
        ..default()
    })
    .add_systems(Startup, setup_view)
    .add_systems(Update, resize_view.in_set(WindowSet::Views));
}

/// Makes the texture and the window camera; the 3-D camera targets [`View3d::image`].
pub(super) fn setup_view(
    mut commands: Commands,
    mut images: ResMut<Assets<Image>>,
    mut textures: ResMut<EguiUserTextures>,
) {
    let image = images.add(Image::new_target_texture(
        16,
        16,
        TextureFormat::Bgra8UnormSrgb,
        None,
    ));
    let texture = textures.add_image(EguiTextureHandle::Strong(image.clone()));
    commands.insert_resource(View3d {
        image,
        texture,
        rect: None,
        pixels_per_point: 1.0,
    });
    commands.spawn((
        Camera2d,
        Camera {
            order: 1,
            clear_color: ClearColorConfig::Custom(Color::srgb(0.11, 0.11, 0.11)),
            ..default()
        },
        Msaa::Off,
        RenderLayers::layer(UI_ONLY_LAYER),
        PrimaryEguiContext,
    ));
}

/// The 3-D camera's render target.
pub(super) fn target(view: &View3d) -> RenderTarget {
    RenderTarget::Image(view.image.clone().into())
}

/// The texture size for a view of `size_points` egui points at `pixels_per_point` and a render
/// scale: at least one pixel per side.
pub fn texture_size(size_points: egui::Vec2, pixels_per_point: f32, scale: f32) -> UVec2 {
    let px = |p: f32| ((p * pixels_per_point * scale).round() as u32).max(1);
    UVec2::new(px(size_points.x), px(size_points.y))
}

/// Paints the 3-D view into `rect` (the window's part the panels leave) and remembers it, so the
/// texture follows the rect's size on the next frame.
pub(super) fn paint(ctx: &egui::Context, view: &mut View3d, rect: egui::Rect) {
    view.rect = Some(rect);
    view.pixels_per_point = ctx.pixels_per_point();
    ctx.layer_painter(egui::LayerId::background()).image(
        view.texture,
        rect,
        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
        egui::Color32::WHITE,
    );
}

/// Resizes the texture when the view's rect or the render scale changed (the camera's aspect
/// follows its target's size).
fn resize_view(view: Res<View3d>, quality: Res<Quality>, mut images: ResMut<Assets<Image>>) {
    let Some(rect) = view.rect else {
        return;
    };
    let want = texture_size(
        rect.size(),
        view.pixels_per_point,
        quality.knobs().render_scale,
    );
    let Some(image) = images.get(&view.image) else {
        return;
    };
    if image.size() != want
        && let Some(mut image) = images.get_mut(&view.image)
    {
        image.resize(bevy::render::render_resource::Extent3d {
            width: want.x,
            height: want.y,
            depth_or_array_layers: 1,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_texture_is_the_view_times_the_render_scale() {
        let v = egui::vec2(1040.0, 900.0);
        assert_eq!(texture_size(v, 1.0, 1.0), UVec2::new(1040, 900));
        assert_eq!(texture_size(v, 1.0, 0.5), UVec2::new(520, 450));
        assert_eq!(texture_size(v, 2.0, 0.5), UVec2::new(1040, 900));
        // a collapsed view keeps a valid texture
        assert_eq!(
            texture_size(egui::vec2(0.0, -3.0), 1.0, 0.5),
            UVec2::new(1, 1)
        );
    }
}
