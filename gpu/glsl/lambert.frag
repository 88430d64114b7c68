uniform LambertParams u_lambert;
uniform sampler2D u_shadowMap;
uniform isampler2D u_viewTopology;
uniform sampler2D u_viewPoints;
uniform sampler3D u_depthMaps;
in vec3 v_normal;
in vec3 v_worldPos;
in vec3 v_soilLight;
in vec2 v_soilUv;
in float v_soilHeight;
layout(location = 0) out vec4 o_color;
void main() {
    LambertVarying v;
    v.position = vec4(0.0f, 0.0f, 0.0f, 1.0f);
    v.normal = v_normal;
    v.worldPos = v_worldPos;
    v.soilLight = v_soilLight;
    v.soilUv = v_soilUv;
    v.soilHeight = v_soilHeight;
    precise vec4 c = lambertFragment(v, u_lambert, u_shadowMap, u_viewTopology, u_viewPoints, u_depthMaps);
    o_color = c;
}
