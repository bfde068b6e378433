// The history: this frame's AO blended into the previous frames', reprojected. Each pixel's
// view position is carried into the previous frame's view space by the camera's motion and
// looked up there, or where the given motion vectors say it was: the four pixels around
// it, bilinearly (or, sharper, Catmull-Rom over the 4 x 4 around it where all of them
// agree). Of those that saw the same surface (the previous frame's view depth there within
// a relative tolerance, its normal, reconstructed from that depth as this frame's is,
// within an angle where both have one: not on the image's last column or row), the
// weighted accumulated AO, clamped to the range of this frame's neighbourhood (the plus of
// the pixel and its four nearest; or its 3 x 3's mean plus or minus a number of standard
// deviations) widened by a margin, is blended with this frame's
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
layout(set = 0, binding = 4, std140) uniform TemporalBlock { TemporalData data; } temporal;
// Given motion vectors (state.y): times velocity.xy, where the pixel's surface was in the
// previous frame minus where it is, in pixels. Unread otherwise.
layout(set = 0, binding = 5) uniform sampler2D velocity_tex;

#include "history_texel.glsl"

// The optional parts, compiled in only where a frame asks for them (`motion.y` > 0 and
// `motion.w` = 1 pick the pipeline): a CPU rasteriser such as lavapipe runs both sides of
// every branch, so a part it skips at run time still costs it its fetches.
layout(constant_id = HISTORY_VARIANCE_CONSTANT_ID) const bool VARIANCE_CLAMP = false;
layout(constant_id = HISTORY_SHARP_CONSTANT_ID) const bool SHARP_RESAMPLING = false;

// The unit normal of the plane through p and its neighbours' differences from it along x
// and y (the degenerate plane's: toward the eye).
vec3 normal_of(vec3 dx, vec3 dy) {
    vec3 n = cross(dy, dx);
    float len2 = dot(n, n);
    return len2 > 0.0 ? n * inversesqrt(len2) : vec3(0.0, 0.0, -1.0);
}

// The surface's normal at px (view position p) from its next column's and row's depths
// (z_right, z_down): half the fetches of the AO passes' reconstruction, which picks the
// shorter of both sides; the two differ only at depth edges, where the history is rejected
// either way. On the image's last column and row there is no next one (has_normal): there
// the depth's test alone decides.
vec3 normal_from(ivec2 px, vec3 p, float z_right, float z_down) {
    return normal_of(view_pos(px + ivec2(1, 0), z_right) - p, view_pos(px + ivec2(0, 1), z_down) - p);
}

bool has_normal(ivec2 px) { return all(lessThan(px + 1, ivec2(pc.full_size))); }

bool inside(ivec2 px) { return all(greaterThanEqual(px, ivec2(0))) && all(lessThanEqual(px, full_max())); }

// Whether a tap's history h = (AO, frames) with the previous frame's depth then_z there saw
// the surface now at view depth z: a history held, and that depth within the relative
// tolerance (the normal's test follows where this holds).
bool same_depth(vec2 h, float then_z, float z) { return h.y >= 1.0 && abs(then_z - z) <= temporal.data.limits.z * z; }

// Whether the normal n_then (this pixel's, in the previous frame's view space) and a tap's
// normal lie within the angle.
bool same_normal(vec3 n_then, vec3 n) { return dot(n_then, n) >= temporal.data.limits.w; }

// The history at tap, h = (AO, frames), and whether it saw the surface now at view depth z
// with normal n_then (both in the previous frame's view space; test_normal: this pixel has
// one): inside the image, a history held, the previous frame's depth there within the
// relative tolerance, its normal, where both have one, within the angle.
bool history_tap(ivec2 tap, float z, vec3 n_then, bool test_normal, out vec2 h) {
    h = vec2(0.0);
    if (!inside(tap)) return false;
    uint texel = texelFetch(history_tex, tap, 0).r;
    h = vec2(held_ao(texel), held_frames(texel));
    float then_z = texelFetch(history_z_tex, tap, 0).r;
    if (!same_depth(h, then_z, z)) return false;
    if (!test_normal || !has_normal(tap)) return true;
    float z_right = texelFetch(history_z_tex, tap + ivec2(1, 0), 0).r;
    float z_down = texelFetch(history_z_tex, tap + ivec2(0, 1), 0).r;
    return same_normal(n_then, normal_from(tap, view_pos(tap, then_z), z_right, z_down));
}

