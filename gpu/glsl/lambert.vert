layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_soilNormal;
layout(location = 3) in vec3 a_soilTangent;
layout(location = 4) in vec2 a_soilUv;
layout(location = 5) in float a_soilHeight;
uniform LambertParams u_lambert;
out vec3 v_normal;
out vec3 v_worldPos;
out vec3 v_soilLight;
out vec2 v_soilUv;
out float v_soilHeight;
precise gl_Position;
void main() {
    precise LambertVarying o =
        lambertVertex(a_position, a_normal, a_soilNormal, a_soilTangent, a_soilUv, a_soilHeight, u_lambert);
    gl_Position = o.position;
    v_normal = o.normal;
    v_worldPos = o.worldPos;
    v_soilLight = o.soilLight;
    v_soilUv = o.soilUv;
    v_soilHeight = o.soilHeight;
}
