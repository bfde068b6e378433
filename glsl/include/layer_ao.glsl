// AO of one texel of one layer of the deinterleaved path: it reads that layer of the depth
// array only, so neighbouring pixels fetch neighbouring texels. The includer binds the
// layer's depth and defines `float layer_z_at(ivec2 q)` and `vec3 layer_normal(ivec2 q,
// ivec2 px)` (the normal of full-res pixel px, which texel q of the layer stands for), and
// says which layer and jitter through g_layer and g_jitter. The VARIANT bits choose cheaper
// arithmetic for the samples (src/ssao/config.rs, `ShaderVariant`); with none set, every
// sample is placed at the full-resolution pixel its texel stands for, as the CPU reference
// places it.

#include "interleave.glsl"

layout(constant_id = VARIANT_CONSTANT_ID) const int VARIANT = 0;

float layer_z_at(ivec2 q);
vec3 layer_normal(ivec2 q, ivec2 px);
int g_layer;
vec4 g_jitter;
ivec2 g_q;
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

vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel) {
    ivec2 q = clamp(g_q + ivec2(offset), ivec2(0), g_layer_last);
    float z = layer_z_at(q);
    vec3 p;
    if (variant(VARIANT_LAYER_POSITION)) {
        vec2 xy = min(vec2(q) * g_layer_scale + g_layer_bias, g_layer_max);
        p = vec3(xy * (orthographic() ? 1.0 : z), z);
    } else {
        p = view_pos(full_pixel(q), z);
    }
    pixel = variant(VARIANT_TEXEL_CENTRE) ? q : full_pixel(q);
    return p;
}

#include "ao.glsl"

float layer_ao(ivec2 q) {
    g_q = q;
    g_select_centre = variant(VARIANT_SELECT_CENTRE);
    g_layer_offset = layer_offset(g_layer);
    g_layer_last = ivec2(pc.layer_size) - 1;
    // view_pos's per-axis scale and bias, for a layer's texel (INTERLEAVE pixels apart).
    vec2 scale = 2.0 * pc.inv_full_size * pc.tan_half;
    vec2 bias = (pc.inv_full_size - 1.0) * pc.tan_half;
    g_layer_scale = scale * float(INTERLEAVE);
    g_layer_bias = vec2(g_layer_offset) * scale + bias;
    g_layer_max = vec2(full_max()) * scale + bias;
    ivec2 px = full_pixel(g_q);
    float z = layer_z_at(g_q);
    vec3 n = layer_normal(g_q, px);
    // The radius in texels of the layer, whose texels are INTERLEAVE pixels apart.
    float radius_px = screen_radius(1.0 / float(INTERLEAVE), z);
    ivec2 centre = variant(VARIANT_TEXEL_CENTRE) ? g_q : px;
    return quantize_f16(estimate_ao(view_pos(px, z), centre, n, g_jitter, radius_px));
}

// The jitter of texel q of the layer: the layer's one entry where a layer is one entry of
// the table (the paper's case), else the entry of the full-resolution pixel it stands for.
vec4 layer_jitter(sampler2D jitter_tex, ivec2 q) {
    if ((pc.flags & FLAG_RANDOMIZE) == 0) return vec4(1.0, 0.0, 1.0, 1.0);
    ivec2 entry = INTERLEAVE == JITTER_SIZE ? layer_offset(g_layer) : jitter_texel(layer_pixel(q, g_layer));
    return texelFetch(jitter_tex, frame_jitter_texel(entry), 0);
}
