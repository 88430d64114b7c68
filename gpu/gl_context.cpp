#include "gpu/gl_context.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <epoxy/egl.h>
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

// One EGL display for the whole process, initialised once and never
// terminated: eglTerminate is not reference-counted, so a second context
// (GlContext::available while another exists) must not end the first.
struct EglDisplay {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string description, error;
    bool badChoice = false;  // the device asked for does not exist: no fallback
};

bool hasClientExtension(const char* name) {
    const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = ext; (p = std::strstr(p, name)); p += n)
        if ((p == ext || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

EglDisplay openEglDisplay() {
    EglDisplay d;
    if (!epoxy_has_egl()) {
        d.error = "no EGL library (libEGL.so.1; Debian: libegl1)";
        return d;
    }
    int wanted = 0;
    if (const char* e = std::getenv("TURF_GL_DEVICE"); e && *e) {
        char* end = nullptr;
        const long v = std::strtol(e, &end, 10);
        if (*end != '\0' || v < 0 || v > 64) {
            d.error = std::string("TURF_GL_DEVICE is \"") + e + "\"; give a device index from 0";
            d.badChoice = true;
            return d;
        }
        wanted = int(v);
    }
    if (hasClientExtension("EGL_EXT_device_enumeration") && hasClientExtension("EGL_EXT_platform_device")) {
        EGLDeviceEXT devices[64];
        EGLint count = 0;
        if (eglQueryDevicesEXT(64, devices, &count) && count > 0) {
            if (wanted >= count) {
                d.error = "TURF_GL_DEVICE is " + std::to_string(wanted) + "; this machine has " +
                          std::to_string(count) + " EGL device(s), 0 to " + std::to_string(count - 1);
                d.badChoice = true;
                return d;
            }
            EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[wanted], nullptr);
            EGLint major = 0, minor = 0;
            if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, &major, &minor)) {
                d.display = dpy;
                d.description = "EGL device " + std::to_string(wanted) + " of " + std::to_string(count);
                if (hasClientExtension("EGL_EXT_device_query")) {
                    const char* ext = eglQueryDeviceStringEXT(devices[wanted], EGL_EXTENSIONS);
                    const char* file = std::strstr(ext ? ext : "", "EGL_EXT_device_drm")
                                           ? eglQueryDeviceStringEXT(devices[wanted], EGL_DRM_DEVICE_FILE_EXT)
                                           : nullptr;
                    d.description += std::string(" (") + (ext && *ext ? ext : "no device extensions") +
                                     (file ? std::string("; ") + file : std::string()) + ")";
                }
                return d;
            }
            d.error = "EGL device " + std::to_string(wanted) +
                      " does not initialise (eglInitialize error 0x" +
                      [] {
                          char b[16];
                          std::snprintf(b, sizeof b, "%x", unsigned(eglGetError()));
                          return std::string(b);
                      }() +
                      ")";
        }
    }
    if (hasClientExtension("EGL_MESA_platform_surfaceless")) {
        EGLDisplay dpy =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (dpy != EGL_NO_DISPLAY && eglInitialize(dpy, &major, &minor)) {
            d.display = dpy;
            d.description = "EGL surfaceless platform (Mesa)";
            d.error.clear();
            return d;
        }
    }
    if (d.error.empty())
        d.error = "EGL has neither the device platform (EGL_EXT_platform_device) nor Mesa's surfaceless one";
    return d;
}

const EglDisplay& eglDisplay() {
    static const EglDisplay d = openEglDisplay();
    return d;
}

// A 4.5 core context on the process's EGL display, current on this thread
// with no surface; empty string on success, else the reason.
std::string makeEglContext(EGLContext& out) {
    const EglDisplay& d = eglDisplay();
    if (d.display == EGL_NO_DISPLAY) return d.error;
    if (!epoxy_has_egl_extension(d.display, "EGL_KHR_surfaceless_context"))
        return d.description + " lacks EGL_KHR_surfaceless_context";
    if (!eglBindAPI(EGL_OPENGL_API)) return d.description + " has no desktop OpenGL (eglBindAPI)";
    // No surface type: the context renders into framebuffer objects only
    // (a device display has no window system; EGL_WINDOW_BIT, the default,
    // would match no config).
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(d.display, configAttribs, &config, 1, &n) || n < 1)
        return d.description + " has no OpenGL config";
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
#ifndef NDEBUG
                                     EGL_CONTEXT_OPENGL_DEBUG,
                                     EGL_TRUE,
#endif
                                     EGL_NONE};
    out = eglCreateContext(d.display, config, EGL_NO_CONTEXT, contextAttribs);
    if (out == EGL_NO_CONTEXT) return d.description + " refuses an OpenGL 4.5 core context";
    if (!eglMakeCurrent(d.display, EGL_NO_SURFACE, EGL_NO_SURFACE, out)) {
        eglDestroyContext(d.display, out);
        out = EGL_NO_CONTEXT;
        return d.description + ": eglMakeCurrent without a surface failed";
    }
    return "";
}

}  // namespace

GlContext::GlContext(int width, int height, Surface surface, bool visible, const char* title) {
    std::string eglWhy;
    if (surface == Surface::Offscreen) {
        EGLContext c = EGL_NO_CONTEXT;
        eglWhy = makeEglContext(c);
        if (eglWhy.empty()) {
            eglContext_ = c;
            description_ = eglDisplay().description;
        }
    }
    if (!eglContext_ && eglDisplay().badChoice) throw std::runtime_error("no OpenGL context: " + eglWhy);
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
        const EGLDisplay d = eglDisplay().display;
        eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(d, static_cast<EGLContext>(eglContext_));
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
