// The AO estimator, shared by the full-resolution and the deinterleaved passes (and by
// src/ssao/reference.rs, which mirrors it line for line): 8 directions x 4 steps of disk
// sampling, HBAO-style, with bias, quadratic radius falloff and the 1/(1-bias) scale.
// Needs `vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel)` from the includer:
// the view-space position of the texel `offset` (whole texels of the pass's own resolution,
// `ray_px` along the direction) away from the centre, clamped to the image, and the
// full-resolution pixel it stands for. A full-resolution mode with shuffled directions sets
// g_first_direction (glsl/include/strategy.glsl).

vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel);
layout(constant_id = SHUFFLED_CONSTANT_ID) const bool SHUFFLED_DIRECTIONS = false;
int g_first_direction = 0;


// cos/sin of 2*pi*k/8, written out so that GPU and CPU use the same numbers.
const vec2 DIRECTIONS[NUM_DIRECTIONS] = vec2[](
    vec2(1.0, 0.0), vec2(0.70710678, 0.70710678), vec2(0.0, 1.0), vec2(-0.70710678, 0.70710678),
    vec2(-1.0, 0.0), vec2(-0.70710678, -0.70710678), vec2(0.0, -1.0), vec2(0.70710678, -0.70710678));

vec2 rotate_direction(vec2 dir, vec2 cos_sin) {
    return vec2(dir.x * cos_sin.x - dir.y * cos_sin.y, dir.x * cos_sin.y + dir.y * cos_sin.x);
}

float ao_contribution(vec3 p, vec3 n, vec3 s) {
    vec3 v = s - p;
    float v_dot_v = dot(v, v);
    float n_dot_v = dot(n, v) * inversesqrt(v_dot_v);
    return clamp(n_dot_v - pc.bias, 0.0, 1.0) * clamp(v_dot_v * pc.neg_inv_r2 + 1.0, 0.0, 1.0);
}

// `radius_px`: the radius in texels of the pass's resolution; `centre`: the full-res pixel.
float estimate_ao(vec3 p, ivec2 centre, vec3 n, vec4 jitter, float radius_px) {
    if (radius_px < 1.0) return 1.0;
    float step_px = radius_px / float(NUM_STEPS + 1);
    float sum = 0.0;
    for (int d = 0; d < NUM_DIRECTIONS; ++d) {
        int k = SHUFFLED_DIRECTIONS ? (d + g_first_direction) & (NUM_DIRECTIONS - 1) : d;
        vec2 dir = rotate_direction(DIRECTIONS[k], jitter.xy);
        float ray_px = jitter.z * step_px + 1.0;
        for (int s = 0; s < NUM_STEPS; ++s) {
            // floor(x + 0.5) rather than round(): GLSL leaves round()'s halves open.
            vec2 offset = floor(ray_px * dir + 0.5);
            ivec2 pixel;
            vec3 sample_pos = ao_sample_pos(offset, ray_px, pixel);
            // A sample clamped back onto the centre pixel occludes nothing. Tested on the
            // pixel, not on s == p: a compiler may round the two positions differently,
            // and the direction of that rounding noise would count as occlusion.
            if (pixel != centre) sum += ao_contribution(p, n, sample_pos);
            ray_px += step_px;
        }
    }
    sum *= pc.ao_scale / float(NUM_DIRECTIONS * NUM_STEPS);
    return clamp(1.0 - 2.0 * sum, 0.0, 1.0);
}
