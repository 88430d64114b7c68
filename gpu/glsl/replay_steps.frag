// Fragment replay of every step (docs/parity.md): as replay.frag, but each
// fragment writes the values TURF_GRASS_STEP_VALUES lists (shaders/grass_steps.glsl)
// into a storage buffer, GRASS_STEP_VALUES floats per grid pixel.
uniform sampler2DArray u_inputs;
uniform int u_gridWidth;
layout(std430, binding = 0) buffer GrassStepsOut {
    float values[];
} u_steps;
layout(location = 0) out vec4 o_color;
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    GrassCapture c = GrassCapture(texelFetch(u_inputs, ivec3(p.x, p.y, 0), 0), texelFetch(u_inputs, ivec3(p.x, p.y, 1), 0),
                                  texelFetch(u_inputs, ivec3(p.x, p.y, 2), 0), texelFetch(u_inputs, ivec3(p.x, p.y, 3), 0));
    precise GrassSteps s = shadeGrassSteps(unpackGrassInputs(c));
    int k = (p.y * u_gridWidth + p.x) * GRASS_STEP_VALUES;
    // A buffer smaller than the grid (a kit's bad sizes) is left alone.
    if (k + GRASS_STEP_VALUES <= u_steps.values.length()) {
#define TURF_WRITE_STEP(step, name, value) \
    u_steps.values[k] = value;              \
    k = k + 1;
        TURF_GRASS_STEP_VALUES(TURF_WRITE_STEP)
    }
    o_color = s.fragment.color;
}
