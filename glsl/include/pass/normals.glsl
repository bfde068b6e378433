// Normals reconstructed from linear depth, encoded as the RGBA8 normal targets store them.
#define PASS_OUTPUT vec4
#define PASS_FORMAT rgba8
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }
#include "normals.glsl"
vec4 normals(ivec2 px) { return encoded_normal(px); }
