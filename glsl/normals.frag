#version 450
#include "common.glsl"
#include "pass/normals.glsl"
layout(location = 0) out vec4 out_value;
void main() { out_value = encoded_normal(ivec2(gl_FragCoord.xy)); }
