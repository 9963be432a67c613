// One color, nothing else: the pad at Low quality. Bevy's StandardMaterial runs its whole PBR
// fragment path even when unlit (texture flags, fog, dithering, the post-lighting steps), which on
// llvmpipe cost about 40 ms a frame over the pad's pixels at half render scale.
#import bevy_pbr::forward_io::VertexOutput

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> color: vec4<f32>;

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    return color;
}
