#version 450
#include "common.glsl"
#include "pass/ao_layer.glsl"
#include "pass/one_layer.glsl"
layout(location = 0) out float out_value;
void main() {
    select_layer();
    out_value = ao_layer(ivec2(gl_FragCoord.xy));
}
