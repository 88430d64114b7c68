#include "gpu/gl_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>

#include <glm/gtc/type_ptr.hpp>

#include "gpu/gl_objects.h"
#include "gpu/gl_program.h"
#include "gpu/replay_frame.h"  // grassTextures
#include "scene/pixel_samples.h"

namespace turf::gpu {

namespace {

struct GpuMesh {
    GLuint vao = 0, ebo = 0;
    std::vector<GLuint> vbos;
    GLsizei count = 0;
};

template <class V>
void attribute(GpuMesh& m, GLuint loc, const std::vector<V>& data, int comps) {
    GLuint vbo;
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(V)), data.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, comps, GL_FLOAT, GL_FALSE, sizeof(V), nullptr);
    m.vbos.push_back(vbo);
}

enum class MeshKind { Grass, Occluder, Soil };

GpuMesh upload(const Mesh& mesh, MeshKind kind) {
    GpuMesh m;
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    attribute(m, 0, mesh.positions, 3);
    attribute(m, 1, mesh.normals, 3);
    if (kind == MeshKind::Grass) {
        attribute(m, 2, mesh.tangents, 3);
        attribute(m, 3, mesh.uvs, 2);
        attribute(m, 4, mesh.curvatures, 3);
    } else if (kind == MeshKind::Occluder) {
        attribute(m, 2, mesh.soilNormals, 3);
        attribute(m, 3, mesh.soilTangents, 3);
        attribute(m, 4, mesh.uvs, 2);
        attribute(m, 5, mesh.soilHeights, 1);
    }
    glGenBuffers(1, &m.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * 4), mesh.indices.data(),
                 GL_STATIC_DRAW);
    m.count = GLsizei(mesh.indices.size());
    glBindVertexArray(0);
    return m;
}

void release(GpuMesh& m) {
    glDeleteBuffers(GLsizei(m.vbos.size()), m.vbos.data());
    glDeleteBuffers(1, &m.ebo);
    glDeleteVertexArrays(1, &m.vao);
}

GLuint texture(GLenum target, GLenum internal, GLenum format, GLenum type, int w, int h, int d,
               const void* data) {
    return uploadTexture({target, internal, format, type, w, h, d, data, 0});
}

GLint loc(GLuint prog, const char* name) {
    return glGetUniformLocation(prog, name);
}

// One glProgramUniform per type of the field lists in shaders/interface.glsl.
void setUniform(GLuint p, const char* name, const glm::mat4& v) {
    glProgramUniformMatrix4fv(p, loc(p, name), 1, GL_FALSE, glm::value_ptr(v));
}
void setUniform(GLuint p, const char* name, const glm::vec3& v) {
    glProgramUniform3fv(p, loc(p, name), 1, glm::value_ptr(v));
}
void setUniform(GLuint p, const char* name, float v) {
    glProgramUniform1f(p, loc(p, name), v);
}
void setUniform(GLuint p, const char* name, int v) {
    glProgramUniform1i(p, loc(p, name), v);
}
void setUniform(GLuint p, const char* name, const glm::ivec4& v) {
    glProgramUniform4i(p, loc(p, name), v.x, v.y, v.z, v.w);
}

// The uniform names and setters, expanded from the one field list; the test
// GlRender.UniformStructsMatch checks that the linked program's active
// uniforms are exactly these names.
#define TURF_GRASS_NAME(type, name) "u_grass." #name,
const char* const kGrassUniformNames[] = {TURF_GRASS_PARAMS(TURF_GRASS_NAME)};
#undef TURF_GRASS_NAME

void setGrassUniforms(GLuint p, const GrassUniforms& u) {
#define TURF_SET_GRASS(type, name) setUniform(p, "u_grass." #name, u.name);
    TURF_GRASS_PARAMS(TURF_SET_GRASS)
#undef TURF_SET_GRASS
}

void setLambertUniforms(GLuint p, const LambertUniforms& u) {
#define TURF_SET_LAMBERT(type, name) setUniform(p, "u_lambert." #name, u.name);
    TURF_LAMBERT_PARAMS(TURF_SET_LAMBERT)
#undef TURF_SET_LAMBERT
}

