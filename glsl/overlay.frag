#version 450
// The viewer's text overlay: an 8x8 bitmap font (128 ASCII glyphs, a byte per row, bit 0
// leftmost) and a grid of character codes, drawn over the frame at pc.scale x its size.
// Code 0 is transparent; any other code draws its glyph on a dark box.
layout(push_constant) uniform Push { int scale; } pc;
layout(set = 0, binding = 0, std430) readonly buffer Font { uint rows[256]; } font;
layout(set = 0, binding = 1, std430) readonly buffer Text { uint codes[]; } text;
layout(location = 0) out vec4 out_color;

const int COLS = 100;
const int ROWS = 32;
const ivec2 ORIGIN = ivec2(8, 8);

void main() {
    int scale = max(pc.scale, 1);
    ivec2 p = ivec2(gl_FragCoord.xy) - ORIGIN;
    ivec2 cell = p / (8 * scale);
    // Transparent rather than `discard`, which would need shaderDemoteToHelperInvocation.
    out_color = vec4(0.0);
    if (p.x < 0 || p.y < 0 || cell.x >= COLS || cell.y >= ROWS) return;
    uint ch = text.codes[cell.y * COLS + cell.x] & 127u;
    if (ch == 0u) return;
    ivec2 q = (p / scale) % 8;
    uint index = ch * 8u + uint(q.y);
    uint row = (font.rows[index / 4u] >> (8u * (index % 4u))) & 0xFFu;
    bool on = ((row >> uint(q.x)) & 1u) != 0u;
    out_color = on ? vec4(1.0, 0.95, 0.6, 1.0) : vec4(0.0, 0.0, 0.0, 0.6);
}
