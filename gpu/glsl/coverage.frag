// Fractional coverage's composite (docs/design.md §1.4): pass 2's partial
// grass over pass 1's picture, pixel by pixel, by the shared coverageOver.
uniform sampler2D u_partial;
uniform sampler2D u_behind;
layout(location = 0) out vec4 o_color;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    precise vec4 c = coverageOver(texelFetch(u_partial, px, 0), texelFetch(u_behind, px, 0));
    o_color = c;
}
