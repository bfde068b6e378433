#version 450
#include "common.glsl"
#include "pass/composite.glsl"
// The compute twin of composite.frag: the same function, written to a storage image.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 3, rgba8) uniform writeonly image2D out_image;
void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, imageSize(out_image)))) return;
    imageStore(out_image, px, vec4(composite(px)));
}
