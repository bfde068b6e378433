#version 450
#include "common.glsl"
#include "pass/ao_full.glsl"
layout(location = 0) out vec2 out_value;
void main() { out_value = ao_full(ivec2(gl_FragCoord.xy)); }
