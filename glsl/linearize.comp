#version 450
#include "common.glsl"
#include "pass/linearize.glsl"
// The compute twin of linearize.frag: the same function, written to a storage image.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1, r32f) uniform writeonly image2D out_image;
void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, imageSize(out_image)))) return;
    imageStore(out_image, px, vec4(linearize(px)));
}
