// The AO estimators, shared by the full-resolution and the deinterleaved passes (and by
// src/ssao/reference.rs, which mirrors them line for line), one per pipeline by the
// ESTIMATOR specialisation constant:
// - disk: the original sample's 8 directions x 4 steps of disk sampling, HBAO-style, with
//   bias, quadratic radius falloff and the 1/(1-bias) scale;
// - gtao: the horizon-based, cosine-weighted slice integral of Jimenez et al. 2016 (GTAO),
//   pc.gtao_slices slices of pc.gtao_steps steps on each side;
// - bitmask: GTAO's slices and steps, each slice a mask of BITMASK_SECTORS sectors
//   (Therrien et al. 2023): a sample occupies the sectors from its front face to a point
//   the thickness behind it, and the slice's visibility is its free sectors' share.
// Both take their rotation and step offset from the same jitter entry, so a deinterleaved
// layer pass samples every texel the same way, whichever estimator.
// Needs `vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel)` from the includer:
// the view-space position of the texel `offset` (whole texels of the pass's own resolution,
// `ray_px` along the direction) away from the centre, clamped to the image, and the
// full-resolution pixel it stands for; and `float ao_sample_far_z()`: the far side's view
// depth at the sample it placed last (read by the bitmask alone, in a pass built with
// FAR_SIDE). A full-resolution mode with shuffled directions sets
// g_first_direction (glsl/include/strategy.glsl).

vec3 ao_sample_pos(vec2 offset, float ray_px, out ivec2 pixel);
float ao_sample_far_z();
layout(constant_id = SHUFFLED_CONSTANT_ID) const bool SHUFFLED_DIRECTIONS = false;
layout(constant_id = ESTIMATOR_CONSTANT_ID) const int ESTIMATOR = ESTIMATOR_DISK;
layout(constant_id = FAR_SIDE_CONSTANT_ID) const bool FAR_SIDE = false;
int g_first_direction = 0;
// Where a sample's offset rounds to a whole texel: floor(v + g_snap). A layer pass whose
// taps come from a displaced layer (the layer shift) rounds to that layer's texels, whose
// pixels lie the displacement away: 0.5 - displacement / INTERLEAVE.
vec2 g_snap = vec2(0.5);
// Whether a sample's test for the centre selects its term (computed anyway) rather than
// branching around it: a layer pass's VARIANT_SELECT_CENTRE, false elsewhere.
bool g_select_centre = false;

// cos/sin of 2*pi*k/8, written out so that GPU and CPU use the same numbers.
const vec2 DIRECTIONS[NUM_DIRECTIONS] = vec2[](
    vec2(1.0, 0.0), vec2(0.70710678, 0.70710678), vec2(0.0, 1.0), vec2(-0.70710678, 0.70710678),
    vec2(-1.0, 0.0), vec2(-0.70710678, -0.70710678), vec2(0.0, -1.0), vec2(0.70710678, -0.70710678));

vec2 rotate_direction(vec2 dir, vec2 cos_sin) {
    return vec2(dir.x * cos_sin.x - dir.y * cos_sin.y, dir.x * cos_sin.y + dir.y * cos_sin.x);
}

float ao_contribution(vec3 p, vec3 n, vec3 s) {
    vec3 v = s - p;
    float v_dot_v = dot(v, v);
    float n_dot_v = dot(n, v) * inversesqrt(v_dot_v);
    return clamp(n_dot_v - pc.estimator.y, 0.0, 1.0) * clamp(v_dot_v * pc.estimator.x + 1.0, 0.0, 1.0);
}

// `radius_px`: the radius in texels of the pass's resolution; `centre`: the full-res pixel.
float estimate_disk(vec3 p, ivec2 centre, vec3 n, vec4 jitter, float radius_px) {
    float step_px = radius_px / float(NUM_STEPS + 1);
    float sum = 0.0;
    for (int d = 0; d < NUM_DIRECTIONS; ++d) {
        int k = SHUFFLED_DIRECTIONS ? (d + g_first_direction) & (NUM_DIRECTIONS - 1) : d;
        vec2 dir = rotate_direction(DIRECTIONS[k], jitter.xy);
        float ray_px = jitter.z * step_px + 1.0;
        for (int s = 0; s < NUM_STEPS; ++s) {
            // floor(x + 0.5) rather than round(): GLSL leaves round()'s halves open.
            vec2 offset = floor(ray_px * dir + g_snap);
            ivec2 pixel;
            vec3 sample_pos = ao_sample_pos(offset, ray_px, pixel);
            // A sample clamped back onto the centre pixel occludes nothing. Tested on the
            // pixel, not on s == p: a compiler may round the two positions differently,
            // and the direction of that rounding noise would count as occlusion.
            if (g_select_centre) {
                float contribution = ao_contribution(p, n, sample_pos);
                sum += pixel != centre ? contribution : 0.0;
            } else if (pixel != centre) {
                sum += ao_contribution(p, n, sample_pos);
            }
            ray_px += step_px;
        }
    }
    sum *= pc.estimator.z / float(NUM_DIRECTIONS * NUM_STEPS);
    return clamp(1.0 - 2.0 * sum, 0.0, 1.0);
}

