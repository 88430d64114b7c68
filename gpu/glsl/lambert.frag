uniform LambertParams u_lambert;
in vec3 v_normal;
layout(location = 0) out vec4 o_color;
void main() {
    precise vec4 c = lambertFragment(v_normal, u_lambert);
    o_color = c;
}
