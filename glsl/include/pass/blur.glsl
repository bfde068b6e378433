// One axis of the blur per pass (pc.mode 0: x, 1: y), its taps fetched from the texture.
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;

#include "blur.glsl"

vec2 blur(ivec2 px) {
    ivec2 axis = pc.mode == 0 ? ivec2(1, 0) : ivec2(0, 1);
    vec2 taps[BLUR_TAPS];
    for (int r = -BLUR_RADIUS; r <= BLUR_RADIUS; ++r) {
        taps[BLUR_RADIUS + r] = texelFetch(ao_z_tex, clamp(px + axis * r, ivec2(0), full_max()), 0).rg;
    }
    return blur_taps(taps);
}
