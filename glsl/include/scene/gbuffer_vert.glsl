// Depth pre-pass with G-buffer normals: world-space positions and normals (node transforms
// baked in at load time; a zero normal where the primitive has none).
layout(push_constant) uniform Push { mat4 view_proj; mat4 view; } pc;
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 v_view_pos;
layout(location = 1) out vec3 v_view_normal;
#ifdef CUTOUT
#include "scene/cutout_vertex.glsl"
#endif
void main() {
    gl_Position = pc.view_proj * vec4(position, 1.0);
    v_view_pos = (pc.view * vec4(position, 1.0)).xyz;
    // The view matrix is a rotation and a translation: its 3x3 is its own normal matrix.
    v_view_normal = mat3(pc.view) * normal;
#ifdef CUTOUT
    pass_cutout();
#endif
}
