#version 450
#include "common.glsl"
// The raster-layered schedule's layer passes: every layer in one instanced draw, instance i
// writing layer i of the AO array (glsl/layered.vert), each fragment still reading layer i
// of the depth array only, with the jitter of the pixels it stands for, and the
// full-resolution normals (nvpro gl_ssao's single-pass variant).
layout(set = 0, binding = 0) uniform sampler2DArray layer_z_array;
layout(set = 0, binding = 1) uniform sampler2D normal_tex;
layout(set = 0, binding = 2) uniform sampler2D jitter_tex;
layout(set = 0, binding = 3) uniform sampler2DArray far_z_array;
layout(location = 0) flat in int v_layer;
layout(location = 0) out float out_ao;
#include "layer_ao.glsl"
float layer_z_at(ivec2 q) { return texelFetch(layer_z_array, ivec3(q, g_layer), 0).r; }
float layer_tap_z_at(ivec2 t) { return texelFetch(layer_z_array, ivec3(t, g_tap_layer), 0).r; }
float layer_tap_far_z_at(ivec2 t) { return texelFetch(far_z_array, ivec3(t, g_tap_layer), 0).r; }
vec3 layer_normal(ivec2 q, ivec2 px) { return decode_normal(texelFetch(normal_tex, px, 0)); }
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    g_layer = v_layer;
    g_jitter = layer_jitter(jitter_tex, q);
    out_ao = layer_ao(q);
}
