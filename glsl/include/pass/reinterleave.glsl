// Full-res pixel (x, y) takes layer (y&3)*4 + (x&3) at (x>>2, y>>2), paired with its depth
// for the cross-bilateral blur.
layout(set = 0, binding = 0) uniform sampler2DArray ao_array;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;
vec2 reinterleave(ivec2 px) {
    int layer = (px.y & 3) * 4 + (px.x & 3);
    float ao = texelFetch(ao_array, ivec3(px >> 2, layer), 0).r;
    return quantize_f16(vec2(ao, texelFetch(view_z_tex, px, 0).r));
}
