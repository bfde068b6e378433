// The full-resolution modes: one pass, per-pixel jitter from the 4x4 jitter texture (the
// entry of pixel px is texel px mod 4: the point-sampled, wrapped lookup of the original
// sample), normals inline. Where the taps come from and in which order a pixel visits its
// directions is the mode's (glsl/include/strategy.glsl); `tap_z_tex` is the half-resolution
// depth or the mip chain where the mode reads one (the linear depth again otherwise), and
// `far_z_tex` the far side's view depth reduced the same way (read with FAR_SIDE, at
// the texel and level of the tap). With
// GBUFFER_NORMALS (pass/ao_full_gbuffer.glsl) the normals are the depth pre-pass's.
#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
#include "interleave.glsl"
#include "strategy.glsl"
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1) uniform sampler2D jitter_tex;
layout(set = 0, binding = 2) uniform sampler2D tap_z_tex;
layout(set = 0, binding = 3) uniform sampler2D far_z_tex;
#ifdef GBUFFER_NORMALS
layout(set = 0, binding = 4) uniform sampler2D normals_tex;
#endif

ivec2 g_center;
// The pixel ao_sample_pos placed last (whose radiance the gather reads), and its texel and
// level in the tap images (whose far side the bitmask reads).
ivec2 g_sample_pixel;
ivec3 g_sample_texel;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }

// The texel (and level) of the tap images that pixel reads, ray_px along its direction.
ivec3 tap_texel(ivec2 pixel, float ray_px) {
    if (TAPS == TAPS_HALF) return ivec3(min(pixel >> 1, level_max(1)), 0);
    if (TAPS == TAPS_MIPS) {
        int level = tap_level(ray_px);
        return ivec3(min(pixel >> level, level_max(level)), level);
    }
    return ivec3(pixel, 0);
}

float tap_z(ivec2 pixel, float ray_px) {
    g_sample_texel = tap_texel(pixel, ray_px);
    if (TAPS == TAPS_FULL) return texelFetch(view_z_tex, pixel, 0).r;
    return texelFetch(tap_z_tex, g_sample_texel.xy, g_sample_texel.z).r;
}

// As SAO: the tap's position is its own pixel's, at the depth its level holds there.
vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel) {
    pixel = clamp(g_center + ivec2(offset), ivec2(0), full_max());
    g_sample_pixel = pixel;
    return view_pos(pixel, tap_z(pixel, ray_px));
}

float ao_sample_far_z() { return texelFetch(far_z_tex, g_sample_texel.xy, g_sample_texel.z).r; }

#include "normals.glsl"
#include "ao.glsl"

vec2 ao_full(ivec2 px) {
    g_center = px;
    float z = view_z_at(g_center);
    vec3 p = view_pos(g_center, z);
#ifdef GBUFFER_NORMALS
    vec3 n = decode_normal(texelFetch(normals_tex, g_center, 0));
#else
    vec3 n = reconstruct_normal(g_center);
#endif
    bool randomize = (pc.flags & FLAG_RANDOMIZE) != 0;
    vec4 jitter = randomize ? texelFetch(jitter_tex, frame_jitter_texel(jitter_texel(g_center)), 0) : vec4(1.0, 0.0, 1.0, 1.0);
    if (SHUFFLED_DIRECTIONS && randomize) g_first_direction = first_direction(jitter_texel(g_center));
    float ao = estimate_ao(p, g_center, n, jitter, screen_radius(1.0, z));
    return quantize_f16(vec2(ao, z));
}
