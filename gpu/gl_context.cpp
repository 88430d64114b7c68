#include "gpu/gl_context.h"

#include "gpu/egl_headless.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <epoxy/gl.h>
// GLFW after epoxy: epoxy must come before any GL header.
#include <GLFW/glfw3.h>

namespace turf::gpu {

namespace {

std::string gLastGlfwError;
void onGlfwError(int code, const char* what) {
    gLastGlfwError = "GLFW error " + std::to_string(code) + ": " + (what ? what : "");
}

#ifndef NDEBUG
void GLAPIENTRY onGlDebug(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* msg,
                          const void*) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    std::fprintf(stderr, "GL debug%s: %s\n", type == GL_DEBUG_TYPE_ERROR ? " (error)" : "", msg);
}
#endif

}  // namespace

GlContext::GlContext(int width, int height, Surface surface, bool visible, const char* title) {
    std::string eglWhy;
    if (surface == Surface::Offscreen) {
        EglHeadless h = makeEglHeadlessContext();
        eglWhy = h.error;
        eglContext_ = h.context;
        description_ = h.description;
        if (!eglContext_ && h.badChoice) throw std::runtime_error("no OpenGL context: " + eglWhy);
    }
    if (!eglContext_) {
        glfwSetErrorCallback(onGlfwError);
        // A loaded X server can refuse a connection for a moment: try a few
        // times before giving up.
        bool ok = false;
        for (int attempt = 0; attempt < 8 && !ok; ++attempt) {
            ok = glfwInit();
            if (!ok) std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
        const std::string also = eglWhy.empty() ? "" : "; EGL: " + eglWhy;
        if (!ok)
            throw std::runtime_error(
                "no OpenGL context: GLFW cannot initialise (no display?): " + gLastGlfwError + also);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
#ifndef NDEBUG
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
#endif
        window_ = glfwCreateWindow(width, height, title, nullptr, nullptr);
        if (!window_) {
            glfwTerminate();
            throw std::runtime_error("cannot create an OpenGL 4.5 core context: " + gLastGlfwError + also);
        }
        glfwMakeContextCurrent(window_);
        const char* display = std::getenv("DISPLAY");
        description_ = std::string("GLFW ") + (visible ? "window" : "hidden window") + " on display " +
                       (display ? display : "(none)");
    }
#ifndef NDEBUG
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onGlDebug, nullptr);
#endif
}

GlContext::~GlContext() {
    if (eglContext_) {
        destroyEglHeadlessContext(eglContext_);
        return;
    }
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
}

std::string GlContext::renderer() const {
    return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}
std::string GlContext::version() const {
    return reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

bool GlContext::available(std::string* why) {
    try {
        GlContext c(16, 16);
        return true;
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return false;
    }
}

}  // namespace turf::gpu
