#version 450
// The lit views' scene pass: the scene drawn again over the depth pre-pass's depth (an
// equal-or-nearer test with a few units of depth bias, no writes), each surface's world
// position, normal, texture coordinate and material handed to the fragment shader. The
// clip transform is the depth pre-pass's, computed the same way; the bias absorbs what a
// compiler may round differently in another shader (`invariant` across shaders is not
// what every driver's SPIR-V reader accepts).
layout(push_constant) uniform Push { mat4 clip; mat4 object; } pc;
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
// u, v and the material index (exact as a float up to 2^24).
layout(location = 2) in vec3 uv_material;
layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) flat out int v_material;
void main() {
    gl_Position = pc.clip * vec4(position, 1.0);
    v_world = (pc.object * vec4(position, 1.0)).xyz;
    // The moving object's transform is rigid: its 3x3 is its own normal matrix.
    v_normal = mat3(pc.object) * normal;
    v_uv = uv_material.xy;
    v_material = int(uv_material.z + 0.5);
}
