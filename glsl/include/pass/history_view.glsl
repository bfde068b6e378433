#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
// The history view: the frames each pixel's history holds, from black (none) to white (the
// most a texel counts), in place of the composite.
layout(set = 0, binding = 0) uniform usampler2D history_tex;

#include "history_texel.glsl"

vec4 history_view(ivec2 px) {
    float g = held_frames(texelFetch(history_tex, px, 0).r) / float(HISTORY_MAX_FRAMES);
    return vec4(g, g, g, 1.0);
}
