#include "gpu/replay_frame.h"

#include <bit>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/type_ptr.hpp>

#include "gpu/gl_program.h"
#include "gpu/replay_kit.h"

namespace turf::gpu {

static_assert(kKitStepValues == shader::kGrassStepValues, "gpu/replay_kit.h: kKitStepValues");

namespace {

template <class T>
ReplayTexture texture(const char* sampler, GLenum target, GLenum internal, GLenum format, GLenum type, int w,
                      int h, int d, const std::vector<T>& data) {
    ReplayTexture t{
        sampler, {target, internal, format, type, w, h, d, data.data(), data.size() * sizeof(T)}, {}};
    return t;
}

ReplayTexture owned(const char* sampler, GLenum target, GLenum internal, GLenum format, int w, int h, int d,
                    const void* data, std::size_t bytes) {
    auto storage = std::make_shared<std::vector<std::uint8_t>>(bytes);
    std::memcpy(storage->data(), data, bytes);
    return {sampler, {target, internal, format, GL_FLOAT, w, h, d, storage->data(), bytes}, storage};
}

ReplayUniform uniform(const char* name, const char* type, const float* v, int n) {
    ReplayUniform u{name, type, std::vector<std::uint32_t>(std::size_t(n))};
    for (int i = 0; i < n; ++i) u.bits[std::size_t(i)] = std::bit_cast<std::uint32_t>(v[i]);
    return u;
}
ReplayUniform uniform(const char* name, const char* type, const int* v, int n) {
    ReplayUniform u{name, type, std::vector<std::uint32_t>(std::size_t(n))};
    for (int i = 0; i < n; ++i) u.bits[std::size_t(i)] = std::bit_cast<std::uint32_t>(v[i]);
    return u;
}
ReplayUniform field(const char* name, const char* type, const glm::mat4& v) {
    return uniform(name, type, glm::value_ptr(v), 16);
}
ReplayUniform field(const char* name, const char* type, const glm::vec3& v) {
    return uniform(name, type, glm::value_ptr(v), 3);
}
ReplayUniform field(const char* name, const char* type, const glm::ivec4& v) {
    return uniform(name, type, glm::value_ptr(v), 4);
}
ReplayUniform field(const char* name, const char* type, float v) {
    return uniform(name, type, &v, 1);
}
ReplayUniform field(const char* name, const char* type, int v) {
    return uniform(name, type, &v, 1);
}

}  // namespace

std::vector<ReplayTexture> grassTextures(const Frame& f) {
    const BtfTextures& t = f.btf;
    std::vector<ReplayTexture> v = {
        texture("u_textures.viewTopology", GL_TEXTURE_2D, GL_RGBA32I, GL_RGBA_INTEGER, GL_INT, t.views.width,
                t.views.topologyRows, 1, t.views.topology),
        texture("u_textures.viewPoints", GL_TEXTURE_2D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.views.width,
                t.views.pointRows, 1, t.views.points),
        texture("u_textures.lightTopology", GL_TEXTURE_2D, GL_RGBA32I, GL_RGBA_INTEGER, GL_INT,
                t.lights.width, t.lights.topologyRows, 1, t.lights.topology),
        texture("u_textures.lightPoints", GL_TEXTURE_2D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.lights.width,
                t.lights.pointRows, 1, t.lights.points),
        texture("u_textures.mean", GL_TEXTURE_2D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.atlasWidth, t.height, 1,
                t.mean)};
    // The tile's textures are atlases of the pyramid's levels (t.atlasWidth wide).
    const char* eigen[3] = {"u_textures.eigenY", "u_textures.eigenCb", "u_textures.eigenCr"};
    const char* weights[3] = {"u_textures.weightsY", "u_textures.weightsCb", "u_textures.weightsCr"};
    for (int c = 0; c < 3; ++c)
        v.push_back(texture(eigen[c], GL_TEXTURE_3D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.atlasWidth, t.height,
                            t.groups[c], t.eigen[c]));
    for (int c = 0; c < 3; ++c)
        v.push_back(texture(weights[c], GL_TEXTURE_2D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.groups[c],
                            t.numImages, 1, t.weights[c]));
    v.push_back(texture("u_textures.depthMaps", GL_TEXTURE_3D, GL_RG32F, GL_RG, GL_FLOAT, t.atlasWidth,
                        t.height, t.numViews, t.depth));
    v.push_back(texture("u_textures.skyMaps", GL_TEXTURE_3D, GL_RGBA32F, GL_RGBA, GL_FLOAT, t.atlasWidth,
                        t.height, t.numViews, t.sky));
    v.push_back(texture("u_textures.depthShares", GL_TEXTURE_2D, GL_RG32F, GL_RG, GL_FLOAT,
                        t.depthShareKnots - 1, t.numViews, 1, t.depthShareTexels));
    return v;
}

std::vector<ReplayUniform> grassUniforms(const GrassUniforms& u) {
    std::vector<ReplayUniform> v;
#define TURF_GRASS_UNIFORM(type, name) v.push_back(field("u_grass." #name, #type, u.name));
    TURF_GRASS_PARAMS(TURF_GRASS_UNIFORM)
#undef TURF_GRASS_UNIFORM
    return v;
}

std::vector<ReplayUniform> lambertUniforms(const LambertUniforms& u) {
    std::vector<ReplayUniform> v;
#define TURF_LAMBERT_UNIFORM(type, name) v.push_back(field("u_lambert." #name, #type, u.name));
    TURF_LAMBERT_PARAMS(TURF_LAMBERT_UNIFORM)
#undef TURF_LAMBERT_UNIFORM
    return v;
}

namespace {

// One field back from its uniform's bits: the same name, the same type.
template <class T>
void fieldFrom(const std::vector<ReplayUniform>& v, const std::string& name, const char* type, T& out) {
    for (const ReplayUniform& u : v) {
        if (u.name != name) continue;
        if (u.type != type || u.bits.size() * 4 != sizeof(T))
            throw std::invalid_argument(name + " is a " + u.type + ", not a " + type);
        std::memcpy(static_cast<void*>(&out), u.bits.data(), sizeof(T));
        return;
    }
    throw std::invalid_argument(name + " is missing");
}

}  // namespace

GrassUniforms grassUniformsFrom(const std::vector<ReplayUniform>& v) {
    GrassUniforms u{};
#define TURF_GRASS_FROM(type, name) fieldFrom(v, "u_grass." #name, #type, u.name);
    TURF_GRASS_PARAMS(TURF_GRASS_FROM)
#undef TURF_GRASS_FROM
    return u;
}

LambertUniforms lambertUniformsFrom(const std::vector<ReplayUniform>& v) {
    LambertUniforms u{};
#define TURF_LAMBERT_FROM(type, name) fieldFrom(v, "u_lambert." #name, #type, u.name);
    TURF_LAMBERT_PARAMS(TURF_LAMBERT_FROM)
#undef TURF_LAMBERT_FROM
    return u;
}

ReplayJob makeReplayJob(const Frame& frame, const GrassUniforms& uniforms, const std::vector<float>& inputs,
                        int W, int H, const std::vector<float>& shadowMap, int shadowSize, bool steps) {
    const std::size_t N = std::size_t(W) * H;
    if (inputs.size() != N * shader::kCaptureFloats)
        throw std::runtime_error("replay: the inputs are not 16 floats per pixel of the grid");
    if (shadowMap.size() != std::size_t(shadowSize) * shadowSize || shadowSize < 1)
        throw std::runtime_error("replay: the shadow map is not size x size floats");
    ReplayJob job;
    const std::vector<ShaderStage> stages =
        programStages(steps ? Program::GrassReplaySteps : Program::GrassReplay);
    job.vertexSource = stageSource(stages[0]);
    job.fragmentSource = stageSource(stages[1]);
    job.textures = grassTextures(frame);
    // The oracle's shadow map: replay compares the fragment stage alone, so
    // the casters' rasterization must not enter it.
    job.textures.push_back(owned("u_textures.shadowMap", GL_TEXTURE_2D, GL_R32F, GL_RED, shadowSize,
                                 shadowSize, 1, shadowMap.data(), shadowMap.size() * 4));
    // The capture's four texels as the four layers of one RGBA32F array
    // texture (replay.frag reads them back).
    std::vector<glm::vec4> planes(N * 4);
    for (std::size_t i = 0; i < N; ++i) {
        const shader::GrassCapture c = shader::captureFromFloats(&inputs[i * shader::kCaptureFloats]);
        planes[i] = c.t0;
        planes[N + i] = c.t1;
        planes[2 * N + i] = c.t2;
        planes[3 * N + i] = c.t3;
    }
    job.textures.push_back(owned("u_inputs", GL_TEXTURE_2D_ARRAY, GL_RGBA32F, GL_RGBA, W, H, 4, planes.data(),
                                 planes.size() * sizeof(glm::vec4)));
    job.uniforms = grassUniforms(uniforms);
    job.width = W;
    job.height = H;
    job.outputs = 2;
    if (steps) {
        job.outputs = 1;
        job.storageFloats = shader::kGrassStepValues;
        job.uniforms.push_back(field("u_gridWidth", "int", W));
    }
    return job;
}

}  // namespace turf::gpu
