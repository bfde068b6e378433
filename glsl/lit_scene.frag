#version 450
// The lit views' scene pass: each visible surface's direct light (the sun through its
// shadow map, and what it emits) into the radiance target, and its albedo into the albedo
// target, which the composite multiplies by the sky and the AO. Surfaces are diffuse and
// two-sided (a back face is lit by its reversed normal), as glTF's double-sided ones are;
// a primitive without normals gets its face normal from the position's derivatives.
#define LIGHT_BINDING 3
#include "lit.glsl"

layout(push_constant) uniform Push { mat4 clip; mat4 object; } pc;
layout(set = 0, binding = 0) uniform sampler2D base_tex;
layout(set = 0, binding = 1) uniform sampler2D emissive_tex;
layout(set = 0, binding = 2) uniform sampler2D shadow_tex;
// Per material: base colour factor (rgba), emissive factor (rgb) and alphaCutoff (w: 0
// where the material is not masked).
layout(std430, set = 0, binding = 4) readonly buffer Materials { vec4 factors[]; } materials;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 3) flat in int v_material;
layout(location = 0) out vec4 out_radiance;
layout(location = 1) out vec4 out_albedo;

// The share of the sun that reaches `world` (normal `n`): 3x3 texels of the shadow map
// compared one by one (percentage-closer filtering). The position is first moved 1.5
// texels along the normal, so a surface does not shadow itself (acne) at grazing light.
float sun_visibility(vec3 world, vec3 n) {
    vec3 p = world + n * (1.5 * light.sun_direction.w);
    vec4 clip = light.sun_clip * vec4(p, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    ivec2 size = textureSize(shadow_tex, 0);
    vec2 texel = (ndc.xy * 0.5 + 0.5) * vec2(size);
    if (any(lessThan(texel, vec2(0.0))) || any(greaterThanEqual(texel, vec2(size))) || ndc.z > 1.0) return 1.0;
    ivec2 centre = ivec2(texel);
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            ivec2 t = clamp(centre + ivec2(x, y), ivec2(0), size - 1);
            lit += ndc.z <= texelFetch(shadow_tex, t, 0).r + 1e-5 ? 1.0 : 0.0;
        }
    }
    return lit / 9.0;
}

void main() {
    vec3 n = v_normal;
    vec3 to_eye = light.eye.w > 0.5 ? -light.eye_forward.xyz : light.eye.xyz - v_world;
    if (dot(n, n) > 1e-12) {
        n = normalize(gl_FrontFacing ? n : -n);
    } else {
        n = normalize(cross(dFdx(v_world), dFdy(v_world)));
        n = dot(n, to_eye) < 0.0 ? -n : n;
    }
    vec4 base_alpha = materials.factors[2 * v_material] * texture(base_tex, v_uv);
    // A masked surface's holes, as the depth pre-pass cut them (the equal test alone would
    // let the surface through where its cut-out shows what lies behind).
    if (base_alpha.a < materials.factors[2 * v_material + 1].w) discard;
    vec3 base = base_alpha.rgb;
    vec3 emissive = materials.factors[2 * v_material + 1].rgb * texture(emissive_tex, v_uv).rgb;
    float cos_sun = max(dot(n, light.sun_direction.xyz), 0.0);
    float sun = cos_sun > 0.0 ? cos_sun * sun_visibility(v_world, n) : 0.0;
    out_radiance = vec4(base * light.sun_irradiance.rgb * (sun / PI) + emissive, 1.0);
    out_albedo = vec4(base, 1.0);
}
