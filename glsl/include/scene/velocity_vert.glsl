// Depth pre-pass with motion vectors: world-space positions (node transforms baked in at
// load time), drawn by this frame's clip transform, and carried by the previous frame's
// (the camera's then, and for an object that moves on its own, its transform then) to
// where the surface was.
layout(push_constant) uniform Push { mat4 clip; mat4 previous_clip; } pc;
layout(location = 0) in vec3 position;
layout(location = 0) out vec4 v_now;
layout(location = 1) out vec4 v_then;
#ifdef CUTOUT
#include "scene/cutout_vertex.glsl"
#endif
void main() {
    v_now = pc.clip * vec4(position, 1.0);
    v_then = pc.previous_clip * vec4(position, 1.0);
    gl_Position = v_now;
#ifdef CUTOUT
    pass_cutout();
#endif
}
