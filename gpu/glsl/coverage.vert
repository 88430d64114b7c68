// Fractional coverage's composite (docs/design.md §1.4): one triangle over
// the whole target, from gl_VertexID alone (no vertex buffer).
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));  // (0, 0), (2, 0), (0, 2)
    gl_Position = vec4(p.x * 2.0f - 1.0f, p.y * 2.0f - 1.0f, 0.0f, 1.0f);
}
