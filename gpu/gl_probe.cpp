#include "gpu/gl_probe.h"

#include <stdexcept>

#include <epoxy/gl.h>

#include "gpu/gl_objects.h"
#include "gpu/gl_program.h"

namespace turf::gpu {

namespace {

GLuint floatTexture(int w, int h, const void* data) {
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, data);
    return t;
}

}  // namespace

std::vector<glm::vec4> runProbe(const std::vector<std::string>& files, const std::string& body,
                                const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
    const int W = 256, H = int((a.size() + W - 1) / W);
    std::vector<glm::vec4> pa(std::size_t(W) * H, glm::vec4(0)), pb = pa;
    std::copy(a.begin(), a.end(), pa.begin());
    std::copy(b.begin(), b.end(), pb.begin());
    std::string fs = "#version 450 core\n";
    for (const auto& f : files) fs += readShaderFile(f) + "\n";
    fs += body + R"(
uniform sampler2D u_a;
uniform sampler2D u_b;
layout(location = 0) out vec4 o_result;
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    precise vec4 r = probe(texelFetch(u_a, p, 0), texelFetch(u_b, p, 0));
    o_result = r;
})";
    const std::string vs = R"(#version 450 core
layout(location = 0) in vec2 a_corner;
void main() { gl_Position = vec4(a_corner.x, a_corner.y, 0.0f, 1.0f); })";
    GLuint prog = glCreateProgram();
    GLuint v = compileShader(GL_VERTEX_SHADER, vs, "the probe's vertex stage");
    GLuint f = compileShader(GL_FRAGMENT_SHADER, fs, "the probe");
    glAttachShader(prog, v);
    glAttachShader(prog, f);
    glLinkProgram(prog);
    glDeleteShader(v);
    glDeleteShader(f);
    GLuint ta = floatTexture(W, H, pa.data()), tb = floatTexture(W, H, pb.data());
    GLuint out = floatTexture(W, H, nullptr), fbo;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out, 0);
    glViewport(0, 0, W, H);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(prog);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, ta);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, tb);
    glUniform1i(glGetUniformLocation(prog, "u_a"), 0);
    glUniform1i(glGetUniformLocation(prog, "u_b"), 1);
    const float quad[12] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    GLuint vao, vbo;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    std::vector<glm::vec4> res(std::size_t(W) * H);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_FLOAT, res.data());
    res.resize(a.size());
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    GLuint texs[3] = {ta, tb, out};
    glDeleteTextures(3, texs);
    glDeleteProgram(prog);
    return res;
}

}  // namespace turf::gpu
