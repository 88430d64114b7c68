#include "gpu/viewer.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <epoxy/gl.h>
// GLFW after epoxy: epoxy must come before any GL header.
#include <GLFW/glfw3.h>
#include <glm/geometric.hpp>
#include <glm/gtx/rotate_vector.hpp>
#include <glm/trigonometric.hpp>

#include "base/float_image.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"

namespace turf::gpu {

namespace {

struct State {
    Frame* frame;
    GlRenderer* renderer;
    std::string screenshot;
    bool dragOrbit = false, dragSun = false;
    double lastX = 0, lastY = 0;
    bool dirty = true;
};

void writeScreenshot(State& s) {
    GlImage img = s.renderer->render(true);
    FloatImage out{img.width, img.height, {"R", "G", "B"}, {}};
    out.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c)
                out.pixels[(std::size_t(y) * img.width + x) * 3 + c] =
                    img.color[std::size_t(img.height - 1 - y) * img.width + x][c];
    writeImage(s.screenshot, out, "--screenshot");
    std::printf("wrote %s\n", s.screenshot.c_str());
}

void orbit(Frame& f, float yaw, float pitch) {
    Camera& c = f.scene.camera;
    glm::vec3 off = c.position - c.lookAt;
    off = glm::rotate(off, yaw, glm::vec3(0, 0, 1));
    glm::vec3 side = glm::normalize(glm::cross(off, glm::vec3(0, 0, 1)));
    glm::vec3 tilted = glm::rotate(off, pitch, side);
    if (std::abs(glm::normalize(tilted).z) < 0.98f) off = tilted;
    c.position = c.lookAt + off;
}

void onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    State& s = *static_cast<State*>(glfwGetWindowUserPointer(w));
    GrassUniforms& g = s.frame->grass;
    Camera& c = s.frame->scene.camera;
    glm::vec3 fwd = glm::normalize(c.lookAt - c.position), right = glm::normalize(glm::cross(fwd, c.up));
    const float step = 0.05f * glm::length(c.lookAt - c.position);
    const int maxY = s.frame->btf.counts[0], maxC = std::min(s.frame->btf.counts[1], s.frame->btf.counts[2]);
    switch (key) {
        case GLFW_KEY_ESCAPE:
            glfwSetWindowShouldClose(w, 1);
            break;
        case GLFW_KEY_1:
            g.silhouettes ^= 1;
            break;
        case GLFW_KEY_2:
            g.depthOffset ^= 1;
            break;
        case GLFW_KEY_3:
            g.seamBlending ^= 1;
            break;
        case GLFW_KEY_4:
            g.chroma ^= 1;
            break;
        case GLFW_KEY_5:
            // Level of detail: the radians per pixel it reads (scene/frame.cpp).
            g.lodPixelAngle = g.lodPixelAngle > 0
                                  ? 0.0f
                                  : 2.0f * std::tan(glm::radians(c.fovYDeg) * 0.5f) / float(c.height);
            break;
        case GLFW_KEY_6:
            g.nearestDirection ^= 1;
            break;
        case GLFW_KEY_7:
            // Shadows: the pass and the lookups (scene/frame.cpp refreshShadow).
            s.frame->effects.shadows = !s.frame->effects.shadows;
            s.frame->effects.grassShadows = s.frame->effects.shadows;
            refreshShadow(*s.frame);
            break;
        case GLFW_KEY_8:
            // Parallax-corrected view interpolation (shaders/grass_additions.glsl viewFootprints).
            g.parallax ^= 1;
            break;
        case GLFW_KEY_9:
            // Fractional coverage where silhouettes cut (docs/design.md §1.4): two grass passes.
            s.frame->effects.fractionalCoverage = !s.frame->effects.fractionalCoverage;
            break;
        case GLFW_KEY_EQUAL:
            g.coefY = std::min(maxY, g.coefY + 4);
            break;
        case GLFW_KEY_MINUS:
            g.coefY = std::max(1, g.coefY - 4);
            break;
        case GLFW_KEY_RIGHT_BRACKET:
            g.coefCb = g.coefCr = std::min(maxC, g.coefCb + 1);
            break;
        case GLFW_KEY_LEFT_BRACKET:
            g.coefCb = g.coefCr = std::max(1, g.coefCb - 1);
            break;
        case GLFW_KEY_W:
            c.position += fwd * step, c.lookAt += fwd * step;
            break;
        case GLFW_KEY_S:
            c.position -= fwd * step, c.lookAt -= fwd * step;
            break;
        case GLFW_KEY_D:
            c.position += right * step, c.lookAt += right * step;
            break;
        case GLFW_KEY_A:
            c.position -= right * step, c.lookAt -= right * step;
            break;
        case GLFW_KEY_E:
            c.position.z += step, c.lookAt.z += step;
            break;
        case GLFW_KEY_Q:
            c.position.z -= step, c.lookAt.z -= step;
            break;
        case GLFW_KEY_P:
            if (!s.screenshot.empty()) writeScreenshot(s);
            break;
        default:
            return;
    }
    s.dirty = true;
}

