// The paper's baseline: one full-resolution pass, per-pixel jitter from a 4x4 texture
// (point sampling, wrap), normals inline.
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1) uniform sampler2D jitter_tex;

ivec2 g_center;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }

vec3 ao_sample_pos(vec2 offset, out vec2 pixel) {
    pixel = clamp(vec2(g_center) + offset, vec2(0.0), vec2(full_max()));
    // Nearest sampling at the texel's centre fetches exactly that texel.
    return view_pos(pixel, textureLod(view_z_tex, (pixel + 0.5) * pc.inv_full_size, 0.0).r);
}

#include "normals.glsl"
#include "ao.glsl"

vec2 ao_full(ivec2 px) {
    g_center = px;
    float z = view_z_at(g_center);
    vec3 p = view_pos(g_center, z);
    vec3 n = reconstruct_normal(g_center);
    vec4 jitter = (pc.flags & FLAG_RANDOMIZE) != 0
        ? textureLod(jitter_tex, (vec2(g_center) + 0.5) * 0.25, 0.0)
        : vec4(1.0, 0.0, 1.0, 1.0);
    float ao = estimate_ao(p, vec2(g_center), n, jitter, pc.radius * pc.radius_to_screen / z);
    return quantize_f16(vec2(ao, z));
}
