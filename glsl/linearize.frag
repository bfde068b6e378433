#version 450
#include "common.glsl"
// Reversed infinite projection: hardware depth d = near / z, so z = near / d; the cleared
// background (d = 0) becomes far_z.
layout(set = 0, binding = 0) uniform sampler2D depth_tex;
layout(location = 0) out float out_z;
void main() {
    float d = texelFetch(depth_tex, ivec2(gl_FragCoord.xy), 0).r;
    out_z = d > 0.0 ? min(pc.near_z / d, pc.far_z) : pc.far_z;
}
