layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }
#include "normals.glsl"
