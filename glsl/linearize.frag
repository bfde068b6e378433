#version 450
#include "common.glsl"
#include "pass/linearize.glsl"
layout(location = 0) out float out_value;
void main() { out_value = linearize(ivec2(gl_FragCoord.xy)); }
