// The motion vector of the depth pre-pass: where the surface was in the previous frame
// minus where it is, in UV units of the image (x right, y down: Vulkan's NDC halved), so
// that times the image's size it is in pixels. The clip positions are interpolated and
// divided here, per fragment, which is exact under perspective.
layout(location = 0) in vec4 v_now;
layout(location = 1) in vec4 v_then;
layout(location = 0) out vec2 out_velocity;
#ifdef CUTOUT
#include "scene/cutout.glsl"
// The vertex shader's push block: the layout is this shader's.
layout(push_constant) uniform Push { mat4 clip; mat4 previous_clip; } pc;
#endif
void main() {
#ifdef CUTOUT
    cut_out();
#endif
    out_velocity = (v_then.xy / v_then.w - v_now.xy / v_now.w) * 0.5;
}
