#version 450
#include "common.glsl"
#include "pass/ao_layer.glsl"
#include "pass/one_layer.glsl"
// The compute twin of ao_layer.frag: the same function, written to a storage image.
// Workgroup size: specialisation constants 0 and 1 (the Gpu's --workgroup, 16x16 by default).
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 2, r16f) uniform writeonly image2D out_image;
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_image)))) return;
    select_layer();
    imageStore(out_image, q, vec4(ao_layer(q)));
}
