#define PASS_OUTPUT float
#define PASS_FORMAT r32f
// Hardware depth to linear view depth (glsl/include/common.glsl's `linear_depth`).
layout(set = 0, binding = 0) uniform sampler2D depth_tex;
float linearize(ivec2 px) { return linear_depth(texelFetch(depth_tex, px, 0).r); }
