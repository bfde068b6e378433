// Separable cross-bilateral blur, radius 3 (7 taps), sigma 1.5; pc.mode picks the axis
// (0: x, 1: y). A tap is weighted down by its depth difference to the centre, in metres
// times the sharpness.
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;

const int BLUR_RADIUS = 3;
const float BLUR_FALLOFF = 1.0 / (2.0 * 1.5 * 1.5);

float blur_weight(int r, float dz) {
    float d = dz * pc.sharpness;
    return exp2(-float(r * r) * BLUR_FALLOFF - d * d);
}

vec2 blur(ivec2 px) {
    ivec2 axis = pc.mode == 0 ? ivec2(1, 0) : ivec2(0, 1);
    vec2 centre = texelFetch(ao_z_tex, px, 0).rg;
    float sum = centre.r;
    float weight_sum = 1.0;
    for (int r = 1; r <= BLUR_RADIUS; ++r) {
        vec2 a = texelFetch(ao_z_tex, clamp(px + axis * r, ivec2(0), full_max()), 0).rg;
        vec2 b = texelFetch(ao_z_tex, clamp(px - axis * r, ivec2(0), full_max()), 0).rg;
        float wa = blur_weight(r, a.g - centre.g);
        float wb = blur_weight(r, b.g - centre.g);
        sum += wa * a.r + wb * b.r;
        weight_sum += wa + wb;
    }
    return vec2(quantize_f16(sum / weight_sum), centre.g);
}
