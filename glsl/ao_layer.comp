#version 450
#include "common.glsl"
#include "pass/ao_layer.glsl"
#include "pass/one_layer.glsl"
// The compute twin of ao_layer.frag: the same function, written to a storage image.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 2, r16f) uniform writeonly image2D out_image;
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_image)))) return;
    select_layer();
    imageStore(out_image, q, vec4(ao_layer(q)));
}
