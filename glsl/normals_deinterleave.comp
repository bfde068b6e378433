#version 450
#include "common.glsl"
#include "interleave.glsl"
// The fused compute schedule's deinterleave: one thread per n x n block of full-resolution
// pixels (one texel of each layer; glsl/include/interleave.glsl), so that neighbouring
// threads write neighbouring texels of a layer. Each workgroup first loads its blocks'
// view z with a 1-pixel apron into shared memory (about 1.1 fetches a pixel at 16x16 and
// factor 4), then every thread reconstructs its blocks' normals from there and writes depth
// and normal to every layer. The normal image is never written at full resolution. Blocks reaching
// past the image's edge write the edge's values, as a clamped fetch would.
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray out_layer_z;
layout(set = 0, binding = 2, rgba8) uniform writeonly image2DArray out_layer_normals;

layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;
const uint APRON_X = gl_WorkGroupSize.x * uint(INTERLEAVE) + 2;
const uint APRON_Y = gl_WorkGroupSize.y * uint(INTERLEAVE) + 2;
shared float s_view_z[APRON_X * APRON_Y];
ivec2 g_origin;

// Every pixel a normal needs lies in the tile: a block's clamped pixels stay inside it.
float view_z_at(ivec2 px) {
    ivec2 l = px - g_origin;
    return s_view_z[l.y * int(APRON_X) + l.x];
}
#include "normals.glsl"

void main() {
    g_origin = ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy) * INTERLEAVE - 1;
    uint threads = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
    for (uint i = gl_LocalInvocationIndex; i < APRON_X * APRON_Y; i += threads) {
        ivec2 px = clamp(g_origin + ivec2(i % APRON_X, i / APRON_X), ivec2(0), full_max());
        s_view_z[i] = texelFetch(view_z_tex, px, 0).r;
    }
    memoryBarrierShared();
    barrier();
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_layer_z).xy))) return;
    for (int layer = 0; layer < LAYERS; ++layer) {
        ivec2 px = min(layer_pixel(q, layer), full_max());
        imageStore(out_layer_z, ivec3(q, layer), vec4(view_z_at(px)));
        imageStore(out_layer_normals, ivec3(q, layer), encoded_normal(px));
    }
}