// The grass program's textures, unit i for kGrassTextures[i], from the one
// list (TURF_GRASS_TEXTURES); the last, the shadow map, is drawn per frame,
// the others are the BTF's (textures[i]).
struct GrassTextureUnit {
    const char* uniform;
    GLenum target;
};
#define TURF_TEXTURE_UNIT(type, name) \
    {"u_textures." #name,             \
     std::string_view(#type) == "sampler3D" ? GLenum(GL_TEXTURE_3D) : GLenum(GL_TEXTURE_2D)},
const GrassTextureUnit kGrassTextures[] = {TURF_GRASS_TEXTURES(TURF_TEXTURE_UNIT)};
#undef TURF_TEXTURE_UNIT
constexpr int kSamplerCount = int(std::size(kGrassTextures)) - 1;  // the BTF's
constexpr int kShadowUnit = kSamplerCount;

}  // namespace

namespace {

// A float target read back as vec4 pixels.
struct Target : FloatTarget {
    using FloatTarget::FloatTarget;
    std::vector<glm::vec4> readColor(int i, int, int) const {
        const std::vector<float> f = read(i);
        std::vector<glm::vec4> px(f.size() / 4);
        std::memcpy(px.data(), f.data(), f.size() * sizeof(float));
        return px;
    }
};

}  // namespace

struct GlRenderer::Impl {
    const Frame* frame;
    // The grass program twice: writing gl_FragDepth (depth offset on) or not,
    // so that a scene without occluders keeps early depth rejection.
    GLuint grassProgram = 0, grassDepthProgram = 0, lambertProgram = 0, casterProgram = 0;
    GLuint captureProgram = 0, captureDepthProgram = 0;  // built on the first renderCapture
    GLuint compositeProgram = 0, emptyVao = 0;           // fractional coverage's composite
    std::vector<GLuint> textures;                        // in kGrassTextures order, less the shadow map
    GpuMesh proxy, soil;
    std::vector<GpuMesh> occluders;
    // The sun's shadow map: an R32F target of frame.shadow.size, or a 1 x 1
    // texture holding 1 (no shadows); drawn by drawShadowMap.
    std::unique_ptr<Target> shadowTarget;
    GLuint noShadow = 0;
    double shadowMilliseconds = 0;
    GLuint shadowTexture() const { return shadowTarget ? shadowTarget->colors[0] : noShadow; }

    void drawShadowMap() {
        const Frame& f = *frame;
        if (!f.effects.shadows || f.shadow.casterCount == 0) {
            shadowTarget.reset();
            shadowMilliseconds = 0;
            return;
        }
        const int n = f.shadow.size;
        auto t0 = std::chrono::steady_clock::now();
        if (!shadowTarget || shadowSize != n) {
            shadowTarget.reset();
            shadowTarget = std::make_unique<Target>(n, n, 1, GL_R32F);
            shadowSize = n;
        }
        glBindFramebuffer(GL_FRAMEBUFFER, shadowTarget->fbo);
        glViewport(0, 0, n, n);
        glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glUseProgram(casterProgram);
        glProgramUniformMatrix4fv(casterProgram, loc(casterProgram, "u_sunViewProj"), 1, GL_FALSE,
                                  glm::value_ptr(f.shadow.viewProj));
        // Occluders, then the soil: the oracle's order.
        for (const GpuMesh& o : occluders) {
            glBindVertexArray(o.vao);
            glDrawElements(GL_TRIANGLES, o.count, GL_UNSIGNED_INT, nullptr);
        }
        if (f.shadow.terrainCasts) {
            glBindVertexArray(soil.vao);
            glDrawElements(GL_TRIANGLES, soil.count, GL_UNSIGNED_INT, nullptr);
        }
        glFinish();
        shadowMilliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    int shadowSize = 0;
    std::unique_ptr<Target> target;  // kept between frames (the viewer)
    int targetW = 0, targetH = 0;

    // One pass into `into`; with `capture`, the grass through the capture
    // program (grass_capture.frag), whose inputs go to attachments 1-4,
    // cleared to zero and written by the grass alone.
    void drawPass(const PassUniforms& u, int W, int H, Target& into, bool capture = false) {
        const Frame& f = *frame;
        glBindFramebuffer(GL_FRAMEBUFFER, into.fbo);
        glViewport(0, 0, W, H);
        glClearColor(f.background.x, f.background.y, f.background.z, 0.0f);  // the oracle's: alpha 0
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        const GLenum all[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                              GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4};
        const GLenum colorOnly[] = {GL_COLOR_ATTACHMENT0, GL_NONE, GL_NONE, GL_NONE, GL_NONE};
        if (capture) {
            const float zero[4] = {0, 0, 0, 0};
            for (int i = 1; i < 5; ++i) glClearBufferfv(GL_COLOR, i, zero);
            glDrawBuffers(5, colorOnly);
        }
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        // Occluders, then the grass proxy: the oracle's order.
        glUseProgram(lambertProgram);
        // Units: 0 the shadow map, 1-2 the view set, 3 the depth maps (the grass's textures).
        const GLuint lp = lambertProgram;
        const std::pair<const char*, int> lambertSamplers[] = {
            {"u_viewTopology", 0}, {"u_viewPoints", 1}, {"u_depthMaps", 11}};
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, shadowTexture());
        glProgramUniform1i(lp, loc(lp, "u_shadowMap"), 0);
        for (int k = 0; k < 3; ++k) {
            glActiveTexture(GL_TEXTURE1 + k);
            glBindTexture(k == 2 ? GL_TEXTURE_3D : GL_TEXTURE_2D, textures[lambertSamplers[k].second]);
            glProgramUniform1i(lp, loc(lp, lambertSamplers[k].first), 1 + k);
        }
        for (std::size_t i = 0; i < occluders.size(); ++i) {
            setLambertUniforms(lambertProgram, u.occluders[i]);
            glBindVertexArray(occluders[i].vao);
            glDrawElements(GL_TRIANGLES, occluders[i].count, GL_UNSIGNED_INT, nullptr);
        }
        const GLuint grass = capture ? (u.grass.depthOffset ? captureDepthProgram : captureProgram)
                                     : (u.grass.depthOffset ? grassDepthProgram : grassProgram);
        if (capture) glDrawBuffers(5, all);
        // With fractional coverage this is its pass 1 (docs/design.md §1.4).
        GrassUniforms first = u.grass;
        if (f.effects.fractionalCoverage) first.coveragePass = 1;
        setGrassUniforms(grass, first);
        glUseProgram(grass);
        bindGrassTextures(grass);
        glBindVertexArray(proxy.vao);
        glDrawElements(GL_TRIANGLES, proxy.count, GL_UNSIGNED_INT, nullptr);
    }

    // Fractional coverage's pass 2: the partial grass into attachment 1 of
    // `into` over pass 1's depth, then each pixel composited over pass 1's
    // (attachment 0) into `out` (coverage.frag, the oracle's order).
    void drawPartialAndComposite(const PassUniforms& u, int W, int H, Target& into, Target& out) {
        GrassUniforms second = u.grass;
        second.coveragePass = 2;
        glBindFramebuffer(GL_FRAMEBUFFER, into.fbo);
        // Draw buffer 0 is attachment 1 from here: the clear names the
        // draw buffer, so it comes after (every pass starts from zero).
        const GLenum partialOnly[] = {GL_COLOR_ATTACHMENT1}, firstOnly[] = {GL_COLOR_ATTACHMENT0};
        glDrawBuffers(1, partialOnly);
        const float zero[4] = {0, 0, 0, 0};
        glClearBufferfv(GL_COLOR, 0, zero);
        const GLuint grass = second.depthOffset ? grassDepthProgram : grassProgram;
        setGrassUniforms(grass, second);
        glUseProgram(grass);
        bindGrassTextures(grass);
        drawPartialTriangles();
        glDrawBuffers(1, firstOnly);
        glBindFramebuffer(GL_FRAMEBUFFER, out.fbo);
        glViewport(0, 0, W, H);
        glDisable(GL_DEPTH_TEST);
        glUseProgram(compositeProgram);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, into.colors[1]);
        glProgramUniform1i(compositeProgram, loc(compositeProgram, "u_partial"), 0);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, into.colors[0]);
        glProgramUniform1i(compositeProgram, loc(compositeProgram, "u_behind"), 1);
        glBindVertexArray(emptyVao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glEnable(GL_DEPTH_TEST);
    }
    std::unique_ptr<Target> composite;  // fractional coverage's output, kept like `target`

    // Fractional coverage's pass 2 draws the proxy's triangles that may hold
    // a partial fragment (Frame::partialPass; unset: all of them), stored
    // after the proxy's own indices in its element buffer (again after each
    // change of the camera: the viewer).
    GLsizei partialFirst = 0, partialCount = 0;
    void uploadPartialPass(const Frame& f) {
        partialFirst = 0;
        partialCount = proxy.count;
        const PartialPass* only = partialPassFor(f, f.grass);
        if (!only) return;
        std::vector<std::uint32_t> all = f.geometry.proxy.indices;
        all.insert(all.end(), only->indices.begin(), only->indices.end());
        glBindVertexArray(proxy.vao);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(all.size() * 4), all.data(), GL_DYNAMIC_DRAW);
        glBindVertexArray(0);
        partialFirst = proxy.count;
        partialCount = GLsizei(only->indices.size());
    }
    void drawPartialTriangles() {
        glBindVertexArray(proxy.vao);
        glDrawElements(GL_TRIANGLES, partialCount, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(std::uintptr_t(partialFirst) * 4));
    }

    void bindGrassTextures(GLuint prog) {
        for (int i = 0; i <= kShadowUnit; ++i) {
            glActiveTexture(GL_TEXTURE0 + i);
            glBindTexture(kGrassTextures[i].target, i == kShadowUnit ? shadowTexture() : textures[i]);
            glProgramUniform1i(prog, loc(prog, kGrassTextures[i].uniform), i);
        }
    }
};

