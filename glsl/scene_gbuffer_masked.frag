#version 450
// scene_gbuffer.frag for alpha-masked draws.
#define CUTOUT
#include "scene/gbuffer_frag.glsl"
