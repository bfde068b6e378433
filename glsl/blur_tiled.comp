#version 450
#include "common.glsl"
// The compute backend's blur: both axes in one dispatch through shared memory, from the
// full-resolution (AO, z) image.
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;
#include "blur_tile.glsl"
layout(set = 0, binding = 1, rg16f) uniform writeonly image2D out_image;
vec2 tile_source(ivec2 px) { return texelFetch(ao_z_tex, px, 0).rg; }
void main() {
    vec2 value = blur_tile();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (all(lessThan(px, imageSize(out_image)))) imageStore(out_image, px, vec4(value, 0.0, 0.0));
}