GlRenderer::GlRenderer(const Frame& f, const std::vector<ReplayTexture>* given)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.frame = &f;
    m.grassProgram = buildProgram(programStages(Program::Grass));
    m.grassDepthProgram = buildProgram(programStages(Program::Grass), "#define TURF_WRITES_DEPTH 1\n");
    m.lambertProgram = buildProgram(programStages(Program::Lambert));
    m.casterProgram = buildProgram(programStages(Program::ShadowCaster));
    const std::vector<ReplayTexture> own = given ? std::vector<ReplayTexture>{} : grassTextures(f);
    const std::vector<ReplayTexture>& list = given ? *given : own;
    // The replay's list (or a kit's) and the unit list must agree, texture
    // for texture: its name, its target, and every one of them.
    if (list.size() != std::size_t(kSamplerCount))
        throw std::runtime_error("the grass needs " + std::to_string(kSamplerCount) +
                                 " textures (TURF_GRASS_TEXTURES), not " + std::to_string(list.size()));
    for (const ReplayTexture& t : list) {
        const GrassTextureUnit& unit = kGrassTextures[m.textures.size()];
        if (t.sampler != unit.uniform || t.spec.target != unit.target)
            throw std::runtime_error("grass texture " + std::to_string(m.textures.size()) + " is " +
                                     t.sampler + "; TURF_GRASS_TEXTURES has " + unit.uniform +
                                     " there, of its target");
        m.textures.push_back(uploadTexture(t.spec));
    }
    const float one = 1.0f;
    m.noShadow = texture(GL_TEXTURE_2D, GL_R32F, GL_RED, GL_FLOAT, 1, 1, 1, &one);
    m.proxy = upload(f.geometry.proxy, MeshKind::Grass);
    m.soil = upload(f.geometry.soil, MeshKind::Soil);
    for (const Mesh& o : f.geometry.occluders) m.occluders.push_back(upload(o, MeshKind::Occluder));
    updateUniforms(f);
}

