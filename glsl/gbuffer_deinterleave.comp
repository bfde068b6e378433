#version 450
#include "common.glsl"
#include "interleave.glsl"
// The fused compute schedule's deinterleave with G-buffer normals: as
// normals_deinterleave.comp, one thread per n x n block writing one texel of every layer,
// the normals read from the depth pre-pass's instead of reconstructed (so no shared tile).
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(set = 0, binding = 1) uniform sampler2D normals_tex;
layout(set = 0, binding = 2, r32f) uniform writeonly image2DArray out_layer_z;
layout(set = 0, binding = 3, rgba8) uniform writeonly image2DArray out_layer_normals;

layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(out_layer_z).xy))) return;
    for (int layer = 0; layer < LAYERS; ++layer) {
        ivec2 px = min(layer_pixel(q, layer), full_max());
        imageStore(out_layer_z, ivec3(q, layer), vec4(texelFetch(view_z_tex, px, 0).r));
        imageStore(out_layer_normals, ivec3(q, layer), texelFetch(normals_tex, px, 0));
    }
}
