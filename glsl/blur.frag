#version 450
#include "common.glsl"
#include "pass/blur.glsl"
layout(location = 0) out vec2 out_value;
void main() { out_value = blur(ivec2(gl_FragCoord.xy)); }
