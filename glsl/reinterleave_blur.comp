#version 450
#include "common.glsl"
#include "pass/reinterleave.glsl"
// The compute backend's re-interleave and blur, one dispatch: the shared-memory tile is
// loaded straight from the AO layers (and view z), so the re-interleaved image is never
// written.
#include "blur_tile.glsl"
layout(set = 0, binding = 2, rg16f) uniform writeonly image2D out_image;
vec2 tile_source(ivec2 px) { return reinterleave(px); }
void main() {
    vec2 value = blur_tile();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (all(lessThan(px, imageSize(out_image)))) imageStore(out_image, px, vec4(value, 0.0, 0.0));
}
