#version 450
#include "common.glsl"
// A layer pass that gathers one bounce beside its AO (the bitmask estimator alone): as
// pass/ao_layer.glsl, its taps' radiance from the same texels of the radiance layers
// (tap_radiance_tex: the tap layer's), the AO into layer i of the AO array and the
// incident radiance into layer i of the indirect array.
#define INDIRECT
layout(set = 0, binding = 0) uniform sampler2D layer_z_tex;
layout(set = 0, binding = 1) uniform sampler2D normal_tex;
layout(set = 0, binding = 2) uniform sampler2D jitter_tex;
layout(set = 0, binding = 3) uniform sampler2D tap_z_tex;
layout(set = 0, binding = 4) uniform sampler2D tap_far_tex;
layout(set = 0, binding = 5) uniform sampler2D tap_radiance_tex;
layout(location = 0) out float out_ao;
layout(location = 1) out vec4 out_indirect;
float layer_z_at(ivec2 q) { return texelFetch(layer_z_tex, q, 0).r; }
float layer_tap_z_at(ivec2 t) { return texelFetch(tap_z_tex, t, 0).r; }
float layer_tap_far_z_at(ivec2 t) { return texelFetch(tap_far_tex, t, 0).r; }
vec3 layer_normal(ivec2 q, ivec2 px) { return decode_normal(texelFetch(normal_tex, px, 0)); }
#include "layer_ao.glsl"
vec3 ao_sample_radiance() { return texelFetch(tap_radiance_tex, g_sample_tap, 0).rgb; }
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    g_layer = pc.layer;
    g_jitter = INTERLEAVE == JITTER_SIZE ? pc.jitter : layer_jitter(jitter_tex, q);
    out_ao = layer_ao(q);
    out_indirect = vec4(quantize_f16(g_indirect), 1.0);
}
