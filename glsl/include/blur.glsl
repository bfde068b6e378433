// Separable cross-bilateral blur, radius 3 (7 taps), sigma 1.5, one axis at a time. A tap
// is weighted down by its depth difference to the centre, in metres times the sharpness.
// The taps come from the includer (a texture, or a shared-memory tile), so every blur
// runs this one function.

const int BLUR_RADIUS = 3;
const int BLUR_TAPS = 2 * BLUR_RADIUS + 1;
const float BLUR_FALLOFF = 1.0 / (2.0 * 1.5 * 1.5);

float blur_weight(int r, float dz) {
    float d = dz * pc.sharpness;
    return exp2(-float(r * r) * BLUR_FALLOFF - d * d);
}

// taps[BLUR_RADIUS + r]: the (AO, z) pair r texels along the axis from the centre (r < 0:
// before it), coordinates clamped to the image. Returns the blurred AO, truncated to f16
// as its RG16F target holds it, and the centre's z.
vec2 blur_taps(vec2 taps[BLUR_TAPS]) {
    vec2 centre = taps[BLUR_RADIUS];
    float sum = centre.r;
    float weight_sum = 1.0;
    for (int r = 1; r <= BLUR_RADIUS; ++r) {
        vec2 a = taps[BLUR_RADIUS + r];
        vec2 b = taps[BLUR_RADIUS - r];
        float wa = blur_weight(r, a.g - centre.g);
        float wb = blur_weight(r, b.g - centre.g);
        sum += wa * a.r + wb * b.r;
        weight_sum += wa + wb;
    }
    return vec2(quantize_f16(sum / weight_sum), centre.g);
}
