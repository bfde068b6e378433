// One of the deinterleaved path's layer passes in the paper's shape: it reads one layer (a
// single-layer view of the depth array) and the full-resolution normal image; the layer
// and, where a layer is one jitter entry (the paper's case), its jitter come as push
// constants. Its taps read tap_z_tex: the same layer, or with the layer shift the one this
// frame's displacement names (src/ssao/passes/ao_layers.rs binds it), and their far sides
// the same layer of the far-side layers (tap_far_tex).
#define PASS_OUTPUT float
#define PASS_FORMAT r16f
layout(set = 0, binding = 0) uniform sampler2D layer_z_tex;
layout(set = 0, binding = 1) uniform sampler2D normal_tex;
layout(set = 0, binding = 2) uniform sampler2D jitter_tex;
layout(set = 0, binding = 3) uniform sampler2D tap_z_tex;
layout(set = 0, binding = 4) uniform sampler2D tap_far_tex;
float layer_z_at(ivec2 q) { return texelFetch(layer_z_tex, q, 0).r; }
float layer_tap_z_at(ivec2 t) { return texelFetch(tap_z_tex, t, 0).r; }
float layer_tap_far_z_at(ivec2 t) { return texelFetch(tap_far_tex, t, 0).r; }
vec3 layer_normal(ivec2 q, ivec2 px) { return decode_normal(texelFetch(normal_tex, px, 0)); }
#include "layer_ao.glsl"
float ao_layer(ivec2 q) {
    g_layer = pc.layer;
    g_jitter = INTERLEAVE == JITTER_SIZE ? pc.jitter : layer_jitter(jitter_tex, q);
    return layer_ao(q);
}
