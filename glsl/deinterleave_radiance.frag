#version 450
#include "common.glsl"
#include "interleave.glsl"
// The one-bounce gather's radiance into its layers, as the depth (deinterleave.frag): one
// draw of up to 8 attachments, attachment j layer pc.layer + j of the array; texels past
// the image's right or bottom edge repeat the edge. build.rs compiles it once per
// attachment count (ATTACHMENTS).
layout(set = 0, binding = 0) uniform sampler2D radiance_tex;
layout(location = 0) out vec4 out_radiance[ATTACHMENTS];
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    for (int j = 0; j < ATTACHMENTS; ++j) {
        out_radiance[j] = vec4(texelFetch(radiance_tex, min(layer_pixel(q, pc.layer + j), full_max()), 0).rgb, 1.0);
    }
}
