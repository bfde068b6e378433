#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
// One MSAA sample (pc.sample_index) of the multisampled G-buffer normals, for the AO
// pipeline's run over that sample.
layout(set = 0, binding = 0) uniform sampler2DMS normals_tex;
vec4 gbuffer_sample(ivec2 px) { return texelFetch(normals_tex, px, pc.sample_index); }
