// egui's shader for bevy_egui 0.42, with its sRGB conversions moved from each pixel to each vertex.
//
// bevy_egui's own shader (render/egui.wgsl) converts every fragment's texture color from linear
// to gamma and the product back to linear: six pow() a fragment, which llvmpipe evaluates in
// software on every pixel egui covers (the whole window). Here the vertex color is made linear
// once per vertex and multiplied by the linear texture color. For a pure power-law gamma,
// linear(gamma(t) * c) = t * linear(c) exactly; with the sRGB curve the two differ only in its
// linear toe (values under 0.04), and colors are interpolated across a triangle in linear rather
// than gamma space (visible only in the one-pixel feathering of edges).

struct Transform {
    scale: vec2<f32>,
    translation: vec2<f32>,
}

struct VertexInput {
    @location(0) position: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
}

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) uv: vec2<f32>,
}

@group(0) @binding(0) var<uniform> transform: Transform;

#ifdef BINDLESS
@group(1) @binding(0) var image_texture: binding_array<texture_2d<f32>>;
@group(1) @binding(1) var image_sampler: binding_array<sampler>;
struct BindlessOffset {
    offset: u32,
};
var<immediate> offset: BindlessOffset;
#else
@group(1) @binding(0) var image_texture: texture_2d<f32>;
@group(1) @binding(1) var image_sampler: sampler;
#endif

// 0-1 linear from 0-1 sRGB gamma (the sRGB transfer function, IEC 61966-2-1).
fn linear_from_gamma_rgb(srgb: vec3<f32>) -> vec3<f32> {
    let cutoff = srgb < vec3<f32>(0.04045);
    let lower = srgb / vec3<f32>(12.92);
    let higher = pow((srgb + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let position = in.position * transform.scale + transform.translation;
    let color_linear = vec4<f32>(linear_from_gamma_rgb(in.color.rgb), in.color.a);
    return VertexOutput(vec4<f32>(position, 0.0, 1.0), color_linear, in.uv);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
#ifdef BINDLESS
    let image_texture = image_texture[offset.offset];
    let image_sampler = image_sampler[offset.offset];
#endif
    return textureSample(image_texture, image_sampler, in.uv) * in.color;
}
