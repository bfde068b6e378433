// glTF's alphaMode MASK in a depth pass: a fragment whose alpha (the base colour factor's
// times the base colour texture's) is under the material's alphaCutoff is not there at
// all. Only masked draws run this (a discard anywhere in a shader costs every fragment of
// it the early depth test); a material that is not masked has a cutoff of 0.
layout(set = 0, binding = 0) uniform sampler2D base_tex;
// Per material: (alpha factor, alpha cutoff, unused, unused).
layout(std430, set = 0, binding = 1) readonly buffer Cutouts { vec4 factors[]; } cutouts;
layout(location = 6) in vec2 v_cut_uv;
layout(location = 7) flat in int v_cut_material;
void cut_out() {
    vec4 m = cutouts.factors[v_cut_material];
    if (m.x * texture(base_tex, v_cut_uv).a < m.y) discard;
}