GlRenderer::~GlRenderer() {
    Impl& m = *impl_;
    glDeleteTextures(GLsizei(m.textures.size()), m.textures.data());
    glDeleteTextures(1, &m.noShadow);
    m.shadowTarget.reset();
    release(m.proxy);
    release(m.soil);
    for (auto& o : m.occluders) release(o);
    glDeleteProgram(m.grassProgram);
    glDeleteProgram(m.grassDepthProgram);
    m.target.reset();
    glDeleteProgram(m.lambertProgram);
    glDeleteProgram(m.casterProgram);
    m.composite.reset();
    if (m.compositeProgram) glDeleteProgram(m.compositeProgram);
    if (m.emptyVao) glDeleteVertexArrays(1, &m.emptyVao);
    if (m.captureProgram) glDeleteProgram(m.captureProgram);
    if (m.captureDepthProgram) glDeleteProgram(m.captureDepthProgram);
}

std::vector<std::string> GlRenderer::grassUniformNames() {
    return {std::begin(kGrassUniformNames), std::end(kGrassUniformNames)};
}

std::vector<std::string> GlRenderer::activeGrassUniforms() const {
    std::vector<std::string> names;
    GLint n = 0;
    glGetProgramiv(impl_->grassDepthProgram, GL_ACTIVE_UNIFORMS, &n);
    for (GLint i = 0; i < n; ++i) {
        char name[256];
        GLsizei len = 0;
        GLint size = 0;
        GLenum type = 0;
        glGetActiveUniform(impl_->grassDepthProgram, GLuint(i), sizeof name, &len, &size, &type, name);
        if (std::string(name).rfind("u_grass.", 0) == 0) names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<float> GlRenderer::shadowMap() const {
    const Impl& m = *impl_;
    if (!m.shadowTarget) return {};
    std::vector<float> out(std::size_t(m.shadowSize) * m.shadowSize);
    glBindFramebuffer(GL_FRAMEBUFFER, m.shadowTarget->fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, m.shadowSize, m.shadowSize, GL_RED, GL_FLOAT, out.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return out;
}

void GlRenderer::updateUniforms(const Frame& f) {
    impl_->frame = &f;
    impl_->uploadPartialPass(f);
    setGrassUniforms(impl_->grassProgram, f.grass);
    setGrassUniforms(impl_->grassDepthProgram, f.grass);
}

GlImage GlRenderer::render(bool readBack, int windowWidth, int windowHeight) {
    Impl& m = *impl_;
    const Frame& f = *m.frame;
    const int W = f.scene.camera.width, H = f.scene.camera.height;
    const bool fractional = f.effects.fractionalCoverage;
    if (fractional &&
        !m.compositeProgram) {  // built on the first frame that needs it (the viewer toggles it)
        m.compositeProgram = buildProgram(programStages(Program::CoverageComposite));
        glGenVertexArrays(1, &m.emptyVao);
    }
    if (!m.target || m.targetW != W || m.targetH != H || bool(m.composite) != fractional) {
        m.target.reset();
        m.composite.reset();
        // With fractional coverage: pass 1 at attachment 0, pass 2 at 1,
        // their composite in a target of its own.
        m.target = std::make_unique<Target>(W, H, fractional ? 2 : 1);
        if (fractional) m.composite = std::make_unique<Target>(W, H, 1);
        m.targetW = W;
        m.targetH = H;
    }
    Target& target = *m.target;
    Target& output = fractional ? *m.composite : target;
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_MULTISAMPLE);
    auto t0 = std::chrono::steady_clock::now();
    m.drawShadowMap();
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    GlImage img;
    img.shadowMilliseconds = m.shadowMilliseconds;
    img.width = W;
    img.height = H;
    // Supersampling (scene/pixel_samples.h): a pass per sample, resolved on
    // the host by the oracle's own resolve; the depth is the nearest sample's.
    const int samples = f.scene.camera.samples;
    std::vector<glm::vec4> sum;
    for (int s = 0; s < samples; ++s) {
        const PassUniforms u = samplePass(f, s);
        auto tp = std::chrono::steady_clock::now();
        m.drawPass(u, W, H, target);
        if (fractional) m.drawPartialAndComposite(u, W, H, target, output);
        glFinish();
        ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tp).count();
        if (!readBack) continue;
        std::vector<glm::vec4> color = output.readColor(0, W, H);
        std::vector<float> depth(std::size_t(W) * H);
        glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
        glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
        if (s == 0) {
            img.depth = std::move(depth);
        } else {
            for (std::size_t i = 0; i < depth.size(); ++i) img.depth[i] = std::min(img.depth[i], depth[i]);
        }
        if (samples == 1) {
            img.color = std::move(color);
        } else {
            addSample(sum, color);
        }
    }
    if (readBack && samples > 1) {
        finishResolve(sum, samples);
        img.color = std::move(sum);
    }
    img.milliseconds = ms;
    if (windowWidth > 0) {
        // To the window, sRGB-encoded by the blit (GL_FRAMEBUFFER_SRGB).
        glBindFramebuffer(GL_READ_FRAMEBUFFER, output.fbo);
        glReadBuffer(GL_COLOR_ATTACHMENT0);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glEnable(GL_FRAMEBUFFER_SRGB);
        glBlitFramebuffer(0, 0, W, H, 0, 0, windowWidth, windowHeight, GL_COLOR_BUFFER_BIT, GL_LINEAR);
        glDisable(GL_FRAMEBUFFER_SRGB);
        // The frame's alpha is its coverage (0 on the background): the
        // window's is 1, so that no compositor shows the desktop through it.
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
        glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    return img;
}

GlCapture GlRenderer::renderCapture(CapturedPass pass) {
    Impl& m = *impl_;
    const Frame& f = *m.frame;
    if (f.scene.camera.samples != 1)
        throw std::runtime_error("the GL capture takes one sample per pixel (camera.samples is " +
                                 std::to_string(f.scene.camera.samples) + ")");
    if (pass == CapturedPass::Partial && !f.effects.fractionalCoverage)
        throw std::runtime_error(
            "the GL capture of pass 2 needs fractional coverage (the frame draws one pass)");
    if (!m.captureProgram) {
        m.captureProgram = buildProgram(programStages(Program::GrassCapture));
        m.captureDepthProgram =
            buildProgram(programStages(Program::GrassCapture), "#define TURF_WRITES_DEPTH 1\n");
    }
    const int W = f.scene.camera.width, H = f.scene.camera.height;
    Target target(W, H, 5);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_MULTISAMPLE);
    m.drawShadowMap();
    const PassUniforms u = samplePass(f, 0);
    m.drawPass(u, W, H, target, true);
    if (pass == CapturedPass::Partial) {
        // Pass 2 over pass 1's depth, its colour and inputs alone: every
        // attachment cleared, the depth kept (drawPartialAndComposite's state).
        const float zero[4] = {0, 0, 0, 0};
        for (int i = 0; i < 5; ++i) glClearBufferfv(GL_COLOR, i, zero);
        GrassUniforms second = u.grass;
        second.coveragePass = 2;
        const GLuint grass = second.depthOffset ? m.captureDepthProgram : m.captureProgram;
        setGrassUniforms(grass, second);
        glUseProgram(grass);
        m.bindGrassTextures(grass);
        m.drawPartialTriangles();
    }
    glFinish();
    GlCapture c;
    c.width = W;
    c.height = H;
    glGetIntegerv(GL_SUBPIXEL_BITS, &c.subpixelBits);
    c.color = target.readColor(0, W, H);
    const std::size_t N = std::size_t(W) * H;
    c.depth.assign(N, 0.0f);
    glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
    glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, c.depth.data());
    c.inputs.assign(N * shader::kCaptureFloats, 0.0f);
    c.grass.assign(N, 0);
    for (int t = 0; t < 4; ++t) {
        const std::vector<float> plane = target.read(1 + t);
        for (std::size_t i = 0; i < N; ++i)
            for (int k = 0; k < 4; ++k)
                c.inputs[i * shader::kCaptureFloats + std::size_t(4 * t + k)] = plane[i * 4 + std::size_t(k)];
    }
    for (std::size_t i = 0; i < N; ++i) {
        c.grass[i] = c.inputs[i * shader::kCaptureFloats + 14] == 1.0f;  // t3.z, the grass mark
        c.inputs[i * shader::kCaptureFloats + 14] = 0.0f;                // the layout's spare float
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    return c;
}

}  // namespace turf::gpu