void onButton(GLFWwindow* w, int button, int action, int) {
    State& s = *static_cast<State*>(glfwGetWindowUserPointer(w));
    bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) s.dragOrbit = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) s.dragSun = down;
    glfwGetCursorPos(w, &s.lastX, &s.lastY);
}

void onMove(GLFWwindow* w, double x, double y) {
    State& s = *static_cast<State*>(glfwGetWindowUserPointer(w));
    float dx = float(x - s.lastX) * 0.005f, dy = float(y - s.lastY) * 0.005f;
    s.lastX = x, s.lastY = y;
    if (s.dragOrbit) orbit(*s.frame, -dx, -dy);
    if (s.dragSun) {
        glm::vec3& sun = s.frame->scene.sunDirection;
        sun = glm::rotate(sun, -dx, glm::vec3(0, 0, 1));
        glm::vec3 side = glm::normalize(glm::cross(sun, glm::vec3(0, 0, 1)));
        glm::vec3 t = glm::rotate(sun, dy, side);
        if (t.z > 0.02f && t.z < 0.999f) sun = glm::normalize(t);
    }
    if (s.dragOrbit || s.dragSun) s.dirty = true;
}

void onScroll(GLFWwindow* w, double, double dy) {
    State& s = *static_cast<State*>(glfwGetWindowUserPointer(w));
    Camera& c = s.frame->scene.camera;
    c.position = c.lookAt + (c.position - c.lookAt) * float(std::pow(0.9, dy));
    s.dirty = true;
}

}  // namespace

int runViewer(Frame& frame, const ViewerOptions& opt) {
    const Camera& cam = frame.scene.camera;
    GlContext ctx(cam.width, cam.height, GlContext::Surface::Window, opt.frames == 0, "turf view");
    GlRenderer renderer(frame);
    State s{&frame, &renderer, opt.screenshot};
    GLFWwindow* w = ctx.window();
    glfwSetWindowUserPointer(w, &s);
    glfwSetKeyCallback(w, onKey);
    glfwSetMouseButtonCallback(w, onButton);
    glfwSetCursorPosCallback(w, onMove);
    glfwSetScrollCallback(w, onScroll);
    glfwSwapInterval(0);
    double avg = 0;
    for (int n = 0; !glfwWindowShouldClose(w); ++n) {
        if (opt.frames > 0) {
            if (n >= opt.frames) break;
            orbit(frame, 0.5f * 3.14159265f / 180.0f, 0.0f);  // the scripted camera: half a degree a frame
            s.dirty = true;
        }
        if (s.dirty) {
            refreshCameraAndSun(frame);
            renderer.updateUniforms(frame);
            int fw, fh;
            glfwGetFramebufferSize(w, &fw, &fh);
            GlImage img = renderer.render(false, fw, fh);
            avg = n == 0 ? img.milliseconds : 0.9 * avg + 0.1 * img.milliseconds;
            glfwSwapBuffers(w);
            s.dirty = false;
            char title[256];
            const GrassUniforms& g = frame.grass;
            std::snprintf(
                title, sizeof title,
                "turf view - %.1f ms/frame - Y %d Cb %d Cr %d - [1] silhouettes %s [2] occlusion %s "
                "[3] seams %s [4] chroma %s [5] lod %s [6] %s directions [7] shadows %s [8] parallax %s "
                "[9] coverage %s",
                avg, g.coefY, g.coefCb, g.coefCr, g.silhouettes ? "on" : "off", g.depthOffset ? "on" : "off",
                g.seamBlending ? "on" : "off", g.chroma ? "on" : "off", g.lodPixelAngle > 0 ? "on" : "off",
                g.nearestDirection ? "nearest" : "three", g.shadows ? "on" : "off", g.parallax ? "on" : "off",
                !g.silhouettes                     ? "uncut"
                : frame.effects.fractionalCoverage ? "fractional"
                                                   : "discard");
            glfwSetWindowTitle(w, title);
        }
        if (opt.frames > 0)
            glfwPollEvents();
        else
            glfwWaitEventsTimeout(0.1);
    }
    if (opt.frames > 0) {
        std::printf("view: %d frames, %.1f ms/frame (moving average) on %s\n", opt.frames, avg,
                    ctx.renderer().c_str());
        if (!opt.screenshot.empty()) writeScreenshot(s);
    }
    return 0;
}

}  // namespace turf::gpu
