#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
// One axis of the blur per pass (pc.mode), its taps the history's AO beside this frame's
// linear depth: the first axis of the blur that follows the history.
layout(set = 0, binding = 0) uniform usampler2D history_tex;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;

#define BLUR_PER_AXIS
#include "blur.glsl"
#include "history_texel.glsl"

vec2 blur_fetch(ivec2 px) { return history_ao_z(history_tex, view_z_tex, px); }

vec2 blur_history(ivec2 px) { return blur_axis(px); }
