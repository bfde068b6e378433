#version 450
#include "scene/depth_vert.glsl"
