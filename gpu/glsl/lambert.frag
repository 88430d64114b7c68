uniform LambertParams u_lambert;
uniform sampler2D u_shadowMap;
in vec3 v_normal;
in vec3 v_worldPos;
layout(location = 0) out vec4 o_color;
void main() {
    precise vec4 c = lambertFragment(v_normal, v_worldPos, u_lambert, u_shadowMap);
    o_color = c;
}
