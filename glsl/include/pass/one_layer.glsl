// The paper's shape: this pass reads one layer (a single-layer view of the depth array)
// with its jitter as a push constant, and the full-resolution normal image.
layout(set = 0, binding = 0) uniform sampler2D layer_z_tex;
layout(set = 0, binding = 1) uniform sampler2D normal_tex;
float layer_z_at(ivec2 q) { return texelFetch(layer_z_tex, q, 0).r; }
vec3 layer_normal(ivec2 q, ivec2 px) { return texelFetch(normal_tex, px, 0).xyz * 2.0 - 1.0; }
void select_layer() {
    g_layer = pc.layer;
    g_jitter = pc.jitter;
}
