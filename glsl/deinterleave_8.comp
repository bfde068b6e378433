#version 450
#include "common.glsl"
#include "pass/deinterleave.glsl"
// The paper's deinterleave shape in compute (the compute-per-layer backend): two
// dispatches of one thread per quarter-resolution texel, each writing 8 layers from
// pc.layer on, as the raster path's two 8-attachment draws do.
// Workgroup size: specialisation constants 0 and 1 (the Gpu's --workgroup, 16x16 by default).
layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray out_layers;
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_layers).xy))) return;
    for (int j = 0; j < 8; ++j) {
        imageStore(out_layers, ivec3(q, pc.layer + j), vec4(deinterleaved_z(q, pc.layer + j)));
    }
}
