// The lane vocabulary of the shared subset, GLSL's side (docs/design.md §3).
// The oracle also compiles the shaders over groups of fragments
// (shaders/glsl_wide.h), where one `if` decides for the whole group; the
// shader therefore writes a condition that differs from fragment to
// fragment as a pick (a select, no arithmetic) and skips work with
// anyLane (true where any fragment of the group needs it). On a GPU every
// invocation is its own lane: a pick is the select `c ? a : b` and anyLane
// the condition itself. The C++ preludes define the same names
// (shaders/glsl_cpu.h for one fragment, shaders/glsl_wide.h for a group).
// Only GL compiles this file.

bool anyLane(bool c) { return c; }

// A loop counter the shader marks as the same for every fragment of a group
// (it starts at a constant and steps by one; its loop runs while anyLane, or
// a uniform, says so): the preludes keep it a scalar, so the group asks no
// lane of it whether they agree. On a GPU it is an int.
#define uniformInt int

float pick(bool c, float a, float b) { return c ? a : b; }
vec2 pick(bool c, vec2 a, vec2 b) { return c ? a : b; }
vec3 pick(bool c, vec3 a, vec3 b) { return c ? a : b; }
vec4 pick(bool c, vec4 a, vec4 b) { return c ? a : b; }
int pick(bool c, int a, int b) { return c ? a : b; }
ivec2 pick(bool c, ivec2 a, ivec2 b) { return c ? a : b; }
ivec3 pick(bool c, ivec3 a, ivec3 b) { return c ? a : b; }
bool pick(bool c, bool a, bool b) { return c ? a : b; }
