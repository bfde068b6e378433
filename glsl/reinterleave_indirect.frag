#version 450
#include "common.glsl"
#include "interleave.glsl"
// The indirect layers back to full resolution: pixel px takes its texel of its layer.
layout(set = 0, binding = 0) uniform sampler2DArray indirect_array;
layout(location = 0) out vec4 out_indirect;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    out_indirect = texelFetch(indirect_array, ivec3(layer_texel(px), layer_of(px)), 0);
}
