// The history's texel, an R16_UINT: the frames it holds in its low HISTORY_FRAME_BITS bits
// (0: none: cleared, or, where this frame's history pass should have written it, not
// written), the accumulated AO above them as a whole number of 1 / HISTORY_AO_LEVELS (11
// bits: the steps of an f16 between 0.5 and 1). The view depth the history's tests need is
// the previous frame's linear depth itself (the history's own copy), and the normal is
// reconstructed from it, so neither is stored. src/ssao/history.rs `HistoryTexel` mirrors it.

const uint HISTORY_FRAMES_MASK = (1u << HISTORY_FRAME_BITS) - 1u;

// AO (clamped to 0..1) and frames (rounded, at most HISTORY_MAX_FRAMES) as a texel.
uint history_pack(float ao, float frames) {
    uint a = uint(clamp(ao, 0.0, 1.0) * float(HISTORY_AO_LEVELS) + 0.5);
    uint f = min(uint(frames + 0.5), uint(HISTORY_MAX_FRAMES));
    return (a << HISTORY_FRAME_BITS) | f;
}

float held_frames(uint texel) { return float(texel & HISTORY_FRAMES_MASK); }

float held_ao(uint texel) { return float(texel >> HISTORY_FRAME_BITS) * (1.0 / float(HISTORY_AO_LEVELS)); }

// The AO of a texel that must have been written this frame: NaN where it was not, so that an
// unwritten texel cannot pass for AO downstream.
float written_ao(uint texel) { return held_frames(texel) >= 1.0 ? held_ao(texel) : uintBitsToFloat(0x7FC00000u); }

// What the blur reads from the history at px (clamped to the image): its AO and the pixel's
// linear depth truncated to f16, as the AO passes write it beside their AO.
vec2 history_ao_z(usampler2D history, sampler2D view_z, ivec2 px) {
    px = clamp(px, ivec2(0), full_max());
    return vec2(written_ao(texelFetch(history, px, 0).r), quantize_f16(texelFetch(view_z, px, 0).r));
}
