// Layer i of the quarter-resolution depth array holds the full-res texels
// (4*qx + i%4, 4*qy + i/4). Texels past the image's right or bottom edge repeat the edge,
// as a clamped fetch would.
layout(set = 0, binding = 0) uniform sampler2D view_z_tex;
float deinterleaved_z(ivec2 q, int layer) {
    ivec2 px = q * 4 + ivec2(layer & 3, layer >> 2);
    return texelFetch(view_z_tex, min(px, full_max()), 0).r;
}
