#version 450
#include "scene/gbuffer_vert.glsl"