const float HALF_PI = 1.57079633;
const float PI = 3.14159265;

// acos to about 7e-5 rad (Abramowitz and Stegun 4.4.45), in the same operations as the CPU
// reference's, so that the two agree to the last few ulps whatever a GPU's acos is.
float gtao_acos(float x) {
    float a = abs(x);
    float r = sqrt(1.0 - a) * (1.5707288 + a * (-0.2121144 + a * (0.0742610 + a * -0.0187293)));
    return x < 0.0 ? PI - r : r;
}

// The GTAO visibility of one side of a slice, from the view vector to horizon angle h,
// cosine-weighted by the projected normal at angle gamma (the paper's inner integral).
float gtao_arc(float h, float gamma, float cos_gamma, float sin_gamma) {
    return (cos_gamma + 2.0 * h * sin_gamma - cos(2.0 * h - gamma)) * 0.25;
}

// The horizon angle cosine a sample sets, faded toward `low` (the tangent plane's) as its
// distance runs out of the radius.
float gtao_horizon(vec3 p, vec3 view, vec3 sample_pos, float low) {
    vec3 delta = sample_pos - p;
    float dist = length(delta);
    // Thin occluders: a sample far behind the centre fades sooner.
    float compensated = length(vec3(delta.xy, delta.z * pc.estimator.z));
    float weight = clamp(compensated * pc.estimator.x + pc.estimator.y, 0.0, 1.0);
    return mix(low, dot(delta, view) / dist, weight);
}

// The horizon so far, raised by a sample that is not the centre (`counts`).
float gtao_max_horizon(float horizon, bool counts, vec3 p, vec3 view, vec3 sample_pos, float low) {
    if (g_select_centre) {
        float h = gtao_horizon(p, view, sample_pos, low);
        return counts ? max(horizon, h) : horizon;
    }
    if (counts) horizon = max(horizon, gtao_horizon(p, view, sample_pos, low));
    return horizon;
}

// The bitmask's slices, as estimate_gtao (below) spells them out inline: its instruction
// count is held to a baseline (tests/shader_stats.rs), and these helpers cost it 14 more.
//
// A slice: the plane through the view vector and the screen direction `dir`, and the
// normal projected into it: its length, and its angle gamma from the view vector (signed
// toward `dir`).
struct Slice {
    float projected_length;
    float cos_gamma;
    float gamma;
    float sin_gamma;
};

Slice gtao_slice(vec3 n, vec3 view, vec2 dir) {
    vec3 along = vec3(dir, 0.0) - dot(dir, view.xy) * view;
    vec3 axis = normalize(cross(along, view));
    vec3 projected = n - axis * dot(n, axis);
    Slice sl;
    sl.projected_length = length(projected);
    sl.cos_gamma = clamp(dot(projected, view) / sl.projected_length, 0.0, 1.0);
    sl.gamma = (dot(along, projected) < 0.0 ? -1.0 : 1.0) * gtao_acos(sl.cos_gamma);
    sl.sin_gamma = sin(sl.gamma);
    return sl;
}

// The slice direction k of `slices` for the jitter's rotation (see estimate_gtao); `table`:
// slices == GTAO_SLICES, which the caller tests once, outside its loop (the drivers'
// compilers leave a loop's invariants inside it).
vec2 gtao_direction(int k, int slices, bool table, vec2 rotation) {
    float at = PI * float(k) / float(slices);
    return rotate_direction(table ? DIRECTIONS[k] : vec2(cos(at), sin(at)), rotation);
}

// The rotation of the slices for `slices` (GTAO_SLICES: the jitter's own).
vec2 gtao_rotation(int slices, vec4 jitter) {
    if (slices == GTAO_SLICES) return jitter.xy;
    float turn = atan(jitter.y, jitter.x) * float(GTAO_SLICES) / float(slices);
    return vec2(cos(turn), sin(turn));
}

