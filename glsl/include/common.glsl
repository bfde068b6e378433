// Shared by every full-screen pass: the push-constant block (mirrors `PassConstants` in
// src/ssao/params.rs) and the view-space reconstruction.
//
// View space here is x right, y down, z forward (z = linear view depth > 0): the camera's
// right-handed view space turned 180 degrees about x, so pixel axes and view axes agree.

layout(push_constant) uniform Push {
    vec2 full_size;
    vec2 inv_full_size;
    vec2 tan_half;         // tan(fov/2) on x and y
    vec2 layer_size;       // a layer pass's layer size (src/ssao/interleave.rs)
    vec4 jitter;           // the per-pass jitter of a deinterleaved layer pass
    float radius;          // R, in view units
    float neg_inv_r2;      // -1 / R^2
    float radius_to_screen;// 0.5 * H / tan(fovy/2): view units at z = 1 to pixels
    float bias;
    float ao_scale;        // 1 / (1 - bias)
    float power;
    float sharpness;       // blur sharpness per view unit
    float near_z;
    float far_z;           // background depth
    int layer;             // layer index (AO pass) or first layer (deinterleave)
    int mode;              // blur axis, or composite output
    int flags;
    int max_mip_level;     // the depth mip chain's last level
} pc;

const int FLAG_RANDOMIZE = 1;

ivec2 full_max() { return ivec2(pc.full_size) - 1; }

// ((px + 0.5) / size * 2 - 1) * tan_half * z, folded to one multiply-add per axis: the AO
// passes call this for every sample, and on some GPUs they are arithmetic-bound.
vec3 view_pos(ivec2 px, float z) {
    vec2 scale = 2.0 * pc.inv_full_size * pc.tan_half;
    vec2 bias = (pc.inv_full_size - 1.0) * pc.tan_half;
    return vec3((vec2(px) * scale + bias) * z, z);
}

// Values bound for a 16-bit float target are truncated here, explicitly: GPUs may round
// f32 to f16 either to nearest or toward zero, and the CPU reference must match exactly.
float quantize_f16(float x) { return uintBitsToFloat(floatBitsToUint(x) & 0xFFFFE000u); }
vec2 quantize_f16(vec2 v) { return vec2(quantize_f16(v.x), quantize_f16(v.y)); }
