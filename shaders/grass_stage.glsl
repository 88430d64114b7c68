// The grass stage's files in the order they compile: the one list that the
// GL programs (gpu/gl_program.cpp, which reads the #include lines) and the
// C++ builds (raster/cpu_shaders.h, wide_shaders.h, interval_shaders.h,
// where the preprocessor does) take. It comes after interface.glsl and
// btf_common.glsl, which have users of their own (the frame's uniforms,
// btf/'s direction weights). Only #include lines and comments here.
#include "shaders/sun.glsl"
#include "shaders/grass_inputs.glsl"
#include "shaders/grass.glsl"
#include "shaders/grass_additions.glsl"
#include "shaders/grass_steps.glsl"
