// The paper's baseline: one full-resolution pass, per-pixel jitter from the 4x4 jitter
// texture (the entry of pixel px is texel px mod 4: the point-sampled, wrapped lookup of
// the original sample), normals inline.
#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
#include "interleave.glsl"
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1) uniform sampler2D jitter_tex;

ivec2 g_center;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }

vec3 ao_sample_pos(vec2 offset, out ivec2 pixel) {
    pixel = clamp(g_center + ivec2(offset), ivec2(0), full_max());
    return view_pos(pixel, texelFetch(view_z_tex, pixel, 0).r);
}

#include "normals.glsl"
#include "ao.glsl"

vec2 ao_full(ivec2 px) {
    g_center = px;
    float z = view_z_at(g_center);
    vec3 p = view_pos(g_center, z);
    vec3 n = reconstruct_normal(g_center);
    vec4 jitter = (pc.flags & FLAG_RANDOMIZE) != 0 ? texelFetch(jitter_tex, jitter_texel(g_center), 0) : vec4(1.0, 0.0, 1.0, 1.0);
    float ao = estimate_ao(p, g_center, n, jitter, pc.radius * pc.radius_to_screen / z);
    return quantize_f16(vec2(ao, z));
}
