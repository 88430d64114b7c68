// Writing a replay kit (turf's side; turf-replay only reads one).
#include <bit>
#include <cstdio>
#include <fstream>

#include "base/error.h"
#include "base/files.h"
#include "gpu/replay_frame.h"
#include "gpu/replay_kit.h"

namespace turf::gpu {

namespace fs = std::filesystem;

namespace {

const char* glName(GLenum v) {
    switch (v) {
        case GL_TEXTURE_2D:
            return "GL_TEXTURE_2D";
        case GL_TEXTURE_3D:
            return "GL_TEXTURE_3D";
        case GL_TEXTURE_2D_ARRAY:
            return "GL_TEXTURE_2D_ARRAY";
        case GL_RGBA32F:
            return "GL_RGBA32F";
        case GL_RG32F:
            return "GL_RG32F";
        case GL_R32F:
            return "GL_R32F";
        case GL_RGBA32I:
            return "GL_RGBA32I";
        case GL_RGBA:
            return "GL_RGBA";
        case GL_RG:
            return "GL_RG";
        case GL_RED:
            return "GL_RED";
        case GL_RGBA_INTEGER:
            return "GL_RGBA_INTEGER";
        case GL_FLOAT:
            return "GL_FLOAT";
        case GL_INT:
            return "GL_INT";
    }
    throw std::logic_error("replay kit: a GL enum the kit format does not name");
}

std::string hexBits(std::uint32_t b) {
    char s[16];
    std::snprintf(s, sizeof s, "0x%08x", b);
    return s;
}

void writeBytes(const fs::path& p, const void* data, std::size_t bytes) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f.write(static_cast<const char*>(data), std::streamsize(bytes));
    if (!f.flush()) throw InputError(p.string(), "write", "cannot be written (disk full?)");
}

// A uniform list as kit.json holds it: "bits" for the runner, "values" for
// people (NaN would print as null).
nlohmann::json uniformsJson(const std::vector<ReplayUniform>& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const ReplayUniform& u : list) {
        nlohmann::json bits = nlohmann::json::array(), values = nlohmann::json::array();
        const bool ints = u.type == "int" || u.type == "ivec4";
        for (std::uint32_t b : u.bits) {
            bits.push_back(hexBits(b));
            if (ints)
                values.push_back(std::bit_cast<std::int32_t>(b));
            else
                values.push_back(double(std::bit_cast<float>(b)));
        }
        out.push_back({{"name", u.name}, {"type", u.type}, {"bits", bits}, {"values", values}});
    }
    return out;
}

template <class T>
void appendBytes(std::vector<std::uint8_t>& out, const std::vector<T>& v) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(v.data());
    out.insert(out.end(), b, b + v.size() * sizeof(T));
}

// A mesh as one file: its arrays in kMeshArrays order, each of `vertices`
// entries or none, then the indices.
nlohmann::json writeMesh(const fs::path& tmp, const std::string& file, const Mesh& m) {
    std::vector<std::uint8_t> bytes;
    nlohmann::json arrays = nlohmann::json::object();
    const auto add = [&](const char* name, const auto& v) {
        arrays[name] = v.size();
        appendBytes(bytes, v);
    };
    add("positions", m.positions);
    add("normals", m.normals);
    add("tangents", m.tangents);
    add("uvs", m.uvs);
    add("curvatures", m.curvatures);
    add("soil_normals", m.soilNormals);
    add("soil_tangents", m.soilTangents);
    add("soil_heights", m.soilHeights);
    appendBytes(bytes, m.indices);
    writeBytes(tmp / file, bytes.data(), bytes.size());
    return {{"file", file}, {"arrays", arrays}, {"indices", m.indices.size()}, {"bytes", bytes.size()}};
}

std::vector<std::string> floatBits(const float* v, int n) {
    std::vector<std::string> out;
    for (int i = 0; i < n; ++i) out.push_back(hexBits(std::bit_cast<std::uint32_t>(v[i])));
    return out;
}

