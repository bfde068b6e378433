// Depth pre-pass: world-space positions (node transforms are baked in at load time).
layout(push_constant) uniform Push { mat4 view_proj; } pc;
layout(location = 0) in vec3 position;
#ifdef CUTOUT
#include "scene/cutout_vertex.glsl"
#endif
void main() {
    gl_Position = pc.view_proj * vec4(position, 1.0);
#ifdef CUTOUT
    pass_cutout();
#endif
}
