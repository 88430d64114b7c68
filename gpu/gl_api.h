// The OpenGL entry points of the code that both `turf` and `turf-replay`
// compile (gl_objects, replay_job): through libepoxy in turf, through the
// runner's own small loader (gl_loader.h) in turf-replay, which may need
// nothing at run time but the C library and the EGL loader.
#pragma once

#ifdef TURF_OWN_GL_LOADER
#include "gpu/gl_loader.h"
#else
#include <epoxy/gl.h>
#endif
