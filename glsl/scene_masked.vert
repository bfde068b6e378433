#version 450
// scene.vert for alpha-masked draws (scene_masked.frag cuts them out).
#define CUTOUT
#include "scene/depth_vert.glsl"
