#version 450
#include "common.glsl"
#include "blur.glsl"
// Separable cross-bilateral blur; pc.mode picks the axis (0: x, 1: y).
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;
layout(location = 0) out vec2 out_ao_z;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    ivec2 axis = pc.mode == 0 ? ivec2(1, 0) : ivec2(0, 1);
    vec2 centre = texelFetch(ao_z_tex, px, 0).rg;
    float sum = centre.r;
    float weight_sum = 1.0;
    for (int r = 1; r <= BLUR_RADIUS; ++r) {
        vec2 a = texelFetch(ao_z_tex, clamp(px + axis * r, ivec2(0), full_max()), 0).rg;
        vec2 b = texelFetch(ao_z_tex, clamp(px - axis * r, ivec2(0), full_max()), 0).rg;
        float wa = blur_weight(r, a.g - centre.g);
        float wb = blur_weight(r, b.g - centre.g);
        sum += wa * a.r + wb * b.r;
        weight_sum += wa + wb;
    }
    out_ao_z = vec2(quantize_f16(sum / weight_sum), centre.g);
}
