// turf-replay's OpenGL loader: the entry points gl_objects.cpp,
// replay_job.cpp, gl_program.cpp and gl_renderer.cpp call, as pointers filled from eglGetProcAddress (EGL 1.5
// returns core functions too). Only for builds with TURF_OWN_GL_LOADER;
// turf itself uses libepoxy.
#pragma once

#include <string>

#include <GL/glcorearb.h>

#define TURF_GL_FUNCTIONS(X)                                       \
    X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                     \
    X(PFNGLATTACHSHADERPROC, glAttachShader)                       \
    X(PFNGLBINDBUFFERPROC, glBindBuffer)                           \
    X(PFNGLBINDBUFFERBASEPROC, glBindBufferBase)                   \
    X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                 \
    X(PFNGLBINDTEXTUREPROC, glBindTexture)                         \
    X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                 \
    X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                 \
    X(PFNGLBUFFERDATAPROC, glBufferData)                           \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)   \
    X(PFNGLCLEARPROC, glClear)                                     \
    X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)                     \
    X(PFNGLCLEARCOLORPROC, glClearColor)                           \
    X(PFNGLCLEARDEPTHPROC, glClearDepth)                           \
    X(PFNGLCOLORMASKPROC, glColorMask)                             \
    X(PFNGLCOMPILESHADERPROC, glCompileShader)                     \
    X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                     \
    X(PFNGLCREATESHADERPROC, glCreateShader)                       \
    X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                     \
    X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)           \
    X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                     \
    X(PFNGLDELETESHADERPROC, glDeleteShader)                       \
    X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                   \
    X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)           \
    X(PFNGLDEPTHFUNCPROC, glDepthFunc)                             \
    X(PFNGLDISABLEPROC, glDisable)                                 \
    X(PFNGLDRAWARRAYSPROC, glDrawArrays)                           \
    X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                         \
    X(PFNGLDRAWELEMENTSPROC, glDrawElements)                       \
    X(PFNGLENABLEPROC, glEnable)                                   \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) \
    X(PFNGLFINISHPROC, glFinish)                                   \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)       \
    X(PFNGLGENBUFFERSPROC, glGenBuffers)                           \
    X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                 \
    X(PFNGLGENTEXTURESPROC, glGenTextures)                         \
    X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                 \
    X(PFNGLGETACTIVEUNIFORMPROC, glGetActiveUniform)               \
    X(PFNGLGETBUFFERSUBDATAPROC, glGetBufferSubData)               \
    X(PFNGLGETERRORPROC, glGetError)                               \
    X(PFNGLGETINTEGERVPROC, glGetIntegerv)                         \
    X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)             \
    X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                       \
    X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)               \
    X(PFNGLGETSHADERIVPROC, glGetShaderiv)                         \
    X(PFNGLGETSTRINGPROC, glGetString)                             \
    X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)           \
    X(PFNGLLINKPROGRAMPROC, glLinkProgram)                         \
    X(PFNGLMEMORYBARRIERPROC, glMemoryBarrier)                     \
    X(PFNGLPIXELSTOREIPROC, glPixelStorei)                         \
    X(PFNGLPROGRAMUNIFORM1FPROC, glProgramUniform1f)               \
    X(PFNGLPROGRAMUNIFORM1FVPROC, glProgramUniform1fv)             \
    X(PFNGLPROGRAMUNIFORM1IPROC, glProgramUniform1i)               \
    X(PFNGLPROGRAMUNIFORM1IVPROC, glProgramUniform1iv)             \
    X(PFNGLPROGRAMUNIFORM3FVPROC, glProgramUniform3fv)             \
    X(PFNGLPROGRAMUNIFORM4IPROC, glProgramUniform4i)               \
    X(PFNGLPROGRAMUNIFORM4IVPROC, glProgramUniform4iv)             \
    X(PFNGLPROGRAMUNIFORMMATRIX4FVPROC, glProgramUniformMatrix4fv) \
    X(PFNGLREADBUFFERPROC, glReadBuffer)                           \
    X(PFNGLREADPIXELSPROC, glReadPixels)                           \
    X(PFNGLSHADERSOURCEPROC, glShaderSource)                       \
    X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                           \
    X(PFNGLTEXIMAGE3DPROC, glTexImage3D)                           \
    X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                     \
    X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
    X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)         \
    X(PFNGLVIEWPORTPROC, glViewport)

namespace turf::gpu::gl {
#define TURF_GL_DECLARE(type, name) extern type name;
TURF_GL_FUNCTIONS(TURF_GL_DECLARE)
#undef TURF_GL_DECLARE
}  // namespace turf::gpu::gl

#define TURF_GL_ALIAS(type, name) using turf::gpu::gl::name;
TURF_GL_FUNCTIONS(TURF_GL_ALIAS)
#undef TURF_GL_ALIAS

namespace turf::gpu {
// Fills every pointer from `getProc`; returns the name of the first one it
// cannot find, or an empty string.
std::string loadGl(void* (*getProc)(const char* name));
}  // namespace turf::gpu
