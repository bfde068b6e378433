#version 450
#include "common.glsl"
// The full-resolution indirect gather, normals reconstructed from the depth.
#include "indirect_full.glsl"
