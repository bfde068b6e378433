// The history's (AO, view depth), where no blur follows it: the AO result as the blur would
// have read it. A young history (fewer frames than `motion.z`: just disoccluded, or
// restarted) is noisy, so its AO is averaged with its 3 x 3 neighbours of the same surface
// (view depth within the history's tolerance), each weighted by how young the pixel is:
// fully after one frame, not at all from motion.z frames on. The history itself keeps the
// unfiltered mean. src/ssao/reference.rs mirrors it.
#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
layout(set = 0, binding = 0) uniform usampler2D history_tex;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;
// TemporalData: the interface's struct (src/ssao/interface_constants.rs).
layout(set = 0, binding = 2, std140) uniform TemporalBlock { TemporalData data; } temporal;

#include "history_texel.glsl"

// The 2 x 2s of the history and of the depth as history_ao_z reads them (gather_block
// clamps to the image as it does).
uvec4 history_block(ivec2 t) { return gather_block(history_tex, t); }
vec4 z_block(ivec2 t) { return quantize_f16(gather_block(view_z_tex, t)); }

vec2 history_ao(ivec2 px) {
    // The 3 x 3 around px is read as four gathers of each, their 4 x 4 from px - 1 (less the
    // last row and column): what history_ao_z reads there, at a quarter of the fetches. The
    // first holds px itself, so an old history, which needs nothing else, costs two.
    uvec4 t[4];
    vec4 zs[4];
    t[0] = history_block(px - 1);
    zs[0] = z_block(px - 1);
    vec2 h = vec2(written_ao(t[0].w), zs[0].w);
    float frames = held_frames(t[0].w);
    float young = temporal.data.motion.z;
    if (frames >= young) return h;
    float strength = clamp((young - frames) / max(young - 1.0, 1.0), 0.0, 1.0);
    t[1] = history_block(px + ivec2(1, -1));
    t[2] = history_block(px + ivec2(-1, 1));
    t[3] = history_block(px + 1);
    zs[1] = z_block(px + ivec2(1, -1));
    zs[2] = z_block(px + ivec2(-1, 1));
    zs[3] = z_block(px + 1);
    float sum = h.x;
    float weight = 1.0;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            // (dx, dy) in the 4 x 4: block (x >> 1) + 2 (y >> 1), texel (x & 1) + 2 (y & 1).
            int x = dx + 1;
            int y = dy + 1;
            int block = (x >> 1) + 2 * (y >> 1);
            int at = (x & 1) + 2 * (y & 1);
            vec2 n = vec2(written_ao(t[block][at]), zs[block][at]);
            float w = abs(n.y - h.y) <= temporal.data.limits.z * h.y ? strength : 0.0;
            sum += w * n.x;
            weight += w;
        }
    }
    return vec2(quantize_f16(sum / weight), h.y);
}
