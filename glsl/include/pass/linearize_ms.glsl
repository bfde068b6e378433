#define PASS_OUTPUT float
#define PASS_FORMAT r32f
// One MSAA sample's linear view depth (pc.sample_index) from the multisampled depth: the
// AO pipeline then runs once per sample, as the original sample does.
layout(set = 0, binding = 0) uniform sampler2DMS depth_tex;
float linearize_ms(ivec2 px) { return linear_depth(texelFetch(depth_tex, px, pc.sample_index).r); }
