// The full-screen form of a pass function. build.rs generates, for every
// glsl/include/pass/NAME.glsl, a fragment shader that defines PASS_FN as NAME and includes
// common.glsl, the pass's file (which defines PASS_OUTPUT, its result's type) and this.
layout(location = 0) out PASS_OUTPUT out_value;
void main() { out_value = PASS_FN(ivec2(gl_FragCoord.xy)); }
