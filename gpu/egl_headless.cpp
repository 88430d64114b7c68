#include "gpu/egl_headless.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#define EGL_NO_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace turf::gpu {

namespace {

// libEGL's entry points: the core ones by dlsym, the extensions by
// eglGetProcAddress.
struct Egl {
    void* lib = nullptr;
    PFNEGLGETPROCADDRESSPROC getProcAddress = nullptr;
    PFNEGLQUERYSTRINGPROC queryString = nullptr;
    PFNEGLGETERRORPROC getError = nullptr;
    PFNEGLINITIALIZEPROC initialize = nullptr;
    PFNEGLBINDAPIPROC bindApi = nullptr;
    PFNEGLCHOOSECONFIGPROC chooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC createContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC destroyContext = nullptr;
    PFNEGLMAKECURRENTPROC makeCurrent = nullptr;
    PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;
    std::string error;
};

template <class F>
bool symbol(void* lib, const char* name, F& out) {
    out = reinterpret_cast<F>(dlsym(lib, name));
    return out != nullptr;
}

Egl openEgl() {
    Egl e;
    e.lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
    if (!e.lib) {
        e.error = "no EGL library (libEGL.so.1; Debian: libegl1)";
        return e;
    }
    const char* missing = nullptr;
    if (!symbol(e.lib, "eglGetProcAddress", e.getProcAddress))
        missing = "eglGetProcAddress";
    else if (!symbol(e.lib, "eglQueryString", e.queryString))
        missing = "eglQueryString";
    else if (!symbol(e.lib, "eglGetError", e.getError))
        missing = "eglGetError";
    else if (!symbol(e.lib, "eglInitialize", e.initialize))
        missing = "eglInitialize";
    else if (!symbol(e.lib, "eglBindAPI", e.bindApi))
        missing = "eglBindAPI";
    else if (!symbol(e.lib, "eglChooseConfig", e.chooseConfig))
        missing = "eglChooseConfig";
    else if (!symbol(e.lib, "eglCreateContext", e.createContext))
        missing = "eglCreateContext";
    else if (!symbol(e.lib, "eglDestroyContext", e.destroyContext))
        missing = "eglDestroyContext";
    else if (!symbol(e.lib, "eglMakeCurrent", e.makeCurrent))
        missing = "eglMakeCurrent";
    if (missing) {
        e.error = std::string("libEGL.so.1 lacks ") + missing;
        e.lib = nullptr;
        return e;
    }
    e.queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(e.getProcAddress("eglQueryDevicesEXT"));
    e.queryDeviceString =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(e.getProcAddress("eglQueryDeviceStringEXT"));
    e.getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(e.getProcAddress("eglGetPlatformDisplayEXT"));
    return e;
}

Egl& egl() {
    static Egl e = openEgl();
    return e;
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

std::string hex(unsigned v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%x", v);
    return b;
}

// One EGL display for the whole process, initialised once and never
// terminated: eglTerminate is not reference-counted, so a second context
// (GlContext::available while another exists) must not end the first.
struct Display {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string description, error;
    bool badChoice = false;
};

Display openDisplay(const char* device) {
    Display d;
    Egl& e = egl();
    if (!e.lib) {
        d.error = e.error;
        return d;
    }
    int wanted = 0;
    const char* choice = device && *device ? device : std::getenv("TURF_GL_DEVICE");
    const char* what = device && *device ? "--gl-device" : "TURF_GL_DEVICE";
    if (choice && *choice) {
        char* end = nullptr;
        const long v = std::strtol(choice, &end, 10);
        if (*end != '\0' || v < 0 || v > 64) {
            d.error = std::string(what) + " is \"" + choice + "\"; give a device index from 0";
            d.badChoice = true;
            return d;
        }
        wanted = int(v);
    }
    const char* client = e.queryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (hasExtension(client, "EGL_EXT_device_enumeration") &&
        hasExtension(client, "EGL_EXT_platform_device") && e.queryDevices && e.getPlatformDisplay) {
        EGLDeviceEXT devices[64];
        EGLint count = 0;
        if (e.queryDevices(64, devices, &count) && count > 0) {
            if (wanted >= count) {
                d.error = std::string(what) + " is " + std::to_string(wanted) + "; this machine has " +
                          std::to_string(count) + " EGL device(s), 0 to " + std::to_string(count - 1);
                d.badChoice = true;
                return d;
            }
            EGLDisplay dpy = e.getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[wanted], nullptr);
            EGLint major = 0, minor = 0;
            if (dpy != EGL_NO_DISPLAY && e.initialize(dpy, &major, &minor)) {
                d.display = dpy;
                d.description = "EGL device " + std::to_string(wanted) + " of " + std::to_string(count);
                if (hasExtension(client, "EGL_EXT_device_query") && e.queryDeviceString) {
                    const char* ext = e.queryDeviceString(devices[wanted], EGL_EXTENSIONS);
                    const char* file = hasExtension(ext, "EGL_EXT_device_drm")
                                           ? e.queryDeviceString(devices[wanted], EGL_DRM_DEVICE_FILE_EXT)
                                           : nullptr;
                    d.description += std::string(" (") + (ext && *ext ? ext : "no device extensions") +
                                     (file ? std::string("; ") + file : std::string()) + ")";
                }
                return d;
            }
            d.error = "EGL device " + std::to_string(wanted) + " does not initialise (eglInitialize error " +
                      hex(unsigned(e.getError())) + ")";
            // A device asked for by name is that device or nothing: no silent
            // fall back to Mesa's software renderer.
            if (choice && *choice) {
                d.badChoice = true;
                return d;
            }
        }
    }
    if (hasExtension(client, "EGL_MESA_platform_surfaceless") && e.getPlatformDisplay) {
        EGLDisplay dpy = e.getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (dpy != EGL_NO_DISPLAY && e.initialize(dpy, &major, &minor)) {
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

const Display& display(const char* device) {
    static const Display d = openDisplay(device);
    return d;
}

}  // namespace

void* eglProc(const char* name) {
    Egl& e = egl();
    return e.lib ? reinterpret_cast<void*>(e.getProcAddress(name)) : nullptr;
}

EglHeadless makeEglHeadlessContext(const char* device) {
    EglHeadless r;
    const Display& d = display(device);
    r.badChoice = d.badChoice;
    if (d.display == EGL_NO_DISPLAY) {
        r.error = d.error;
        return r;
    }
    Egl& e = egl();
    if (!hasExtension(e.queryString(d.display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
        r.error = d.description + " lacks EGL_KHR_surfaceless_context";
        return r;
    }
    if (!e.bindApi(EGL_OPENGL_API)) {
        r.error = d.description + " has no desktop OpenGL (eglBindAPI)";
        return r;
    }
    // No surface type: the context renders into framebuffer objects only
    // (a device display has no window system; EGL_WINDOW_BIT, the default,
    // would match no config).
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!e.chooseConfig(d.display, configAttribs, &config, 1, &n) || n < 1) {
        r.error = d.description + " has no OpenGL config";
        return r;
    }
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
    EGLContext c = e.createContext(d.display, config, EGL_NO_CONTEXT, contextAttribs);
    if (c == EGL_NO_CONTEXT) {
        r.error = d.description + " refuses an OpenGL 4.5 core context";
        return r;
    }
    if (!e.makeCurrent(d.display, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        e.destroyContext(d.display, c);
        r.error = d.description + ": eglMakeCurrent without a surface failed";
        return r;
    }
    r.context = c;
    r.description = d.description;
    return r;
}

void destroyEglHeadlessContext(void* context) {
    if (!context) return;
    Egl& e = egl();
    const EGLDisplay d = display(nullptr).display;
    e.makeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    e.destroyContext(d, static_cast<EGLContext>(context));
}

}  // namespace turf::gpu
