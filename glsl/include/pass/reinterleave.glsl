// Full-res pixel px takes its texel of its layer (glsl/include/interleave.glsl), paired with
// its depth for the cross-bilateral blur.
#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
#include "interleave.glsl"
layout(set = 0, binding = 0) uniform sampler2DArray ao_array;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;
vec2 reinterleave(ivec2 px) {
    float ao = texelFetch(ao_array, ivec3(layer_texel(px), layer_of(px)), 0).r;
    return quantize_f16(vec2(ao, texelFetch(view_z_tex, px, 0).r));
}
