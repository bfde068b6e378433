// Normal from depth: on each axis, the shorter of the forward and backward differences,
// so that a depth edge next to the pixel does not bend its normal. A neighbour outside
// the image is not used. Needs `float view_z_at(ivec2 px)` declared by the includer.

float view_z_at(ivec2 px);

vec3 shorter_difference(vec3 p, ivec2 px, ivec2 axis, int extent, int coord) {
    bool has_fwd = coord + 1 < extent;
    bool has_back = coord > 0;
    vec3 fwd = has_fwd ? view_pos(px + axis, view_z_at(px + axis)) - p : vec3(0.0);
    vec3 back = has_back ? p - view_pos(px - axis, view_z_at(px - axis)) : vec3(0.0);
    if (!has_fwd) return back;
    if (!has_back) return fwd;
    return dot(fwd, fwd) < dot(back, back) ? fwd : back;
}

vec3 reconstruct_normal(ivec2 px) {
    vec3 p = view_pos(px, view_z_at(px));
    ivec2 size = ivec2(pc.full_size);
    vec3 dx = shorter_difference(p, px, ivec2(1, 0), size.x, px.x);
    vec3 dy = shorter_difference(p, px, ivec2(0, 1), size.y, px.y);
    vec3 n = cross(dy, dx);
    float len2 = dot(n, n);
    // A 1-pixel-wide image (or a degenerate patch) has no tangent: face the camera.
    return len2 > 0.0 ? n * inversesqrt(len2) : vec3(0.0, 0.0, -1.0);
}

// As the RGBA8 normal targets store it.
vec4 encoded_normal(ivec2 px) { return vec4(reconstruct_normal(px) * 0.5 + 0.5, 1.0); }