// The distance along step s (of 1 / inv_steps; slice k of `slices`): quadratically spaced
// from one texel to the radius, offset by the jitter's step offset, which moves on by the
// golden ratio from step to step and slice to slice, so the steps of one pixel do not line
// up.
float gtao_step_px(int s, float inv_steps, int k, int slices, float jitter_z, float radius_px) {
    float noise = fract(jitter_z + float(k + s * slices) * 0.618034);
    float t = (float(s) + noise) * inv_steps;
    return t * t * radius_px + 1.0;
}

// Per slice k of pc.gtao_slices (visited from g_first_direction on in the random mode):
// with GTAO_SLICES (4) slices, direction k of the first half of the disk's directions,
// rotated by the jitter, so the jitter table's rotations (within one direction's sector)
// spread the slices of neighbouring pixels over the half circle; with another count S, the
// directions pi k / S, rotated by the jitter's angle scaled to their spacing pi / S. Both sides' horizons are
// searched in pc.gtao_steps steps, quadratically spaced from one texel to the radius, the
// first offset by the jitter's step offset; the horizons start at the normal's hemisphere
// (so the integral never leaves it) and the visibility is cosine-weighted by the normal
// projected into the slice plane.
float estimate_gtao(vec3 p, ivec2 centre, vec3 n, vec4 jitter, float radius_px) {
    vec3 view = orthographic() ? vec3(0.0, 0.0, -1.0) : normalize(-p);
    float visibility = 0.0;
    int slices = int(pc.gtao_slices);
    bool table = slices == GTAO_SLICES;
    int steps = int(pc.gtao_steps);
    // Hoisted by hand: the drivers' compilers leave a loop's invariants inside it.
    float inv_steps = 1.0 / float(steps);
    vec2 rotation = jitter.xy;
    if (!table) {
        float turn = atan(jitter.y, jitter.x) * float(GTAO_SLICES) / float(slices);
        rotation = vec2(cos(turn), sin(turn));
    }
    for (int slice = 0; slice < slices; ++slice) {
        // The random mode's order: each jitter entry starts at its own slice.
        int k = SHUFFLED_DIRECTIONS ? (slice + g_first_direction) % slices : slice;
        float at = PI * float(k) / float(slices);
        vec2 dir = rotate_direction(table ? DIRECTIONS[k] : vec2(cos(at), sin(at)), rotation);
        // The slice plane holds the view vector and the direction.
        vec3 along = vec3(dir, 0.0) - dot(dir, view.xy) * view;
        vec3 axis = normalize(cross(along, view));
        vec3 projected = n - axis * dot(n, axis);
        float projected_length = length(projected);
        float cos_gamma = clamp(dot(projected, view) / projected_length, 0.0, 1.0);
        float gamma = (dot(along, projected) < 0.0 ? -1.0 : 1.0) * gtao_acos(cos_gamma);
        float sin_gamma = sin(gamma);
        // The tangent plane's horizons on either side: cos(gamma -/+ pi/2).
        float low_pos = -sin_gamma;
        float low_neg = sin_gamma;
        float horizon_pos = low_pos;
        float horizon_neg = low_neg;
        for (int s = 0; s < steps; ++s) {
            // The step offset moves on by the golden ratio from step to step and slice to
            // slice, so the steps of one pixel do not line up.
            float noise = fract(jitter.z + float(k + s * slices) * 0.618034);
            float t = (float(s) + noise) * inv_steps;
            float ray_px = t * t * radius_px + 1.0;
            ivec2 pixel;
            vec3 pos = ao_sample_pos(floor(ray_px * dir + g_snap), ray_px, pixel);
            horizon_pos = gtao_max_horizon(horizon_pos, pixel != centre, p, view, pos, low_pos);
            pos = ao_sample_pos(floor(-ray_px * dir + g_snap), ray_px, pixel);
            horizon_neg = gtao_max_horizon(horizon_neg, pixel != centre, p, view, pos, low_neg);
        }
        float h_pos = gtao_acos(horizon_pos);
        float h_neg = -gtao_acos(horizon_neg);
        float arcs = gtao_arc(h_pos, gamma, cos_gamma, sin_gamma) + gtao_arc(h_neg, gamma, cos_gamma, sin_gamma);
        visibility += projected_length * arcs;
    }
    return clamp(visibility / float(slices), 0.0, 1.0);
}

