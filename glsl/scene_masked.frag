#version 450
// A depth-only pass's alpha-masked draws: no colour, only the cut-out. The push block is
// the vertex shader's, declared here since the layout is this shader's.
#include "scene/cutout.glsl"
layout(push_constant) uniform Push { mat4 view_proj; } pc;
void main() { cut_out(); }
