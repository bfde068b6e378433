// The interleave geometry of src/ssao/interleave.rs, from the specialisation constants that
// Rust sets on every pipeline (Interleave::constants): factor n splits an image into n x n
// layers; layer l holds the full-resolution pixels (n*qx + l%n, n*qy + l/n). The jitter
// table is JITTER_SIZE x JITTER_SIZE entries tiled over the full-resolution image.
// The defaults (1) are never used: every pipeline gets the real values.
// Pixel coordinates are never negative, so the arithmetic is unsigned: with a power-of-two
// factor it compiles to masks and shifts.

layout(constant_id = INTERLEAVE_CONSTANT_ID) const int INTERLEAVE = 1;
layout(constant_id = JITTER_SIZE_CONSTANT_ID) const int JITTER_SIZE = 1;
const int LAYERS = INTERLEAVE * INTERLEAVE;

int layer_of(ivec2 px) {
    uvec2 o = uvec2(px) % uint(INTERLEAVE);
    return int(o.y) * INTERLEAVE + int(o.x);
}
ivec2 layer_texel(ivec2 px) { return ivec2(uvec2(px) / uint(INTERLEAVE)); }
ivec2 layer_offset(int layer) { return ivec2(uint(layer) % uint(INTERLEAVE), uint(layer) / uint(INTERLEAVE)); }
// The full-resolution pixel that texel q of layer `layer` stands for (unclamped).
ivec2 layer_pixel(ivec2 q, int layer) { return q * INTERLEAVE + layer_offset(layer); }
// The jitter table entry of full-resolution pixel px, as a texel of the 4x4 jitter texture.
ivec2 jitter_texel(ivec2 px) { return ivec2(uvec2(px) % uint(JITTER_SIZE)); }

// Entry `entry` of this frame's table: the jitter texture holds the temporal sequence's
// tables one under the other.
ivec2 frame_jitter_texel(ivec2 entry) { return entry + ivec2(0, JITTER_SIZE * pc.jitter_frame); }
