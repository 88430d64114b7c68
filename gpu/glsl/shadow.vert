// The sun's shadow map (shaders/sun.glsl): the casters seen from the sun.
layout(location = 0) in vec3 a_position;
uniform mat4 u_sunViewProj;
precise gl_Position;
void main() { gl_Position = shadowCasterVertex(a_position, u_sunViewProj); }
