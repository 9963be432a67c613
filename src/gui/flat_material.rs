//! [`FlatMaterial`]: one unlit color with a one-line fragment shader, for the pad at Low quality.
//!
//! Measured under Xvfb with llvmpipe at 1280x720 (A/B in one build, interleaved runs): the pad
//! drawn with an unlit `StandardMaterial` cost about 30-40 ms of CPU a frame at Low's half render
//! scale and about 80 ms at full scale, growing with its pixels; hiding it saved that much. The
//! flat shader writes the color the unlit `StandardMaterial` wrote (its base color, linear, no
//! tonemapping at Low), so the picture is the same.

use bevy::asset::uuid_handle;
use bevy::prelude::*;
use bevy::render::render_resource::AsBindGroup;
use bevy::shader::ShaderRef;

/// The shader's handle (a fixed id, so the material can name it before it is inserted).
const SHADER: Handle<Shader> = uuid_handle!("6f0c7a2e-8d3b-4b8e-9f51-2c1e5d7a9b30");

/// A single unlit color.
#[derive(Asset, TypePath, AsBindGroup, Debug, Clone)]
pub struct FlatMaterial {
    /// The color written to every pixel (linear RGBA, alpha 1: opaque).
    #[uniform(0)]
    pub color: LinearRgba,
}

impl Material for FlatMaterial {
    fn fragment_shader() -> ShaderRef {
        SHADER.into()
    }
}

/// The material and its shader.
pub fn plugin(app: &mut App) {
    app.add_plugins(MaterialPlugin::<FlatMaterial>::default());
    if let Some(mut shaders) = app.world_mut().get_resource_mut::<Assets<Shader>>() {
        let _ = shaders.insert(
            SHADER.id(),
            Shader::from_wgsl(
                include_str!("flat_material.wgsl"),
                "tvdsim/gui/flat_material.wgsl",
            ),
        );
    }
}
