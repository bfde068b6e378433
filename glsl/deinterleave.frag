#version 450
#include "common.glsl"
#include "deinterleave.glsl"
// One deinterleave draw of the paper's shape: attachment j is layer pc.layer + j of the
// array (factor 4: two draws of 8 attachments). build.rs compiles it once per attachment
// count (ATTACHMENTS), since a fragment shader's outputs are fixed when it is compiled.
layout(location = 0) out float out_z[ATTACHMENTS];
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    for (int j = 0; j < ATTACHMENTS; ++j) out_z[j] = deinterleaved_z(q, pc.layer + j);
}
