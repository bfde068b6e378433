#define PASS_OUTPUT float
#define PASS_FORMAT r32f
// Reversed infinite projection: hardware depth d = near / z, so z = near / d; the cleared
// background (d = 0) becomes far_z.
layout(set = 0, binding = 0) uniform sampler2D depth_tex;
float linearize(ivec2 px) {
    float d = texelFetch(depth_tex, px, 0).r;
    return d > 0.0 ? min(pc.near_z / d, pc.far_z) : pc.far_z;
}
