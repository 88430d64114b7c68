// An OpenGL 4.5 core context. Off-screen work (render --backend gl, parity,
// study, bench, the tests) needs no display: EGL's device platform
// (EGL_EXT_platform_device: a GPU server's driver, or Mesa's software
// device), else Mesa's surfaceless platform, rendering into framebuffer
// objects; only when EGL is missing does it fall back to a hidden GLFW
// window. The viewer's window is GLFW. Entry points come from libepoxy.
#pragma once

#include <string>

struct GLFWwindow;

namespace turf::gpu {

class GlContext {
public:
    enum class Surface { Offscreen, Window };

    // Throws std::runtime_error with the reason (which library, platform or
    // extension is missing) when no context can be made. The EGL device is
    // the one TURF_GL_DEVICE names (an index, `turf --gl-device N`), else 0.
    GlContext(int width, int height, Surface surface = Surface::Offscreen, bool visible = false,
              const char* title = "turf");
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    GLFWwindow* window() const { return window_; }  // null off-screen on EGL
    std::string renderer() const;                   // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version() const;
    // How the context was made, e.g. "EGL device 0 of 1 (EGL_MESA_device_software)".
    const std::string& description() const { return description_; }

    // Whether an off-screen context can be made at all here.
    static bool available(std::string* why = nullptr);

private:
    GLFWwindow* window_ = nullptr;
    void* eglContext_ = nullptr;  // EGLContext when made through EGL
    std::string description_;
};

}  // namespace turf::gpu
