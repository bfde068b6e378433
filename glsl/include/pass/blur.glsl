#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
// One axis of the blur per pass (pc.mode BLUR_AXIS_X or BLUR_AXIS_Y), its taps fetched from the texture.
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;

#define BLUR_PER_AXIS
#include "blur.glsl"

vec2 blur_fetch(ivec2 px) { return texelFetch(ao_z_tex, clamp(px, ivec2(0), full_max()), 0).rg; }

vec2 blur(ivec2 px) { return blur_axis(px); }