// The bitmask's frame of a slice: its normal's angle gamma from the view vector, gamma's
// cosine and sine, and the cosine-weighted measure GTAO integrates (|sin h| cos(h - gamma)
// dh) from gamma - pi/2 to the view vector (`low`) and over the whole half circle
// (`total`), in closed form. The sine is sqrt(1 - cos^2): the sectors' edges are sharp, so
// the bitmask's positions use no sin or cos a GPU may approximate (its CPU mirror agrees to
// the last few ulps, not to an approximation's error).
struct BitmaskSlice {
    float gamma;
    float cos_gamma;
    float sin_gamma;
    float low;
    float total;
};

BitmaskSlice bitmask_slice(Slice sl) {
    BitmaskSlice b;
    b.gamma = sl.gamma;
    b.cos_gamma = sl.cos_gamma;
    b.sin_gamma = (sl.gamma < 0.0 ? -1.0 : 1.0) * sqrt(max(1.0 - sl.cos_gamma * sl.cos_gamma, 0.0));
    b.low = (2.0 * b.cos_gamma + (2.0 * b.gamma - PI) * b.sin_gamma) * 0.25;
    b.total = b.cos_gamma + b.gamma * b.sin_gamma;
    return b;
}

// The position, 0 at gamma - pi/2 to 1 at gamma + pi/2 in that measure, of the direction
// whose angle from the view vector has cosine c, on the side `side` (1: toward the slice's
// direction, -1: away): gtao_arc's integral from the view vector with cos(2h - gamma)
// expanded in c and sin h.
float bitmask_position(float c, float side, BitmaskSlice b) {
    float h = side * gtao_acos(c);
    if (h >= b.gamma + HALF_PI) return 1.0;
    if (h <= b.gamma - HALF_PI) return 0.0;
    float sin_h = side * sqrt(max(1.0 - c * c, 0.0));
    float cos_2h_gamma = (2.0 * c * c - 1.0) * b.cos_gamma + 2.0 * sin_h * c * b.sin_gamma;
    float from_view = (b.cos_gamma + 2.0 * h * b.sin_gamma - cos_2h_gamma) * 0.25;
    return clamp((b.low + side * from_view) / b.total, 0.0, 1.0);
}

// A sliver of a sector under this share does not occupy it: a sample in the tangent plane
// (every sample of a flat floor) reaches the half circle's edge give or take rounding, and
// would set the edge sector or not by the last bit of its arithmetic.
const float BITMASK_SLIVER = 0.05;

// The sectors from position a to b (0 to 1, a <= b): every sector the interval covers more
// than a sliver of.
uint bitmask_sectors(float a, float b) {
    uint first = uint(clamp(floor(a * float(BITMASK_SECTORS) + BITMASK_SLIVER), 0.0, float(BITMASK_SECTORS)));
    uint end = uint(clamp(ceil(b * float(BITMASK_SECTORS) - BITMASK_SLIVER), 0.0, float(BITMASK_SECTORS)));
    if (end <= first) return 0u;
    uint below_end = end >= 32u ? 0xFFFFFFFFu : (1u << end) - 1u;
    return below_end & ~((1u << first) - 1u);
}

// Where the occluder a sample sees ends, relative to the centre p (`front`: the sample's
// own). Where the frame measured the far side (FAR_SIDE) and it lies behind the front
// by no more than the radius (further behind, it is taken for another surface's back, as
// where a thin panel stands before a wall), on the sample's view ray at that depth times
// the far-side scale (pc.estimator.w: a few samples stand for the whole surface between
// them, and a sample's span stretched behind it covers what its neighbours would); else the
// thickness (pc.estimator.z) behind the front along the ray. A far side at the front itself
// (an open surface seen from behind, a single plane) measures nothing.
vec3 bitmask_back(vec3 p, vec3 sample_pos, vec3 front) {
    if (FAR_SIDE) {
        float depth = ao_sample_far_z() - sample_pos.z;
        if (depth > 0.0 && depth <= pc.radius) {
            float back_z = sample_pos.z + depth * pc.estimator.w;
            vec3 back_pos = orthographic() ? vec3(sample_pos.xy, back_z) : sample_pos * (back_z / sample_pos.z);
            return back_pos - p;
        }
    }
    vec3 away = orthographic() ? vec3(0.0, 0.0, 1.0) : normalize(sample_pos);
    return front + away * pc.estimator.z;
}

