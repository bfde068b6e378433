#version 450
#include "common.glsl"
// One of the two 8-MRT draws: attachment j is layer pc.layer + j of the quarter-resolution
// depth array, and layer i holds the full-res texels (4*qx + i%4, 4*qy + i/4). Texels past
// the image's right or bottom edge repeat the edge, as a clamped fetch would.
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
layout(location = 0) out float out_z0;
layout(location = 1) out float out_z1;
layout(location = 2) out float out_z2;
layout(location = 3) out float out_z3;
layout(location = 4) out float out_z4;
layout(location = 5) out float out_z5;
layout(location = 6) out float out_z6;
layout(location = 7) out float out_z7;

float fetch(int j) {
    int layer = pc.layer + j;
    ivec2 px = ivec2(gl_FragCoord.xy) * 4 + ivec2(layer & 3, layer >> 2);
    return texelFetch(view_z_tex, min(px, full_max()), 0).r;
}

void main() {
    out_z0 = fetch(0);
    out_z1 = fetch(1);
    out_z2 = fetch(2);
    out_z3 = fetch(3);
    out_z4 = fetch(4);
    out_z5 = fetch(5);
    out_z6 = fetch(6);
    out_z7 = fetch(7);
}