// history_tap for the four bilinear taps at base + (i & 1, i >> 1) at once: four gathers,
// the history's 2 x 2 and the previous depth's 3 x 3 less its far corner (each tap's depth
// and its right and lower neighbours', clamped to the image), instead of up to sixteen
// fetches; each tap decides as history_tap would, without a branch: a CPU rasteriser such
// as lavapipe runs both sides of every branch.
void history_taps(ivec2 base, float z, vec3 n_then, bool test_normal, out bool same[4], out vec4 ao, out vec4 frames) {
    // In the taps' order (0,0), (1,0), (0,1), (1,1).
    uvec4 texels = gather_block(history_tex, base);
    vec4 z00 = gather_block(history_z_tex, base);
    vec4 z_right = gather_block(history_z_tex, base + ivec2(1, 0));
    vec4 z_down = gather_block(history_z_tex, base + ivec2(0, 1));
    // Each tap's right neighbour (x + 1) and lower one (y + 1), in the taps' order.
    vec4 right = vec4(z00.y, z_right.y, z00.w, z_right.w);
    vec4 down = vec4(z00.z, z00.w, z_down.z, z_down.w);
    for (int i = 0; i < 4; ++i) {
        ivec2 tap = base + ivec2(i & 1, i >> 1);
        vec2 h = vec2(held_ao(texels[i]), held_frames(texels[i]));
        ao[i] = h.x;
        frames[i] = h.y;
        bool normal_decides = test_normal && has_normal(tap);
        same[i] = inside(tap) && same_depth(h, z00[i], z)
            && (!normal_decides || same_normal(n_then, normal_from(tap, view_pos(tap, z00[i]), right[i], down[i])));
    }
}

// The Catmull-Rom weights of the four texels at -1, 0, 1, 2 for a point t (0 to 1) past 0.
vec4 catmull_rom(float t) {
    float t2 = t * t;
    float t3 = t2 * t;
    return vec4(-0.5 * t + t2 - 0.5 * t3, 1.0 - 2.5 * t2 + 1.5 * t3, 0.5 * t + 2.0 * t2 - 1.5 * t3, 0.5 * (t3 - t2));
}

uint history(ivec2 px) {
    vec2 inv = pc.inv_full_size;
    // This frame's AO of the pixel and its four nearest, as two gathers: the 2 x 2 blocks
    // that end and start at the pixel (x: left, y: the pixel, z: up; x: down, z: right),
    // clamped to the image as the sampler clamps.
    vec4 up_left = textureGather(ao_z_tex, vec2(px) * inv, 0);
    vec4 down_right = textureGather(ao_z_tex, (vec2(px) + 1.0) * inv, 0);
    float now = up_left.y;
    // Its depth and its right and lower neighbours' in one gather (w, z, x).
    vec4 zs = textureGather(view_z_tex, (vec2(px) + 1.0) * inv, 0);
    float z = zs.w;
    vec3 p = view_pos(px, z);
    bool test_normal = has_normal(px);
    vec3 n = normal_from(px, p, zs.z, zs.x);
    // The neighbourhood: the pixel and its four nearest (a plus: the corners add little to
    // the range of AO this noisy, and cost as much again); or, with the variance clamp, the
    // mean and deviation of the 3 x 3 around it.
    float lo = now;
    float hi = now;
    if (VARIANCE_CLAMP) {
        float gamma = temporal.data.motion.y;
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
        vec4 nearest = vec4(down_right.z, up_left.x, down_right.x, up_left.z);
        lo = min(lo, min(min(nearest.x, nearest.y), min(nearest.z, nearest.w)));
        hi = max(hi, max(max(nearest.x, nearest.y), max(nearest.z, nearest.w)));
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
        bool same[4];
        vec4 held_frames_at = vec4(0.0);
        history_taps(ivec2(base), q.z, n_then, test_normal, same, centre, held_frames_at);
        for (int i = 0; i < 4; ++i) {
            ivec2 o = ivec2(i & 1, i >> 1);
            all_same = all_same && same[i];
            float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
            if (same[i] && w > 0.0) {
                weight += w;
                then_ao += w * centre[i];
                then_frames += w * held_frames_at[i];
            }
        }
        if (SHARP_RESAMPLING && all_same) {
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
                all_same = history_tap(ivec2(base) + OUTER[i], q.z, n_then, test_normal, h);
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
    float ao = now;
    if (valid) {
        float kept = clamp(then_ao / weight, lo - temporal.data.limits.y, hi + temporal.data.limits.y);
        ao = kept + (now - kept) / frames;
    }
    return history_pack(ao, frames);
}
