// One of the 16 quarter-resolution passes of the deinterleaved path: it reads one layer
// of the depth array, so neighbouring pixels fetch neighbouring texels, and every pixel
// uses the layer's single jitter value. The includer binds the layer's depth and defines
// `float layer_z_at(ivec2 q)` and `vec3 layer_normal(ivec2 q, ivec2 px)` (the normal of
// full-res pixel px, which texel q of the layer stands for), and says which layer and
// jitter through g_layer, g_jitter.

float layer_z_at(ivec2 q);
vec3 layer_normal(ivec2 q, ivec2 px);
int g_layer;
vec4 g_jitter;
ivec2 g_q;
ivec2 g_layer_offset;

ivec2 full_pixel(ivec2 q) { return min(q * 4 + g_layer_offset, full_max()); }

vec3 ao_sample_pos(vec2 offset, out ivec2 pixel) {
    ivec2 q = clamp(g_q + ivec2(offset), ivec2(0), ivec2(pc.quarter_size) - 1);
    pixel = full_pixel(q);
    return view_pos(pixel, layer_z_at(q));
}

#include "ao.glsl"

float ao_layer(ivec2 q) {
    g_q = q;
    g_layer_offset = ivec2(g_layer & 3, g_layer >> 2);
    ivec2 px = full_pixel(g_q);
    float z = layer_z_at(g_q);
    vec3 n = layer_normal(g_q, px);
    return quantize_f16(estimate_ao(view_pos(px, z), px, n, g_jitter, pc.radius * pc.radius_to_screen * 0.25 / z));
}
