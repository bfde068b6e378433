#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
// The last pass: power, then AO only, AO times a simple headlight shading, or the visible
// difference of two AO results, for every MSAA sample (a layer of the arrays), averaged:
// the resolve. With one sample the average is that sample's value, exactly.
layout(set = 0, binding = 0) uniform sampler2DArray ao_a_tex;
layout(set = 0, binding = 1) uniform sampler2DArray ao_b_tex;
layout(set = 0, binding = 2) uniform sampler2DArray view_z_tex;

const int SHOW_AO = 0;
const int SHOW_COMPOSITE = 1;
const int SHOW_DIFF = 2;
const float DIFF_SCALE = 8.0;

int g_sample;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, ivec3(px, g_sample), 0).r; }
#include "normals.glsl"

// The AO of the current sample (with --msaa-ao sample0, sample 0's for every sample).
float final_ao(sampler2DArray tex, ivec2 px) {
    int s = (pc.flags & FLAG_AO_SAMPLE0) != 0 ? 0 : g_sample;
    return pow(texelFetch(tex, ivec3(px, s), 0).r, pc.power);
}

vec4 sample_color(ivec2 px) {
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
            vec3 v = view_dir(view_pos(px, z));
            float lambert = max(dot(n, -v), 0.0);
            color = vec3(0.85, 0.8, 0.72) * (0.35 + 0.65 * lambert) * ao;
        }
        return vec4(color, 1.0);
    }
    return vec4(ao, ao, ao, 1.0);
}

vec4 composite(ivec2 px) {
    vec4 sum = vec4(0.0);
    for (g_sample = 0; g_sample < pc.samples; ++g_sample) sum += sample_color(px);
    return sum / float(pc.samples);
}
