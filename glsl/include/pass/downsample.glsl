// One level of a depth mip chain from the level above it, SAO's rotated-grid subsample:
// texel q takes the texel (2q.x + (q.y & 1), 2q.y + (q.x & 1)) of the finer level, clamped
// to it, so every level holds real depths (no averages across edges).
#define PASS_OUTPUT float
#define PASS_FORMAT r32f
layout(set = 0, binding = 0) uniform sampler2D finer_tex;
float downsample(ivec2 q) {
    ivec2 source = min(q * 2 + ivec2(q.y & 1, q.x & 1), textureSize(finer_tex, 0) - 1);
    return texelFetch(finer_tex, source, 0).r;
}
