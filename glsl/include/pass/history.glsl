// The history: this frame's AO blended into the previous frames', reprojected. Each pixel's
// view position is carried into the previous frame's view space by the camera's motion and
// looked up there, or where the given motion vectors say it was: the four pixels around
// it, bilinearly (or, sharper, Catmull-Rom over the 4 x 4 around it where all of them
// agree). Of those that saw the same surface (the previous frame's view depth there within
// a relative tolerance, its normal, reconstructed from that depth as this frame's is,
// within an angle), the weighted accumulated AO, clamped to the range of this frame's
// neighbourhood (the plus of the pixel and its four nearest; or its 3 x 3's mean plus or
// minus a number of standard deviations) widened by a margin, is blended with this frame's
// as a running mean of at most `limits.x` frames, fewer the further the surface moved
// (`motion.x`). Elsewhere (a disocclusion, the image's border, a reset) the history starts
// again from this frame. The result is the history's texel (glsl/include/history_texel.glsl:
// AO and frames); the stage then copies this frame's linear depth into the history's own,
// for the next frame's tests. src/ssao/reference.rs mirrors it.
#define PASS_OUTPUT uint
#define PASS_FORMAT r16ui
#define PASS_IMAGE uimage2D
layout(set = 0, binding = 0) uniform sampler2D ao_z_tex;
layout(set = 0, binding = 1) uniform sampler2D view_z_tex;
layout(set = 0, binding = 2) uniform usampler2D history_tex;
// The previous frame's linear view depth.
layout(set = 0, binding = 3) uniform sampler2D history_z_tex;
// TemporalData: the interface's struct (src/ssao/interface_constants.rs).
layout(set = 0, binding = 4, std430) readonly buffer TemporalBlock { TemporalData data; } temporal;
// Given motion vectors (state.y): times velocity.xy, where the pixel's surface was in the
// previous frame minus where it is, in pixels. Unread otherwise.
layout(set = 0, binding = 5) uniform sampler2D velocity_tex;

#include "history_texel.glsl"

// The surface's normal at px (view position p) from the linear depth z: from one neighbour
// on each axis (the next, or at the image's last column or row the previous): half the
// fetches of the AO passes' reconstruction, which picks the shorter of both sides; the two
// differ only at depth edges, where the history is rejected either way.
vec3 surface_normal(sampler2D z, ivec2 px, vec3 p) {
    ivec2 size = ivec2(pc.full_size);
    ivec2 ax = px.x + 1 < size.x ? ivec2(1, 0) : ivec2(-1, 0);
    ivec2 ay = px.y + 1 < size.y ? ivec2(0, 1) : ivec2(0, -1);
    vec3 dx = (view_pos(px + ax, texelFetch(z, px + ax, 0).r) - p) * float(ax.x);
    vec3 dy = (view_pos(px + ay, texelFetch(z, px + ay, 0).r) - p) * float(ay.y);
    vec3 n = cross(dy, dx);
    float len2 = dot(n, n);
    return len2 > 0.0 ? n * inversesqrt(len2) : vec3(0.0, 0.0, -1.0);
}

// The history at tap, h = (AO, frames), and whether it saw the surface now at view depth z
// with normal n_then (both in the previous frame's view space): inside the image, a history
// held, the previous frame's depth there within the relative tolerance, its normal within
// the angle.
bool history_tap(ivec2 tap, float z, vec3 n_then, out vec2 h) {
    h = vec2(0.0);
    if (any(lessThan(tap, ivec2(0))) || any(greaterThan(tap, full_max()))) return false;
    uint texel = texelFetch(history_tex, tap, 0).r;
    h = vec2(held_ao(texel), held_frames(texel));
    if (h.y < 1.0) return false;
    float then_z = texelFetch(history_z_tex, tap, 0).r;
    if (!(abs(then_z - z) <= temporal.data.limits.z * z)) return false;
    return dot(n_then, surface_normal(history_z_tex, tap, view_pos(tap, then_z))) >= temporal.data.limits.w;
}

// The Catmull-Rom weights of the four texels at -1, 0, 1, 2 for a point t (0 to 1) past 0.
vec4 catmull_rom(float t) {
    float t2 = t * t;
    float t3 = t2 * t;
    return vec4(-0.5 * t + t2 - 0.5 * t3, 1.0 - 2.5 * t2 + 1.5 * t3, 0.5 * t + 2.0 * t2 - 1.5 * t3, 0.5 * (t3 - t2));
}

