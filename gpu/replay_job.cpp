#include "gpu/replay_job.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace turf::gpu {

int uniformComponents(const std::string& type) {
    if (type == "float" || type == "int") return 1;
    if (type == "vec3") return 3;
    if (type == "ivec4") return 4;
    if (type == "mat4") return 16;
    return 0;
}

namespace {

void setUniform(GLuint p, const ReplayUniform& u) {
    const GLint at = glGetUniformLocation(p, u.name.c_str());
    if (at < 0) return;  // not active in this program (the test of the field lists checks the names)
    if (u.type == "int" || u.type == "ivec4") {
        std::vector<GLint> v(u.bits.size());
        std::memcpy(v.data(), u.bits.data(), 4 * v.size());
        if (u.type == "int")
            glProgramUniform1iv(p, at, 1, v.data());
        else
            glProgramUniform4iv(p, at, 1, v.data());
        return;
    }
    std::vector<GLfloat> v(u.bits.size());
    std::memcpy(v.data(), u.bits.data(), 4 * v.size());
    if (u.type == "float")
        glProgramUniform1fv(p, at, 1, v.data());
    else if (u.type == "vec3")
        glProgramUniform3fv(p, at, 1, v.data());
    else
        glProgramUniformMatrix4fv(p, at, 1, GL_FALSE, v.data());
}

}  // namespace

namespace {

// The GL objects of one run, released however the run ends.
struct RunObjects {
    GLuint program = 0, vao = 0, vbo = 0, ssbo = 0;
    std::vector<GLuint> textures;
    ~RunObjects() {
        glUseProgram(0);
        if (ssbo) {
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
            glDeleteBuffers(1, &ssbo);
        }
        if (vbo) glDeleteBuffers(1, &vbo);
        if (vao) glDeleteVertexArrays(1, &vao);
        if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
        if (program) glDeleteProgram(program);
        glEnable(GL_DEPTH_TEST);
    }
};

}  // namespace

ReplayResult runReplayJob(const ReplayJob& job) {
    if (job.width < 1 || job.height < 1) throw std::runtime_error("replay: an empty grid");
    GLint units = 0;
    glGetIntegerv(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS, &units);
    if (int(job.textures.size()) > units)
        throw std::runtime_error("replay: " + std::to_string(job.textures.size()) +
                                 " textures, the driver has " + std::to_string(units) + " units");
    // Every size before any GL work.
    for (const ReplayTexture& t : job.textures) {
        const std::size_t want =
            texelBytes(t.spec.format, t.spec.type) * std::size_t(t.spec.width) * t.spec.height * t.spec.depth;
        if (want == 0 || t.spec.bytes != want)
            throw std::runtime_error("replay: texture " + t.sampler + " has " + std::to_string(t.spec.bytes) +
                                     " bytes, its size and format need " + std::to_string(want));
    }
    for (const ReplayUniform& u : job.uniforms)
        if (int(u.bits.size()) != uniformComponents(u.type))
            throw std::runtime_error("uniform " + u.name + ": " + std::to_string(u.bits.size()) +
                                     " components for a " + u.type);
    RunObjects o;
    {
        const GLuint vs = compileShader(GL_VERTEX_SHADER, job.vertexSource, "the replay vertex stage");
        GLuint fs = 0;
        try {
            fs = compileShader(GL_FRAGMENT_SHADER, job.fragmentSource, "the replay fragment stage");
        } catch (...) {
            glDeleteShader(vs);
            throw;
        }
        o.program = linkProgram({vs, fs});
    }
    for (const ReplayUniform& u : job.uniforms) setUniform(o.program, u);
    for (std::size_t i = 0; i < job.textures.size(); ++i) {
        const ReplayTexture& t = job.textures[i];
        glActiveTexture(GL_TEXTURE0 + GLenum(i));
        o.textures.push_back(uploadTexture(t.spec));
        glProgramUniform1i(o.program, glGetUniformLocation(o.program, t.sampler.c_str()), GLint(i));
    }
    // Two triangles inside [-1, 1]: no triangle is clipped and every pixel
    // centre is shaded exactly once.
    const float quad[12] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glGenVertexArrays(1, &o.vao);
    glBindVertexArray(o.vao);
    glGenBuffers(1, &o.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, o.vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    const std::size_t storageCount = std::size_t(job.storageFloats) * std::size_t(job.width) * job.height;
    if (storageCount > 0) {
        const std::vector<float> zero(storageCount, 0.0f);
        glGenBuffers(1, &o.ssbo);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, o.ssbo);
        glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(storageCount * 4), zero.data(), GL_DYNAMIC_READ);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, o.ssbo);
    }
    ReplayResult r;
    {
        FloatTarget target(job.width, job.height, job.outputs);
        glDisable(GL_DEPTH_TEST);
        glUseProgram(o.program);
        const auto t0 = std::chrono::steady_clock::now();
        glDrawArrays(GL_TRIANGLES, 0, 6);
        glFinish();
        r.milliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        for (int i = 0; i < job.outputs; ++i) r.outputs.push_back(target.read(i));
    }
    if (o.ssbo) {
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        r.storage.resize(storageCount);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, o.ssbo);
        glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(storageCount * 4), r.storage.data());
    }
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        char b[16];
        std::snprintf(b, sizeof b, "0x%04x", unsigned(e));
        throw std::runtime_error(std::string("replay: GL error ") + b);
    }
    return r;
}

}  // namespace turf::gpu
