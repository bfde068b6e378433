// The lit views' light, written by the renderer every frame (src/renderer/lit.rs, `LightData`):
// a directional sun with its shadow map's transform, a uniform sky, the eye. World space,
// y up. Radiometry: the sun is an irradiance at normal incidence, the sky a radiance, so a
// diffuse surface of albedo a returns a * (sun * cos * shadow / pi + sky * visibility).
layout(std140, set = 0, binding = LIGHT_BINDING) uniform Light {
    // World to the shadow map's clip space (depth 0 near the sun).
    mat4 sun_clip;
    // Towards the sun, unit length; w: the shadow map's texel size in world units.
    vec4 sun_direction;
    // rgb: the sun's irradiance; w: the exposure the composite scales by.
    vec4 sun_irradiance;
    // rgb: the sky's radiance; w: unused.
    vec4 sky_radiance;
    // xyz: the eye, in world space; w: 1 for an orthographic view (its direction is
    // eye_forward then).
    vec4 eye;
    vec4 eye_forward;
} light;

const float PI = 3.14159265358979;
