#version 450
#include "common.glsl"
#include "deinterleave.glsl"
// The paper's deinterleave shape in compute (the compute-per-layer backend): one dispatch
// per deinterleave draw, one thread per layer texel writing ATTACHMENTS layers from
// pc.layer on, as the raster path's draws do (built per attachment count like them).
layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;
layout(set = 0, binding = 1, r32f) uniform writeonly image2DArray out_layers;
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_layers).xy))) return;
    for (int j = 0; j < ATTACHMENTS; ++j) {
        imageStore(out_layers, ivec3(q, pc.layer + j), vec4(deinterleaved_z(q, pc.layer + j)));
    }
}
