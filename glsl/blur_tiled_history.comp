#version 450
#include "common.glsl"
// The compute backend's blur of the history: both axes in one dispatch through shared
// memory, from the history's AO beside this frame's linear depth.
layout(set = 0, binding = 0) uniform usampler2D history_tex;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;
#include "blur_tile.glsl"
#include "history_texel.glsl"
layout(set = 0, binding = 2, rg16f) uniform writeonly image2D out_image;
vec2 tile_source(ivec2 px) { return history_ao_z(history_tex, view_z_tex, px); }
void main() {
    vec2 value = blur_tile();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (all(lessThan(px, imageSize(out_image)))) imageStore(out_image, px, vec4(value, 0.0, 0.0));
}
