// The paper's shape: this pass reads one layer (a single-layer view of the depth array)
// with its jitter as a push constant.
layout(set = 0, binding = 0) uniform sampler2D layer_z_tex;
float layer_z_at(ivec2 q) { return texelFetch(layer_z_tex, q, 0).r; }
void select_layer() {
    g_layer = pc.layer;
    g_jitter = pc.jitter;
}
