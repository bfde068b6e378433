// The compute twin of a pass function: the same PASS_FN, one thread per pixel, written to a
// storage image of format PASS_FORMAT (defined by the pass's file, with PASS_IMAGE where it
// is not a float image2D). build.rs puts the output at the binding after the pass's own
// (OUT_BINDING, from the fragment form's reflection).
#ifndef PASS_IMAGE
#define PASS_IMAGE image2D
#endif
layout(local_size_x_id = WORKGROUP_X_CONSTANT_ID, local_size_y_id = WORKGROUP_Y_CONSTANT_ID) in;
layout(set = 0, binding = OUT_BINDING, PASS_FORMAT) uniform writeonly PASS_IMAGE out_image;
uvec4 texel(uint v) { return uvec4(v, 0u, 0u, 0u); }
vec4 texel(float v) { return vec4(v); }
vec4 texel(vec2 v) { return vec4(v, 0.0, 0.0); }
vec4 texel(vec4 v) { return v; }
void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, imageSize(out_image)))) return;
    imageStore(out_image, px, texel(PASS_FN(px)));
}
