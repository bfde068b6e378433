#version 450
// scene_velocity.vert for alpha-masked draws.
#define CUTOUT
#include "scene/velocity_vert.glsl"
