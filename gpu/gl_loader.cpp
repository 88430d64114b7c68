#include "gpu/gl_loader.h"

namespace turf::gpu {

namespace gl {
#define TURF_GL_DEFINE(type, name) type name = nullptr;
TURF_GL_FUNCTIONS(TURF_GL_DEFINE)
#undef TURF_GL_DEFINE
}  // namespace gl

std::string loadGl(void* (*getProc)(const char*)) {
#define TURF_GL_LOAD(type, name)                       \
    gl::name = reinterpret_cast<type>(getProc(#name)); \
    if (!gl::name) return #name;
    TURF_GL_FUNCTIONS(TURF_GL_LOAD)
#undef TURF_GL_LOAD
    return "";
}

}  // namespace turf::gpu
