// Separable cross-bilateral blur, radius 3 (7 taps), sigma 1.5, one axis at a time. A tap
// is weighted down by its depth difference to the centre, in metres times the sharpness.
// The taps come from the includer (a texture, or a shared-memory tile), which feeds them
// in pairs to this one accumulator, so every blur does the same arithmetic in the same
// order (the CPU reference's).

const float BLUR_FALLOFF = 1.0 / (2.0 * 1.5 * 1.5);

float blur_weight(int r, float dz) {
    float d = dz * pc.sharpness;
    return exp2(-float(r * r) * BLUR_FALLOFF - d * d);
}

struct BlurSum {
    vec2 centre; // (AO, z)
    float sum;
    float weight_sum;
};

BlurSum blur_start(vec2 centre) { return BlurSum(centre, centre.r, 1.0); }

// The taps r texels after (a) and before (b) the centre, coordinates clamped to the image.
void blur_add(inout BlurSum s, int r, vec2 a, vec2 b) {
    float wa = blur_weight(r, a.g - s.centre.g);
    float wb = blur_weight(r, b.g - s.centre.g);
    s.sum += wa * a.r + wb * b.r;
    s.weight_sum += wa + wb;
}

// The blurred AO, truncated to f16 as its RG16F target holds it, and the centre's z.
vec2 blur_result(BlurSum s) { return vec2(quantize_f16(s.sum / s.weight_sum), s.centre.g); }

#ifdef BLUR_PER_AXIS
// The includer's taps: (AO, z) at px, its coordinates clamped to the image.
vec2 blur_fetch(ivec2 px);

// One axis of the blur (pc.mode BLUR_AXIS_X or BLUR_AXIS_Y) at px.
vec2 blur_axis(ivec2 px) {
    ivec2 axis = pc.mode == BLUR_AXIS_X ? ivec2(1, 0) : ivec2(0, 1);
    BlurSum s = blur_start(blur_fetch(px));
    for (int r = 1; r <= BLUR_RADIUS; ++r) blur_add(s, r, blur_fetch(px + axis * r), blur_fetch(px - axis * r));
    return blur_result(s);
}
#endif
