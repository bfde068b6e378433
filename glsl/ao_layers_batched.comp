#version 450
#include "common.glsl"
// The fused compute schedule's layer passes: every layer in one dispatch (z = layer). Each
// workgroup still reads one layer only, with that layer's jitter, and the normals come
// deinterleaved too (normals_deinterleave.comp), so that neighbouring threads read
// neighbouring texels for them as well.
layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;
layout(set = 0, binding = 0) uniform sampler2DArray layer_z_array;
layout(set = 0, binding = 1) uniform sampler2DArray layer_normals;
layout(set = 0, binding = 2) uniform sampler2D jitter_tex;
layout(set = 0, binding = 3) uniform sampler2DArray far_z_array;
layout(set = 0, binding = 4, r16f) uniform writeonly image2DArray out_layers;
#include "layer_ao.glsl"
float layer_z_at(ivec2 q) { return texelFetch(layer_z_array, ivec3(q, g_layer), 0).r; }
float layer_tap_z_at(ivec2 t) { return texelFetch(layer_z_array, ivec3(t, g_tap_layer), 0).r; }
float layer_tap_far_z_at(ivec2 t) { return texelFetch(far_z_array, ivec3(t, g_tap_layer), 0).r; }
vec3 layer_normal(ivec2 q, ivec2 px) { return decode_normal(texelFetch(layer_normals, ivec3(q, g_layer), 0)); }
void main() {
    ivec3 q = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(q.xy, imageSize(out_layers).xy))) return;
    g_layer = q.z;
    g_jitter = layer_jitter(jitter_tex, q.xy);
    imageStore(out_layers, q, vec4(layer_ao(q.xy)));
}
