// GL wrapper of the grass vertex stage: attributes in, varyings out. The
// algorithm is grassVertex() in shaders/grass_inputs.glsl.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_tangent;
layout(location = 3) in vec2 a_uv;
layout(location = 4) in vec3 a_curvature;
uniform GrassParams u_grass;
out vec2 v_uv;
out vec3 v_viewLocal;
out vec3 v_lightLocal;
out vec3 v_worldPos;
out vec3 v_curvature;
// `precise` everywhere a value leaves a stage: without it Mesa may
// reassociate constant arithmetic (measured: 1 ULP off the oracle).
precise gl_Position;
void main() {
    precise GrassVarying o = grassVertex(a_position, a_normal, a_tangent, a_uv, a_curvature, u_grass);
    gl_Position = o.position;
    v_uv = o.uv;
    v_viewLocal = o.viewLocal;
    v_lightLocal = o.lightLocal;
    v_worldPos = o.worldPos;
    v_curvature = o.curvature;
}
