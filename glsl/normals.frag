#version 450
#include "common.glsl"
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(location = 0) out vec4 out_normal;
float view_z_at(ivec2 px) { return texelFetch(view_z_tex, px, 0).r; }
#include "normals.glsl"
void main() {
    out_normal = vec4(reconstruct_normal(ivec2(gl_FragCoord.xy)) * 0.5 + 0.5, 1.0);
}
