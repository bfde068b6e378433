// AO of one texel of one layer of the deinterleaved path: it reads that layer of the depth
// array only, so neighbouring pixels fetch neighbouring texels. The includer binds the
// layer's depth and defines `float layer_z_at(ivec2 q)`, `float layer_tap_z_at(ivec2 t)`
// (texel t of the layer the taps come from: g_tap_layer) and `vec3 layer_normal(ivec2 q,
// ivec2 px)` (the normal of full-res pixel px, which texel q of the layer stands for), and
// says which layer and jitter through g_layer and g_jitter. With the layer shift
// (FLAG_LAYER_SHIFT) the taps of a frame come from one other layer, the layer of the
// pixels this frame's displacement reaches, each tap rounded to that layer's texels: still
// one layer per pass, and over the sequence's frames every pixel offset; without, from the
// pass's own layer. The VARIANT bits choose cheaper arithmetic for the samples
// (src/ssao/config.rs, `ShaderVariant`); with none set, every sample is placed at the
// full-resolution pixel its texel stands for, as the CPU reference places it.

#include "interleave.glsl"

layout(constant_id = VARIANT_CONSTANT_ID) const int VARIANT = 0;

float layer_z_at(ivec2 q);
float layer_tap_z_at(ivec2 t);
// The far side's view depth at texel t of the tap layer (the far-side layers, deinterleaved
// like the depth: the same texels).
float layer_tap_far_z_at(ivec2 t);
vec3 layer_normal(ivec2 q, ivec2 px);
int g_layer;
// The layer the taps come from, its offset in the block, and the texel of it that holds
// the centre's displaced pixel.
int g_tap_layer;
ivec2 g_tap_offset;
ivec2 g_tap_q;
vec4 g_jitter;
ivec2 g_q;
// The texel of the tap layer ao_sample_pos placed last (whose far side the bitmask and
// whose radiance the gather reads).
ivec2 g_sample_tap;
ivec2 g_layer_offset;
// The layer's last texel, computed once: GTAO's loop would convert it on every step.
ivec2 g_layer_last;
// VARIANT_LAYER_POSITION: view x, y of texel q (at depth 1) = q * scale + bias, at most
// those of the image's last pixel (where the reference clamps the pixel itself).
vec2 g_layer_scale;
vec2 g_layer_bias;
vec2 g_layer_max;

bool variant(int bit) { return (VARIANT & bit) != 0; }

ivec2 full_pixel(ivec2 q) { return min(q * INTERLEAVE + g_layer_offset, full_max()); }
ivec2 tap_pixel(ivec2 t) { return min(t * INTERLEAVE + g_tap_offset, full_max()); }

// This frame's displacement of the taps (src/ssao/interleave.rs `Interleave::shift`, which
// PassConstants::for_interleave writes into the flags): two bits of two's complement each.
ivec2 layer_shift() {
    ivec2 bits = ivec2(pc.flags >> FLAGS_TAP_SHIFT, pc.flags >> (FLAGS_TAP_SHIFT + 2)) & 3;
    return (bits ^ 2) - 2;
}

vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel) {
    ivec2 t = clamp(g_tap_q + ivec2(offset), ivec2(0), g_layer_last);
    float z = layer_tap_z_at(t);
    vec3 p;
    if (variant(VARIANT_LAYER_POSITION)) {
        vec2 xy = min(vec2(t) * g_layer_scale + g_layer_bias, g_layer_max);
        p = vec3(xy * (orthographic() ? 1.0 : z), z);
    } else {
        p = view_pos(tap_pixel(t), z);
    }
    g_sample_tap = t;
    // Texels stand for the centre's grid only where the taps come from its own layer.
    pixel = variant(VARIANT_TEXEL_CENTRE) && g_tap_layer == g_layer ? t : tap_pixel(t);
    return p;
}

#include "ao.glsl"

float ao_sample_far_z() { return layer_tap_far_z_at(g_sample_tap); }

float layer_ao(ivec2 q) {
    g_q = q;
    g_select_centre = variant(VARIANT_SELECT_CENTRE);
    g_layer_offset = layer_offset(g_layer);
    ivec2 shift = layer_shift();
    // A tap rounds to the displaced layer's texels, so that the displacement adds no bias.
    g_snap = 0.5 - vec2(shift) / float(INTERLEAVE);
    // Unsigned (the shift is at least -INTERLEAVE / 2), so that / and % are a shift and a mask.
    uvec2 displaced = uvec2(g_layer_offset + shift + INTERLEAVE);
    g_tap_offset = ivec2(displaced % uint(INTERLEAVE));
    g_tap_layer = g_tap_offset.y * INTERLEAVE + g_tap_offset.x;
    g_tap_q = g_q + ivec2(displaced / uint(INTERLEAVE)) - 1;
    g_layer_last = ivec2(pc.layer_size) - 1;
    // view_pos's per-axis scale and bias, for a layer's texel (INTERLEAVE pixels apart).
    vec2 scale = 2.0 * pc.inv_full_size * pc.tan_half;
    vec2 bias = (pc.inv_full_size - 1.0) * pc.tan_half;
    g_layer_scale = scale * float(INTERLEAVE);
    // (VARIANT_LAYER_POSITION places taps, which stand for the tap layer's pixels.)
    g_layer_bias = vec2(g_tap_offset) * scale + bias;
    g_layer_max = vec2(full_max()) * scale + bias;
    ivec2 px = full_pixel(g_q);
    float z = layer_z_at(g_q);
    vec3 n = layer_normal(g_q, px);
    // The radius in texels of the layer, whose texels are INTERLEAVE pixels apart.
    float radius_px = screen_radius(1.0 / float(INTERLEAVE), z);
    ivec2 centre = variant(VARIANT_TEXEL_CENTRE) && g_tap_layer == g_layer ? g_q : px;
    return quantize_f16(estimate_ao(view_pos(px, z), centre, n, g_jitter, radius_px));
}

// The jitter of texel q of the layer: the layer's one entry where a layer is one entry of
// the table (the paper's case), else the entry of the full-resolution pixel it stands for.
vec4 layer_jitter(sampler2D jitter_tex, ivec2 q) {
    if ((pc.flags & FLAG_RANDOMIZE) == 0) return vec4(1.0, 0.0, 1.0, 1.0);
    ivec2 entry = INTERLEAVE == JITTER_SIZE ? layer_offset(g_layer) : jitter_texel(layer_pixel(q, g_layer));
    return texelFetch(jitter_tex, frame_jitter_texel(entry), 0);
}
