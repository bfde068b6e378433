#version 450
// The lit views' last pass: the direct light, plus (`lit`) the sky on each surface's albedo
// times its AO and, where the AO stage gathered one bounce, the albedo times that bounce
// (`indirect` alone: that term), exposed, tone-mapped and sRGB-encoded into the output
// (offscreen RGBA8 or a UNORM swapchain image, as the AO views). Where nothing was drawn,
// the sky itself.
#define LIGHT_BINDING 3
#include "lit.glsl"

layout(push_constant) uniform Push {
    // The AO's power (as the AO views apply it).
    float power;
    // 0: direct light alone; 1: lit (direct + sky x AO + bounce); 2: the bounce alone.
    int view;
    // 1 where indirect_tex holds this frame's bounce (else it is not read).
    int gathered;
} pc;
layout(set = 0, binding = 0) uniform sampler2D radiance_tex;
layout(set = 0, binding = 1) uniform sampler2D albedo_tex;
// The AO stage's final AO (r) and linear depth (g), a layer per MSAA sample (one here).
layout(set = 0, binding = 2) uniform sampler2DArray ao_tex;
// The incident light of one bounce (rgb), the AO stage's.
layout(set = 0, binding = 4) uniform sampler2D indirect_tex;
layout(location = 0) out vec4 out_colour;

// Narkowicz's fit of the ACES filmic curve: highlights roll off instead of clipping.
vec3 tone_map(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgb_encode(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 albedo = texelFetch(albedo_tex, px, 0);
    vec3 colour;
    if (albedo.a == 0.0) {
        colour = light.sky_radiance.rgb;
    } else {
        vec3 bounce = pc.gathered == 1 ? albedo.rgb * texelFetch(indirect_tex, px, 0).rgb : vec3(0.0);
        colour = pc.view == 2 ? bounce : texelFetch(radiance_tex, px, 0).rgb;
        if (pc.view == 1) {
            float ao = pow(clamp(texelFetch(ao_tex, ivec3(px, 0), 0).r, 0.0, 1.0), pc.power);
            colour += albedo.rgb * light.sky_radiance.rgb * ao + bounce;
        }
    }
    out_colour = vec4(srgb_encode(tone_map(colour * light.sun_irradiance.w)), 1.0);
}
