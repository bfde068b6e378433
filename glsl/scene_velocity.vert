#version 450
#include "scene/velocity_vert.glsl"
