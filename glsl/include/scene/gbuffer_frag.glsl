// The G-buffer normal of the depth pre-pass, encoded as the RGBA8 normal targets store
// them, in the AO passes' view space (x right, y down, z away from the eye: the y and z of
// the right-handed view space negated). A back face shows the reverse of its normal, as
// glTF has double-sided surfaces lit. A primitive without normals gets its flat face
// normal from the screen-space derivatives of the position: cross(dFdy, dFdx) faces the
// eye whatever the winding and the projection.
layout(location = 0) in vec3 v_view_pos;
layout(location = 1) in vec3 v_view_normal;
layout(location = 0) out vec4 out_normal;
#ifdef CUTOUT
#include "scene/cutout.glsl"
// The vertex shader's push block: the layout is this shader's.
layout(push_constant) uniform Push { mat4 view_proj; mat4 view; } pc;
#endif
void main() {
#ifdef CUTOUT
    cut_out();
#endif
    vec3 n;
    if (dot(v_view_normal, v_view_normal) > 1e-12) {
        n = normalize(gl_FrontFacing ? v_view_normal : -v_view_normal);
    } else {
        n = normalize(cross(dFdy(v_view_pos), dFdx(v_view_pos)));
    }
    out_normal = vec4(vec3(n.x, -n.y, -n.z) * 0.5 + 0.5, 1.0);
}
