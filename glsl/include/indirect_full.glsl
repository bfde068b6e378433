// A full-resolution pass that gathers one bounce beside its AO (the bitmask estimator
// alone; the full-resolution twin of ao_layer_indirect.frag): pass/ao_full.glsl, each
// tap's radiance read at its pixel, the (AO, z) into attachment 0 and the incident
// radiance into attachment 1.
#define INDIRECT
#include "pass/ao_full.glsl"
// The binding after the pass's own (the G-buffer variant has one more).
#ifdef GBUFFER_NORMALS
#define RADIANCE_BINDING 5
#else
#define RADIANCE_BINDING 4
#endif
layout(set = 0, binding = RADIANCE_BINDING) uniform sampler2D radiance_tex;
vec3 ao_sample_radiance() { return texelFetch(radiance_tex, g_sample_pixel, 0).rgb; }
layout(location = 0) out vec2 out_ao_z;
layout(location = 1) out vec4 out_indirect;
void main() {
    out_ao_z = ao_full(ivec2(gl_FragCoord.xy));
    out_indirect = vec4(quantize_f16(g_indirect), 1.0);
}
