#version 450
#include "common.glsl"
#include "pass/reinterleave.glsl"
layout(location = 0) out vec2 out_value;
void main() { out_value = reinterleave(ivec2(gl_FragCoord.xy)); }
