// Cross-bilateral weights of the sample: radius 3 (7 taps), sigma 1.5; a tap is weighted
// down by its depth difference to the centre, in metres times the sharpness.
const int BLUR_RADIUS = 3;
const float BLUR_FALLOFF = 1.0 / (2.0 * 1.5 * 1.5);

float blur_weight(int r, float dz) {
    float d = dz * pc.sharpness;
    return exp2(-float(r * r) * BLUR_FALLOFF - d * d);
}