uint history(ivec2 px) {
    vec2 now = texelFetch(ao_z_tex, px, 0).rg;
    float z = texelFetch(view_z_tex, px, 0).r;
    vec3 p = view_pos(px, z);
    vec3 n = surface_normal(view_z_tex, px, p);
    // The neighbourhood: the pixel and its four nearest (a plus: the corners add little to
    // the range of AO this noisy, and cost as much again); or, with the variance clamp, the
    // mean and deviation of the 3 x 3 around it.
    float lo = now.x;
    float hi = now.x;
    float gamma = temporal.data.motion.y;
    if (gamma > 0.0) {
        float sum = 0.0;
        float sum2 = 0.0;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                float a = texelFetch(ao_z_tex, clamp(px + ivec2(dx, dy), ivec2(0), full_max()), 0).r;
                sum += a;
                sum2 += a * a;
            }
        }
        float mean = sum / 9.0;
        float deviation = sqrt(max(sum2 / 9.0 - mean * mean, 0.0));
        lo = mean - gamma * deviation;
        hi = mean + gamma * deviation;
    } else {
        const ivec2 NEAREST[4] = ivec2[](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
        for (int i = 0; i < 4; ++i) {
            float a = texelFetch(ao_z_tex, clamp(px + NEAREST[i], ivec2(0), full_max()), 0).r;
            lo = min(lo, a);
            hi = max(hi, a);
        }
    }
    // The previous frame's history at the reprojected position: the four pixels around it,
    // bilinearly weighted, each kept only where it saw the same surface; with the sharp
    // resampling, where all four and the eight beside them did, their Catmull-Rom mean.
    float weight = 0.0;
    float then_ao = 0.0;
    float then_frames = 0.0;
    float most = temporal.data.limits.x;
    vec3 q = (temporal.data.reproject * vec4(p, 1.0)).xyz;
    if (temporal.data.state.x == 0 && (orthographic() || q.z > 0.0)) {
        vec2 scale = 2.0 * pc.inv_full_size * pc.tan_half;
        vec2 bias = (pc.inv_full_size - 1.0) * pc.tan_half;
        vec2 at = ((orthographic() ? q.xy : q.xy / q.z) - bias) / scale;
        // Motion vectors carry what moved on its own too; the depth and normal tests stay
        // the camera's.
        if (temporal.data.state.y != 0) at = vec2(px) + texelFetch(velocity_tex, px, 0).xy * temporal.data.velocity.xy;
        vec2 base = floor(at);
        vec2 f = at - base;
        // Each frame of motion resamples the history, which smooths it: the further the
        // surface moved, the fewer frames it keeps.
        most = max(1.0, most / (1.0 + temporal.data.motion.x * length(at - vec2(px))));
        vec3 n_then = mat3(temporal.data.reproject) * n;
        bool all_same = true;
        vec4 centre = vec4(0.0);
        for (int i = 0; i < 4; ++i) {
            ivec2 o = ivec2(i & 1, i >> 1);
            vec2 h;
            bool same = history_tap(ivec2(base) + o, q.z, n_then, h);
            all_same = all_same && same;
            centre[i] = h.x;
            float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
            if (same && w > 0.0) {
                weight += w;
                then_ao += w * h.x;
                then_frames += w * h.y;
            }
        }
        if (temporal.data.motion.w > 0.0 && all_same) {
            vec4 wx = catmull_rom(f.x);
            vec4 wy = catmull_rom(f.y);
            float sum = 0.0;
            float total = 0.0;
            for (int i = 0; i < 4; ++i) {
                float w = wx[1 + (i & 1)] * wy[1 + (i >> 1)];
                sum += w * centre[i];
                total += w;
            }
            // The 4 x 4 less its corners, whose weights are below 0.6%.
            const ivec2 OUTER[8] = ivec2[](ivec2(-1, 0), ivec2(-1, 1), ivec2(2, 0), ivec2(2, 1), ivec2(0, -1), ivec2(1, -1), ivec2(0, 2), ivec2(1, 2));
            for (int i = 0; i < 8 && all_same; ++i) {
                vec2 h;
                all_same = history_tap(ivec2(base) + OUTER[i], q.z, n_then, h);
                float w = wx[OUTER[i].x + 1] * wy[OUTER[i].y + 1];
                sum += w * h.x;
                total += w;
            }
            if (all_same) {
                // The kernel's negative lobes overshoot at a crease: kept within the four
                // nearest.
                float lo4 = min(min(centre.x, centre.y), min(centre.z, centre.w));
                float hi4 = max(max(centre.x, centre.y), max(centre.z, centre.w));
                then_ao = clamp(sum / total, lo4, hi4) * weight;
            }
        }
    }
    // Too little of the history is this surface's: start again from this frame.
    bool valid = weight >= 0.25;
    float frames = valid ? min(then_frames / weight + 1.0, most) : 1.0;
    float ao = now.x;
    if (valid) {
        float kept = clamp(then_ao / weight, lo - temporal.data.limits.y, hi + temporal.data.limits.y);
        ao = kept + (now.x - kept) / frames;
    }
    return history_pack(ao, frames);
}
