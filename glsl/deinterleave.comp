#version 450
#include "common.glsl"
#include "pass/deinterleave.glsl"
// The compute deinterleave: one thread per 4x4 block of the full-res depth, writing the
// block's 16 texels to the 16 layers at once.
// Workgroup size: specialisation constants 0 and 1 (the Gpu's --workgroup, 16x16 by default).
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray out_layers;
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_layers).xy))) return;
    for (int layer = 0; layer < 16; ++layer) {
        imageStore(out_layers, ivec3(q, layer), vec4(deinterleaved_z(q, layer)));
    }
}
