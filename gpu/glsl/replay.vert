// Fragment replay (docs/design.md §4.1): a two-triangle quad inside [-1, 1], so
// no triangle is clipped and every pixel centre is shaded exactly once.
layout(location = 0) in vec2 a_corner;
void main() { gl_Position = vec4(a_corner.x, a_corner.y, 0.0f, 1.0f); }
