#version 450
#include "scene/gbuffer_frag.glsl"
