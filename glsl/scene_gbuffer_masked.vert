#version 450
// scene_gbuffer.vert for alpha-masked draws.
#define CUTOUT
#include "scene/gbuffer_vert.glsl"
