#version 450
#include "common.glsl"
// The full-resolution indirect gather with the G-buffer's normals.
#define GBUFFER_NORMALS
#include "indirect_full.glsl"
