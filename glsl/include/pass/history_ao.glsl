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
layout(set = 0, binding = 2, std430) readonly buffer TemporalBlock { TemporalData data; } temporal;

#include "history_texel.glsl"

vec2 history_ao(ivec2 px) {
    uint texel = texelFetch(history_tex, px, 0).r;
    vec2 h = vec2(written_ao(texel), quantize_f16(texelFetch(view_z_tex, px, 0).r));
    float frames = held_frames(texel);
    float young = temporal.data.motion.z;
    if (frames >= young) return h;
    float strength = clamp((young - frames) / max(young - 1.0, 1.0), 0.0, 1.0);
    float sum = h.x;
    float weight = 1.0;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            vec2 n = history_ao_z(history_tex, view_z_tex, px + ivec2(dx, dy));
            float w = abs(n.y - h.y) <= temporal.data.limits.z * h.y ? strength : 0.0;
            sum += w * n.x;
            weight += w;
        }
    }
    return vec2(quantize_f16(sum / weight), h.y);
}
