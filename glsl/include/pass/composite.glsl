#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
// The last pass: power, then AO only, AO times a simple headlight shading, or the visible
// difference of two AO results, for every MSAA sample (a layer of the arrays), averaged:
// the resolve. With one sample the average is that sample's value, exactly. Or the
// inputs the AO passes read: the linear depth, the normals (the viewer's depth and
// normals views; `render` writes those from the images themselves).
layout(set = 0, binding = 0) uniform sampler2DArray ao_a_tex;
layout(set = 0, binding = 1) uniform sampler2DArray ao_b_tex;
layout(set = 0, binding = 2) uniform sampler2DArray view_z_tex;
// The normals (SHOW_NORMALS).
layout(set = 0, binding = 3) uniform sampler2D shown_tex;

// Depth view: grey falling off as exp(-z / (DEPTH_RADII * radius)), so that what the AO
// radius can reach reads at any scene scale.
const float DEPTH_RADII = 16.0;
const vec4 BACKGROUND = vec4(20.0, 20.0, 60.0, 255.0) / 255.0;
const float DIFF_SCALE = 8.0;

int g_sample;

float view_z_at(ivec2 px) { return texelFetch(view_z_tex, ivec3(px, g_sample), 0).r; }
#include "normals.glsl"

// The split view's magnifier: two LENS_HALF x LENS_HALF halves side by side, each the
// LENS_HALF / LENS_ZOOM pixels around the lens centre at LENS_ZOOM x, the frame's mode left,
// the compared one right, so that both modes' texels under the cursor show at once.
// A pipeline of its own, chosen only where the frame has a split view (then split_x >= 0
// and the view is AO or composite): the plain composite carries none of it.
layout(constant_id = SPLIT_VIEW_CONSTANT_ID) const bool SPLIT_VIEW = false;
const int LENS_ZOOM = 8;
const int LENS_HALF = 160;
const vec4 DIVIDER = vec4(1.0, 0.85, 0.2, 1.0);

// The AO of the current sample (with --msaa-ao sample0, sample 0's for every sample).
float final_ao(sampler2DArray tex, ivec2 px) {
    int s = (pc.flags & FLAG_AO_SAMPLE0) != 0 ? 0 : g_sample;
    return pow(texelFetch(tex, ivec3(px, s), 0).r, pc.power);
}

// AO of the frame's mode, or of the compared one where the split view shows it.
float shown_ao(ivec2 px, bool compared) { return compared ? final_ao(ao_b_tex, px) : final_ao(ao_a_tex, px); }

vec4 sample_color(ivec2 px, bool compared) {
    if (pc.mode == SHOW_DEPTH) {
        float z = view_z_at(px);
        if (z >= pc.far_z) return BACKGROUND;
        float g = exp(-z / (DEPTH_RADII * pc.radius));
        return vec4(g, g, g, 1.0);
    }
    if (pc.mode == SHOW_NORMALS) return vec4(texelFetch(shown_tex, px, 0).rgb, 1.0);
    // A frame that keeps no history holds none (the history view draws one that does).
    if (pc.mode == SHOW_HISTORY) return vec4(0.0, 0.0, 0.0, 1.0);
    float ao = shown_ao(px, compared);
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

vec4 resolve(ivec2 px, bool compared) {
    vec4 sum = vec4(0.0);
    int samples = (pc.flags >> FLAGS_SAMPLES_SHIFT) & 15;
    for (g_sample = 0; g_sample < samples; ++g_sample) sum += sample_color(px, compared);
    return sum / float(samples);
}

vec4 composite(ivec2 px) {
    if (!SPLIT_VIEW) return resolve(px, false);
    if (pc.lens.x >= 0) {
        // The lens sits above and right of the cursor, kept inside the image.
        ivec2 size = ivec2(2 * LENS_HALF, LENS_HALF);
        ivec2 origin = clamp(pc.lens + ivec2(16, -16 - LENS_HALF), ivec2(0), ivec2(pc.full_size) - size);
        ivec2 q = px - origin;
        if (all(greaterThanEqual(q, ivec2(-2))) && all(lessThan(q, size + 2))) {
            if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size)) || abs(q.x - LENS_HALF) < 1) return DIVIDER;
            bool right = q.x >= LENS_HALF;
            ivec2 offset = ivec2(right ? q.x - LENS_HALF : q.x, q.y) / LENS_ZOOM - LENS_HALF / (2 * LENS_ZOOM);
            ivec2 src = clamp(pc.lens + offset, ivec2(0), ivec2(pc.full_size) - 1);
            return resolve(src, right);
        }
    }
    if (px.x == pc.split_x) return DIVIDER;
    return resolve(px, px.x > pc.split_x);
}
