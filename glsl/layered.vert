#version 450
#extension GL_ARB_shader_viewport_layer_array : require
// One full-screen triangle per instance, instance i drawn into layer i of a layered
// attachment (Vulkan 1.2's shaderOutputLayer): every layer pass in one draw.
layout(location = 0) flat out int v_layer;
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    gl_Layer = gl_InstanceIndex;
    v_layer = gl_InstanceIndex;
}
