// The full-resolution modes with the G-buffer's normals (the depth pre-pass's) in place of
// normals reconstructed from depth: pass/ao_full.glsl, one binding more.
#define GBUFFER_NORMALS
#include "pass/ao_full.glsl"
vec2 ao_full_gbuffer(ivec2 px) { return ao_full(px); }
