// What an alpha-masked draw's fragment shader needs to cut its surface out: the texture
// coordinate and the material, from the vertex's third vec3 (u, v, material; the lit
// views' vertex layout). Locations 6 and 7 stay clear of every pass's own varyings.
layout(location = 2) in vec3 uv_material;
layout(location = 6) out vec2 v_cut_uv;
layout(location = 7) flat out int v_cut_material;
void pass_cutout() {
    v_cut_uv = uv_material.xy;
    v_cut_material = int(uv_material.z + 0.5);
}
