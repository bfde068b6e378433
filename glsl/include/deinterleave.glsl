// The deinterleave (glsl/include/interleave.glsl): texel q of layer `layer` is the view depth
// of the full-resolution pixel it stands for; texels past the image's right or bottom edge
// repeat the edge, as a clamped fetch would.
#include "interleave.glsl"
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
float deinterleaved_z(ivec2 q, int layer) {
    return texelFetch(view_z_tex, min(layer_pixel(q, layer), full_max()), 0).r;
}
