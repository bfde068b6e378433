// The history's (AO, view depth), where no blur follows it: the AO result as the blur would
// have read it.
#define PASS_OUTPUT vec2
#define PASS_FORMAT rg16f
layout(set = 0, binding = 0) uniform sampler2D history_tex;
vec2 history_ao(ivec2 px) { return texelFetch(history_tex, px, 0).rg; }
