#version 450
#include "common.glsl"
#include "pass/composite.glsl"
layout(location = 0) out vec4 out_value;
void main() { out_value = composite(ivec2(gl_FragCoord.xy)); }
