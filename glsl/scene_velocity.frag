#version 450
#include "scene/velocity_frag.glsl"