// kit.json's "pipeline": the whole frame the runner draws with turf's GL
// renderer (docs/parity.md), its meshes in pipeline/.
nlohmann::json writePipeline(const fs::path& tmp, const ReplayKit& kit) {
    const Frame& f = kit.pipeline;
    fs::create_directories(tmp / "pipeline");
    writeBytes(tmp / "pipeline" / "scene.json", kit.sceneJson.data(), kit.sceneJson.size());
    nlohmann::json occluders = nlohmann::json::array();
    for (std::size_t i = 0; i < f.geometry.occluders.size(); ++i)
        occluders.push_back({{"mesh", writeMesh(tmp, "pipeline/occluder-" + std::to_string(i) + ".mesh",
                                                f.geometry.occluders[i])},
                             {"uniforms", uniformsJson(lambertUniforms(f.occluders[i]))}});
    return {{"width", f.scene.camera.width},
            {"height", f.scene.camera.height},
            {"coverage", f.effects.fractionalCoverage ? "fractional" : "discard"},
            {"background", floatBits(&f.background.x, 3)},
            {"shadow",
             {{"on", f.effects.shadows},
              {"size", f.shadow.size},
              {"view_proj", floatBits(&f.shadow.viewProj[0][0], 16)},
              {"texel_meters", floatBits(&f.shadow.texelMeters, 1)},
              {"terrain_casts", f.shadow.terrainCasts},
              {"casters", f.shadow.casterCount}}},
            {"proxy", writeMesh(tmp, "pipeline/proxy.mesh", f.geometry.proxy)},
            {"soil", writeMesh(tmp, "pipeline/soil.mesh", f.geometry.soil)},
            {"grass_uniforms", uniformsJson(grassUniforms(f.grass))},
            {"occluders", occluders},
            {"scene", "pipeline/scene.json"},
            {"scene_base", kit.sceneBase}};
}

const char* kReadme = R"(# A turf replay kit

