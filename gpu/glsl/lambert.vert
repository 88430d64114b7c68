layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform LambertParams u_lambert;
out vec3 v_normal;
out vec3 v_worldPos;
precise gl_Position;
void main() {
    precise LambertVarying o = lambertVertex(a_position, a_normal, u_lambert);
    gl_Position = o.position;
    v_normal = o.normal;
    v_worldPos = o.worldPos;
}
