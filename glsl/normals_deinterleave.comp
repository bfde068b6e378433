#version 450
#include "common.glsl"
// The compute default's deinterleave: one dispatch over the full-resolution pixels that
// reconstructs each normal from a shared-memory tile of view z (about 1.3 fetches a pixel
// at 16x16, against 6 for the separate normals and deinterleave passes) and writes the
// pixel's depth and normal to their layer, (y&3)*4 + (x&3) at (x>>2, y>>2). The normal
// image is never written at full resolution. Threads past the image's edge (up to the
// quarter-resolution grid's last 4x4 block) write the edge's values, as a clamped fetch
// would.
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray out_layer_z;
layout(set = 0, binding = 2, rgba8) uniform writeonly image2DArray out_layer_normals;

layout(local_size_x_id = 0, local_size_y_id = 1) in;
const uint APRON_X = gl_WorkGroupSize.x + 2;
const uint APRON_Y = gl_WorkGroupSize.y + 2;
shared float s_view_z[APRON_X * APRON_Y];
ivec2 g_origin;

// The tile was loaded clamped, so coordinates past the image read the edge. A workgroup
// narrower than a 4x4 block may start past the edge, and its clamped pixels' neighbours
// fall outside its tile: those come from the texture.
float view_z_at(ivec2 px) {
    ivec2 l = px - g_origin;
    if (any(lessThan(l, ivec2(0))) || any(greaterThanEqual(l, ivec2(APRON_X, APRON_Y)))) {
        return texelFetch(view_z_tex, clamp(px, ivec2(0), full_max()), 0).r;
    }
    return s_view_z[l.y * int(APRON_X) + l.x];
}
#include "normals.glsl"

void main() {
    g_origin = ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy) - 1;
    uint threads = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
    for (uint i = gl_LocalInvocationIndex; i < APRON_X * APRON_Y; i += threads) {
        ivec2 px = clamp(g_origin + ivec2(i % APRON_X, i / APRON_X), ivec2(0), full_max());
        s_view_z[i] = texelFetch(view_z_tex, px, 0).r;
    }
    memoryBarrierShared();
    barrier();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    ivec3 texel = ivec3(px >> 2, (px.y & 3) * 4 + (px.x & 3));
    if (any(greaterThanEqual(texel.xy, imageSize(out_layer_z).xy))) return;
    ivec2 edge = min(px, full_max());
    imageStore(out_layer_z, texel, vec4(view_z_at(edge)));
    imageStore(out_layer_normals, texel, encoded_normal(edge));
}
