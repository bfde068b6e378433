// Shared by every full-screen and compute pass: the generated interface (the push-constant
// block `pc` and the constants the Rust passes share, from src/ssao/interface_constants.rs)
// and the view-space reconstruction.
//
// View space here is x right, y down, z forward (z = linear view depth > 0): the camera's
// right-handed view space turned 180 degrees about x, so pixel axes and view axes agree.

#include "interface.glsl"

bool orthographic() { return (pc.flags & FLAG_ORTHO) != 0; }

// The depth mip chain's last level, packed into the flags.
int max_mip_level() { return (pc.flags >> FLAGS_MIP_SHIFT) & 63; }

ivec2 full_max() { return ivec2(pc.full_size) - 1; }

// The 2 x 2 from texel t (t to t + 1 on each axis) of a full-resolution image in one
// gather, in the order (0,0), (1,0), (0,1), (1,1), clamped to the image as the sampler
// clamps: a gather at the corner they share returns them as (0,1), (1,1), (1,0), (0,0).
vec4 gather_block(sampler2D tex, ivec2 t) { return textureGather(tex, (vec2(t) + 1.0) * pc.inv_full_size).wzxy; }
uvec4 gather_block(usampler2D tex, ivec2 t) { return textureGather(tex, (vec2(t) + 1.0) * pc.inv_full_size).wzxy; }

// A normal as the RGBA8 normal targets store it (n * 0.5 + 0.5), not renormalized.
vec3 decode_normal(vec4 e) { return e.xyz * 2.0 - 1.0; }

// ((px + 0.5) / size * 2 - 1) * tan_half * z, folded to one multiply-add per axis: the AO
// passes call this for every sample, and on some GPUs they are arithmetic-bound. An
// orthographic view has no division by depth: x and y are the pixel's alone (scaled by 1,
// exactly: one select per sample instead of one per axis).
vec3 view_pos(ivec2 px, float z) {
    vec2 scale = 2.0 * pc.inv_full_size * pc.tan_half;
    vec2 bias = (pc.inv_full_size - 1.0) * pc.tan_half;
    vec2 xy = vec2(px) * scale + bias;
    return vec3(xy * (orthographic() ? 1.0 : z), z);
}

// The AO radius in pixels of a pass whose texels are 1/scale pixels apart, at view depth z:
// perspective shrinks it with depth, an orthographic view keeps it the same everywhere.
float screen_radius(float scale, float z) {
    float r = pc.radius * pc.radius_to_screen * scale;
    return orthographic() ? r : r / z;
}

// The direction from the eye to a view position (orthographic: the view axis).
vec3 view_dir(vec3 p) { return orthographic() ? vec3(0.0, 0.0, 1.0) : normalize(p); }

// Hardware depth to view depth (src/projection.rs has the projections). In the reversed
// convention, r = d; in the standard one, r = 1 - d gives the same r for the same view
// depth. Perspective, infinite far: r = near / z. Perspective, far plane F: r = near (F - z)
// / (z (F - near)). Orthographic: r = (F - z) / (F - near). The background (r = 0): far_z.
// A linear input is the view depth already.
float linear_depth(float d) {
    if ((pc.flags & FLAG_LINEAR_DEPTH) != 0) return min(d, pc.far_z);
    float r = (pc.flags & FLAG_STANDARD_Z) != 0 ? 1.0 - d : d;
    if (r <= 0.0) return pc.far_z;
    if (orthographic()) return pc.far_z - r * (pc.far_z - pc.near_z);
    if ((pc.flags & FLAG_FINITE_FAR) != 0) return pc.near_z * pc.far_z / (pc.near_z + r * (pc.far_z - pc.near_z));
    return min(pc.near_z / r, pc.far_z);
}

// Values bound for a 16-bit float target are truncated here, explicitly: GPUs may round
// f32 to f16 either to nearest or toward zero, and the CPU reference must match exactly.
float quantize_f16(float x) { return uintBitsToFloat(floatBitsToUint(x) & 0xFFFFE000u); }
vec2 quantize_f16(vec2 v) { return vec2(quantize_f16(v.x), quantize_f16(v.y)); }
vec3 quantize_f16(vec3 v) { return uintBitsToFloat(floatBitsToUint(v) & 0xFFFFE000u); }
vec4 quantize_f16(vec4 v) { return uintBitsToFloat(floatBitsToUint(v) & 0xFFFFE000u); }
