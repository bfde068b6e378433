#version 450
#include "common.glsl"
#include "pass/blur.glsl"
// The compute twin of blur.frag: the same function, written to a storage image.
// Workgroup size: specialisation constants 0 and 1 (the Gpu's --workgroup, 16x16 by default).
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 1, rg16f) uniform writeonly image2D out_image;
void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, imageSize(out_image)))) return;
    imageStore(out_image, px, vec4(blur(px), 0.0, 0.0));
}
