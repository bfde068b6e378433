#version 450
// scene_velocity.frag for alpha-masked draws.
#define CUTOUT
#include "scene/velocity_frag.glsl"
