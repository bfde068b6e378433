#version 450
#include "common.glsl"
#include "pass/ao_layer.glsl"
layout(location = 0) out float out_value;
void main() { out_value = ao_layer(ivec2(gl_FragCoord.xy)); }
