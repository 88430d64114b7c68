// An OpenGL 4.5 core context through GLFW: a hidden window for off-screen
// work, a visible one for the viewer. Entry points come from libepoxy.
#pragma once

#include <string>

struct GLFWwindow;

namespace turf::gpu {

class GlContext {
public:
    // Throws std::runtime_error with the reason when no context can be made.
    GlContext(int width, int height, bool visible, const char* title = "turf");
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    GLFWwindow* window() const { return window_; }
    std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version() const;

    // Whether a context can be made at all here (a display exists, GL 4.5).
    static bool available(std::string* why = nullptr);

private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace turf::gpu