// The sectors one sample occupies on the side `side` (1: toward the slice's direction, -1:
// away): from its front face to where its occluder ends behind it (bitmask_back), if it
// lies inside the radius.
uint bitmask_sample(vec3 p, vec3 view, vec3 sample_pos, float side, BitmaskSlice sl) {
    vec3 front = sample_pos - p;
    float dist = length(front);
    if (dist * pc.estimator.x + pc.estimator.y <= 0.0) return 0u;
    vec3 back = bitmask_back(p, sample_pos, front);
    float a = bitmask_position(clamp(dot(front, view) / dist, -1.0, 1.0), side, sl);
    float b = bitmask_position(clamp(dot(back, view) / length(back), -1.0, 1.0), side, sl);
    return bitmask_sectors(min(a, b), max(a, b));
}

#ifdef INDIRECT
// The one-bounce light the bitmask gathers beside its AO (a pass that defines INDIRECT;
// Therrien et al. 2023's indirect term): each sample's radiance over the sectors it is the
// first to occupy, weighted as the AO weights its free sectors, so that g_indirect is the
// incident radiance averaged with the cosine over the hemisphere (the irradiance over pi),
// what reaches the centre from the surfaces it sees. The includer defines
// `vec3 ao_sample_radiance()`: the radiance at the sample ao_sample_pos placed last.
vec3 ao_sample_radiance();
vec3 g_indirect = vec3(0.0);
vec3 g_slice_light;
uint bitmask_occupy(uint occupied, uint sectors) {
    uint fresh = sectors & ~occupied;
    if (fresh != 0u) g_slice_light += ao_sample_radiance() * float(bitCount(fresh));
    return occupied | sectors;
}
#else
uint bitmask_occupy(uint occupied, uint sectors) { return occupied | sectors; }
#endif

// GTAO's slices, directions and steps (estimate_gtao); each slice's visibility is the free
// share of its sector mask, times the whole half circle's cosine-weighted measure. Samples
// come nearest first on each side, so a sample's new sectors are those no nearer one hid.
float estimate_bitmask(vec3 p, ivec2 centre, vec3 n, vec4 jitter, float radius_px) {
    vec3 view = orthographic() ? vec3(0.0, 0.0, -1.0) : normalize(-p);
    float visibility = 0.0;
    int slices = int(pc.gtao_slices);
    int steps = int(pc.gtao_steps);
    // Hoisted by hand: the drivers' compilers leave a loop's invariants inside it.
    float inv_steps = 1.0 / float(steps);
    vec2 rotation = gtao_rotation(slices, jitter);
    bool table = slices == GTAO_SLICES;
    for (int slice = 0; slice < slices; ++slice) {
        int k = SHUFFLED_DIRECTIONS ? (slice + g_first_direction) % slices : slice;
        vec2 dir = gtao_direction(k, slices, table, rotation);
        Slice sl = gtao_slice(n, view, dir);
        BitmaskSlice b = bitmask_slice(sl);
        uint occupied = 0u;
#ifdef INDIRECT
        g_slice_light = vec3(0.0);
#endif
        for (int s = 0; s < steps; ++s) {
            float ray_px = gtao_step_px(s, inv_steps, k, slices, jitter.z, radius_px);
            // A sample clamped back onto the centre pixel occupies nothing.
            ivec2 pixel;
            vec3 pos = ao_sample_pos(floor(ray_px * dir + g_snap), ray_px, pixel);
            if (pixel != centre) occupied = bitmask_occupy(occupied, bitmask_sample(p, view, pos, 1.0, b));
            pos = ao_sample_pos(floor(-ray_px * dir + g_snap), ray_px, pixel);
            if (pixel != centre) occupied = bitmask_occupy(occupied, bitmask_sample(p, view, pos, -1.0, b));
        }
        float measure = sl.projected_length * b.total;
        visibility += measure * (1.0 - float(bitCount(occupied)) / float(BITMASK_SECTORS));
#ifdef INDIRECT
        g_indirect += g_slice_light * (measure / float(BITMASK_SECTORS));
#endif
    }
#ifdef INDIRECT
    g_indirect /= float(slices);
#endif
    return clamp(visibility / float(slices), 0.0, 1.0);
}

// The frame's estimator (a pipeline's specialisation constant): AO, 1 unoccluded.
float estimate_ao(vec3 p, ivec2 centre, vec3 n, vec4 jitter, float radius_px) {
    if (radius_px < 1.0) return 1.0;
    if (ESTIMATOR == ESTIMATOR_BITMASK) return estimate_bitmask(p, centre, n, jitter, radius_px);
    return ESTIMATOR == ESTIMATOR_GTAO ? estimate_gtao(p, centre, n, jitter, radius_px)
                                       : estimate_disk(p, centre, n, jitter, radius_px);
}
