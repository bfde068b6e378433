#version 450
#include "common.glsl"
#include "pass/deinterleave.glsl"
// One of the two 8-MRT draws: attachment j is layer pc.layer + j of the array.
layout(location = 0) out float out_z0;
layout(location = 1) out float out_z1;
layout(location = 2) out float out_z2;
layout(location = 3) out float out_z3;
layout(location = 4) out float out_z4;
layout(location = 5) out float out_z5;
layout(location = 6) out float out_z6;
layout(location = 7) out float out_z7;
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    out_z0 = deinterleaved_z(q, pc.layer + 0);
    out_z1 = deinterleaved_z(q, pc.layer + 1);
    out_z2 = deinterleaved_z(q, pc.layer + 2);
    out_z3 = deinterleaved_z(q, pc.layer + 3);
    out_z4 = deinterleaved_z(q, pc.layer + 4);
    out_z5 = deinterleaved_z(q, pc.layer + 5);
    out_z6 = deinterleaved_z(q, pc.layer + 6);
    out_z7 = deinterleaved_z(q, pc.layer + 7);
}
