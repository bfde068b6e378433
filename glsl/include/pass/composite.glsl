#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
// The last pass: power, then AO only, AO times a simple headlight shading, or the
// visible difference of two AO results.
layout(set = 0, binding = 0) uniform sampler2D ao_a_tex;
layout(set = 0, binding = 1) uniform sampler2D ao_b_tex;
layout(set = 0, binding = 2) uniform sampler2D view_z_tex;

const int SHOW_AO = 0;
const int SHOW_COMPOSITE = 1;
const int SHOW_DIFF = 2;
const float DIFF_SCALE = 8.0;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }
#include "normals.glsl"

float final_ao(sampler2D tex, ivec2 px) {
    return pow(texelFetch(tex, px, 0).r, pc.power);
}

vec4 composite(ivec2 px) {
    float ao = final_ao(ao_a_tex, px);
    if (pc.mode == SHOW_DIFF) {
        float d = min(abs(ao - final_ao(ao_b_tex, px)) * DIFF_SCALE, 1.0);
        return vec4(d, d, d, 1.0);
    }
    if (pc.mode == SHOW_COMPOSITE) {
        float z = view_z_at(px);
        vec3 color = vec3(0.55, 0.65, 0.8);
        if (z < pc.far_z) {
            vec3 n = reconstruct_normal(px);
            vec3 v = normalize(view_pos(px, z));
            float lambert = max(dot(n, -v), 0.0);
            color = vec3(0.85, 0.8, 0.72) * (0.35 + 0.65 * lambert) * ao;
        }
        return vec4(color, 1.0);
    }
    return vec4(ao, ao, ao, 1.0);
}
