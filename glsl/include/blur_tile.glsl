// Both blur axes in one compute dispatch. Each workgroup loads its tile of (AO, z) with a
// BLUR_RADIUS apron into shared memory once (about 1.9 fetches a pixel at 16x16, against
// 14 for two separate passes, and no intermediate image), blurs it along x, apron rows
// included, into a second tile, then along y. The taps, their clamping to the image, the
// order of the arithmetic and the f16 truncation of the x result are those of the two
// separate passes, so the result is the same to the bit.
//
// Needs `vec2 tile_source(ivec2 px)` from the includer: the unblurred (AO, z) of the
// full-resolution pixel px (inside the image). The workgroup size is the pipeline's
// specialisation constants, which size the tiles too (the device checks they fit its
// shared memory).

#include "blur.glsl"

vec2 tile_source(ivec2 px);

layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;

const uint TILE_X = gl_WorkGroupSize.x;
const uint TILE_Y = gl_WorkGroupSize.y;
const uint APRON_X = TILE_X + 2 * BLUR_RADIUS;
const uint APRON_Y = TILE_Y + 2 * BLUR_RADIUS;
shared vec2 s_source[APRON_X * APRON_Y];  // APRON_X x APRON_Y, row-major
shared vec2 s_blurred_x[TILE_X * APRON_Y]; // TILE_X x APRON_Y

// Every invocation of the workgroup must call this (it has barriers), including those
// past the image's edge, which then discard the result.
vec2 blur_tile() {
    uint threads = TILE_X * TILE_Y;
    uint t = gl_LocalInvocationIndex;
    ivec2 origin = ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy) - BLUR_RADIUS;
    for (uint i = t; i < APRON_X * APRON_Y; i += threads) {
        ivec2 local = ivec2(i % APRON_X, i / APRON_X);
        s_source[i] = tile_source(clamp(origin + local, ivec2(0), full_max()));
    }
    memoryBarrierShared();
    barrier();
    for (uint i = t; i < TILE_X * APRON_Y; i += threads) {
        uint centre = (i / TILE_X) * APRON_X + i % TILE_X + BLUR_RADIUS;
        BlurSum s = blur_start(s_source[centre]);
        for (int r = 1; r <= BLUR_RADIUS; ++r) blur_add(s, r, s_source[centre + r], s_source[centre - r]);
        s_blurred_x[i] = blur_result(s);
    }
    memoryBarrierShared();
    barrier();
    uint centre = (gl_LocalInvocationID.y + BLUR_RADIUS) * TILE_X + gl_LocalInvocationID.x;
    BlurSum s = blur_start(s_blurred_x[centre]);
    for (int r = 1; r <= BLUR_RADIUS; ++r) blur_add(s, r, s_blurred_x[centre + r * TILE_X], s_blurred_x[centre - r * TILE_X]);
    return blur_result(s);
}
