// Headless OpenGL 4.5 core contexts through EGL, for turf and for
// turf-replay alike: EGL's device platform (EGL_EXT_platform_device: a GPU
// server's driver, or Mesa's software device), else Mesa's surfaceless
// platform, rendering into framebuffer objects only. libEGL.so.1 (glvnd's
// vendor-neutral loader) is opened at run time, so a machine without it
// gets one line saying so instead of a loader error.
#pragma once

#include <string>

namespace turf::gpu {

struct EglHeadless {
    void* context = nullptr;  // EGLContext; null when none could be made
    std::string description;  // e.g. "EGL device 0 of 1 (EGL_MESA_device_software)"
    std::string error;        // why not, when context is null
    bool badChoice = false;   // the device asked for does not exist: no other fallback
};

// Makes a context current on this thread on the device `device` names (an
// index; empty: TURF_GL_DEVICE, else 0). The process keeps one EGL display.
EglHeadless makeEglHeadlessContext(const char* device = nullptr);
void destroyEglHeadlessContext(void* context);

// eglGetProcAddress of the opened libEGL (null before a display exists).
void* eglProc(const char* name);

}  // namespace turf::gpu