Fragment replay (turf's docs/design.md §4.1) as plain files: the grass
fragment stage of one scene, with the inputs the CPU oracle captured for each
grass fragment and the oracle's outputs. Run it on any machine with an
OpenGL 4.5 driver reachable through EGL (a GPU server needs no display):

    ./turf-replay            # or: turf-replay KIT [--gl-device N]

It needs only the C library and libEGL.so.1 at run time. It writes the GPU's
outputs into gpu/ and prints one line: how many fragments differ from the
oracle's bits. It also draws the whole frame and captures the grass inputs
its own rasterizer interpolated. Back where turf is installed,
`turf parity --compare KIT` turns them into report.md, summary.json and the
heat-maps: replay, and a verdict for every pixel of the whole frame.

All binary files are little-endian, tightly packed, bottom row first.

| file | what |
|---|---|
| kit.json | the format ("turf-replay-kit" and its version), the grid, the frame, the program's files, every texture (sampler, unit = index, GL target and formats by name, size, bytes, file) and every uniform (name, GLSL type, the components' bits as hex) |
| shaders/replay.vert, replay.frag | the complete stage sources, exactly as turf gives them to its own driver |
| textures/NN-SAMPLER.bin | texture unit NN: the BTF (view and light sets, mean, eigen-textures, weights, depth and sky maps, the depth maps' share table), the oracle's shadow map, and u_inputs (the captured inputs: 4 RGBA32F layers over the grid) |
| pixels.u32 | for fragment k (grid pixel k, row-major from the bottom row), the frame pixel y * width + x it came from |
| oracle/color.f32, oracle/depth_keep.f32 | the oracle's outputs over the grid, RGBA32F: colour; (depth, keep, 0, 1) |
| pass2 (in kit.json), oracle/pass2_color.f32, oracle/pass2_depth_keep.f32 | fractional coverage only: the same program and inputs with pass 2's uniforms (`u_grass.coveragePass` 2), and the oracle's outputs of it; the GPU's go to gpu/pass2_*.f32 |
| steps (in kit.json), shaders/replay_steps.frag, textures/steps-u_inputs.bin, oracle/steps.f32 | the replay of every step on every `stride`-th fragment: its own grid of inputs, and `values` floats per fragment (the intermediates TURF_GRASS_STEP_VALUES lists in turf's shaders/grass_steps.glsl, in that order) |
| oracle/steps_allowance.u16 | for each of the steps' `fragments` and each value, two little-endian uint16: how many ULP below and above the oracle's value GLSL's precision rules allow (turf's raster/interval_grass.h); 65535 on a side: no bound there (on both: NaN allowed too); 65534 on both sides: no verdict for that value (a bound too far to count in 16 bits), on every value: none for the fragment |
| pipeline (in kit.json), pipeline/*.mesh, pipeline/scene.json | the whole frame, which turf-replay draws with turf's own GL renderer (the shaders compiled into it): the frame's size, background, the sun's shadow projection, the grass and each occluder's uniforms (bits as hex), and each mesh as one file (its arrays in the order `arrays` lists, each of the vertex count or empty, then uint32 indices); scene.json is the scene, for `turf parity --compare` to prepare the oracle's frame again |
| gpu/ | written by turf-replay: the same files from the GPU (color.f32, depth_keep.f32, steps.f32), and run.json (renderer, context, time, the count of differing fragments) |
| gpu/pipeline/ | the GPU's whole frame: render_color.f32 (RGBA32F) and render_depth.f32, the capture pass (capture_color.f32, capture_depth.f32, capture_inputs.f32: 16 floats per pixel in turf's capture layout, capture_grass.u8: 1 where grass won the pixel), with fractional coverage ("coverage" in the pipeline) that of pass 1 and pass 2's alone over its depth as partial_color.f32, partial_depth.f32, partial_inputs.f32 and partial_grass.u8, shadow_map.f32, and pipeline.json (GL_SUBPIXEL_BITS, time) |

Grid pixels past the kit's `fragments` hold no fragment; they are shaded and ignored.
)";

}  // namespace

void writeReplayKit(const fs::path& dir, const ReplayKit& kit, const fs::path& runner) {
    // An earlier kit is replaced whole; anything else is left alone.
    const auto isKit = [&] {
        try {
            std::ifstream f(dir / "kit.json");
            return fs::is_directory(dir) && f && nlohmann::json::parse(f).value("format", "") == kKitFormat;
        } catch (const std::exception&) {
            return false;
        }
    };
    if (fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir)) && !isKit())
        throw InputError(dir.string(), "--kit", "exists and is not a replay kit; not replacing it");
    if (!fs::exists(runner))
        throw InputError(runner.string(), "turf-replay",
                         "the runner is missing beside turf (build it: ninja turf-replay)");
    const fs::path tmp = temporarySibling(dir);
    try {
        fs::create_directories(tmp / "shaders");
        fs::create_directories(tmp / "textures");
        fs::create_directories(tmp / "oracle");
        writeBytes(tmp / "shaders" / "replay.vert", kit.job.vertexSource.data(), kit.job.vertexSource.size());
        writeBytes(tmp / "shaders" / "replay.frag", kit.job.fragmentSource.data(),
                   kit.job.fragmentSource.size());
        nlohmann::json textures = nlohmann::json::array(), uniforms = nlohmann::json::array();
        for (std::size_t i = 0; i < kit.job.textures.size(); ++i) {
            const ReplayTexture& t = kit.job.textures[i];
            char name[96];
            std::snprintf(name, sizeof name, "textures/%02zu-%s.bin", i, t.sampler.c_str());
            writeBytes(tmp / name, t.spec.data, t.spec.bytes);
            textures.push_back({{"unit", i},
                                {"sampler", t.sampler},
                                {"target", glName(t.spec.target)},
                                {"internal_format", glName(t.spec.internalFormat)},
                                {"format", glName(t.spec.format)},
                                {"type", glName(t.spec.type)},
                                {"width", t.spec.width},
                                {"height", t.spec.height},
                                {"depth", t.spec.depth},
                                {"bytes", t.spec.bytes},
                                {"file", name}});
        }
        uniforms = uniformsJson(kit.job.uniforms);
        nlohmann::json outputs = nlohmann::json::array();
        for (std::size_t i = 0; i < std::size(kKitOutputs); ++i) {
            const std::string f = std::string(kKitOutputs[i]) + ".f32";
            writeBytes(tmp / "oracle" / f, kit.oracle[i].data(), kit.oracle[i].size() * 4);
            outputs.push_back({{"attachment", i},
                               {"name", kKitOutputs[i]},
                               {"oracle", "oracle/" + f},
                               {"gpu", "gpu/" + f}});
        }
        writeBytes(tmp / "pixels.u32", kit.pixels.data(), kit.pixels.size() * 4);
        nlohmann::json steps;
        if (kit.hasSteps) {
            const ReplayJob& sj = kit.stepsJob;
            writeBytes(tmp / "shaders" / "replay_steps.frag", sj.fragmentSource.data(),
                       sj.fragmentSource.size());
            writeBytes(tmp / "textures" / "steps-u_inputs.bin", sj.textures.back().spec.data,
                       sj.textures.back().spec.bytes);
            writeBytes(tmp / "oracle" / "steps.f32", kit.oracleSteps.data(), kit.oracleSteps.size() * 4);
            writeBytes(tmp / "oracle" / "steps_allowance.u16", kit.stepAllowance.data(),
                       kit.stepAllowance.size() * 2);
            steps = {{"grid", {{"width", sj.width}, {"height", sj.height}}},
                     {"fragments", kit.stepFragments},
                     {"stride", kit.stepStride},
                     {"values", kit.stepValues},
                     {"fragment", "shaders/replay_steps.frag"},
                     {"inputs", "textures/steps-u_inputs.bin"},
                     {"oracle", "oracle/steps.f32"},
                     {"allowance", "oracle/steps_allowance.u16"},
                     {"gpu", "gpu/steps.f32"}};
        }
        nlohmann::json j = {
            {"format", kKitFormat},
            {"version", kKitVersion},
            {"about", kit.about},
            {"grid", {{"width", kit.job.width}, {"height", kit.job.height}}},
            {"fragments", kit.fragments},
            {"frame", {{"width", kit.frameWidth}, {"height", kit.frameHeight}}},
            {"program", {{"vertex", "shaders/replay.vert"}, {"fragment", "shaders/replay.frag"}}},
            {"textures", textures},
            {"uniforms", uniforms},
            {"outputs", outputs},
            {"pixels", "pixels.u32"}};
        if (kit.hasSteps) j["steps"] = steps;
        if (kit.hasPass2()) {
            nlohmann::json pass2Outputs = nlohmann::json::array();
            for (std::size_t i = 0; i < std::size(kKitOutputs); ++i) {
                const std::string f = "pass2_" + std::string(kKitOutputs[i]) + ".f32";
                writeBytes(tmp / "oracle" / f, kit.oraclePass2[i].data(), kit.oraclePass2[i].size() * 4);
                pass2Outputs.push_back({{"attachment", i},
                                        {"name", kKitOutputs[i]},
                                        {"oracle", "oracle/" + f},
                                        {"gpu", "gpu/" + f}});
            }
            j["pass2"] = {{"uniforms", uniformsJson(kit.pass2Uniforms)}, {"outputs", pass2Outputs}};
        }
        if (kit.hasPipeline) j["pipeline"] = writePipeline(tmp, kit);
        const std::string text = j.dump(1) + "\n";
        writeBytes(tmp / "kit.json", text.data(), text.size());
        writeBytes(tmp / "README.md", kReadme, std::char_traits<char>::length(kReadme));
        fs::copy_file(runner, tmp / "turf-replay", fs::copy_options::overwrite_existing);
        fs::permissions(tmp / "turf-replay", fs::perms::owner_all | fs::perms::group_read |
                                                 fs::perms::group_exec | fs::perms::others_read |
                                                 fs::perms::others_exec);
        commitPath(tmp, dir);
    } catch (...) {
        std::error_code ec;
        fs::remove_all(tmp, ec);
        throw;
    }
}

}  // namespace turf::gpu
