// How a full-resolution mode fetches its taps and orders its directions (src/ssao/mode.rs,
// `Layout`), from specialisation constants set on its AO pipeline:
// - TAPS: full (the linear depth itself), half (a half-resolution depth, the paper's
//   "previous art" 1: mixed-resolution inputs) or mips (SAO's depth mip chain, each tap at
//   the level its distance calls for, McGuire et al. 2012);
// - SHUFFLED_DIRECTIONS: the random mode; each jitter entry starts its 8 directions at
//   `first_direction(entry)`, so neighbouring pixels' n-th directions point into different
//   sectors (the paper's Figure 3a) instead of the same one (3b). The set of directions,
//   and so the image, stays that of the sectored order. (Declared in ao.glsl, which reads it.)
layout(constant_id = TAPS_CONSTANT_ID) const int TAPS = TAPS_FULL;

// SAO's level choice: floor(log2(distance in pixels)) - 3, clamped to the chain.
const int LOG_MAX_OFFSET = 3;

// The first direction of jitter entry `entry`: (3x + 2y) mod 8 (src/ssao/jitter.rs).
int first_direction(ivec2 entry) { return (3 * entry.x + 2 * entry.y) & 7; }

// The largest texel of mip level `level` of a full-resolution image (sizes max(1, n >> k)).
ivec2 level_max(int level) { return max(ivec2(pc.full_size) >> level, ivec2(1)) - 1; }

int tap_level(float ray_px) { return clamp(findMSB(int(ray_px)) - LOG_MAX_OFFSET, 0, max_mip_level()); }
