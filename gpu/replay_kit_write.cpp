// Writing a replay kit (turf's side; turf-replay only reads one).
#include <bit>
#include <cstdio>
#include <fstream>

#include "base/error.h"
#include "base/files.h"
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

const char* kReadme = R"(# A turf replay kit

Fragment replay (turf's docs/design.md §4.1) as plain files: the grass
fragment stage of one scene, with the inputs the CPU oracle captured for each
grass fragment and the oracle's outputs. Run it on any machine with an
OpenGL 4.5 driver reachable through EGL (a GPU server needs no display):

    ./turf-replay            # or: turf-replay KIT [--gl-device N]

It needs only the C library and libEGL.so.1 at run time. It writes the GPU's
outputs into gpu/ and prints one line: how many fragments differ from the
oracle's bits. Back where turf is installed, `turf parity --compare KIT`
turns them into the ULP heat-map and summary.json.

All binary files are little-endian, tightly packed, bottom row first.

| file | what |
|---|---|
| kit.json | the format ("turf-replay-kit", version 1), the grid, the frame, the program's files, every texture (sampler, unit = index, GL target and formats by name, size, bytes, file) and every uniform (name, GLSL type, the components' bits as hex) |
| shaders/replay.vert, replay.frag | the complete stage sources, exactly as turf gives them to its own driver |
| textures/NN-SAMPLER.bin | texture unit NN: the BTF (view and light sets, mean, eigen-textures, weights, depth and sky maps), the oracle's shadow map, and u_inputs (the captured inputs: 4 RGBA32F layers over the grid) |
| pixels.u32 | for fragment k (grid pixel k, row-major from the bottom row), the frame pixel y * width + x it came from |
| oracle/color.f32, oracle/depth_keep.f32 | the oracle's outputs over the grid, RGBA32F: colour; (depth, keep, 0, 1) |
| steps (in kit.json), shaders/replay_steps.frag, textures/steps-u_inputs.bin, oracle/steps.f32 | the replay of every step on every `stride`-th fragment: its own grid of inputs, and `values` floats per fragment (the intermediates TURF_GRASS_STEP_VALUES lists in turf's shaders/grass_steps.glsl, in that order) |
| oracle/steps_allowance.u16 | for each of the steps' `fragments` and each value, two little-endian uint16: how many ULP below and above the oracle's value GLSL's precision rules allow (turf's raster/interval_grass.h); 65535 on a side: no bound there (on both: NaN allowed too); 65534 on both sides: no verdict for that value (a bound too far to count in 16 bits), on every value: none for the fragment |
| gpu/ | written by turf-replay: the same files from the GPU (color.f32, depth_keep.f32, steps.f32), and run.json (renderer, context, time, the count of differing fragments) |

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
        for (const ReplayUniform& u : kit.job.uniforms) {
            nlohmann::json bits = nlohmann::json::array(), values = nlohmann::json::array();
            const bool ints = u.type == "int" || u.type == "ivec4";
            for (std::uint32_t b : u.bits) {
                bits.push_back(hexBits(b));
                if (ints)
                    values.push_back(std::bit_cast<std::int32_t>(b));
                else
                    values.push_back(double(std::bit_cast<float>(b)));
            }
            // "values" is for people (NaN would print as null); the runner reads "bits".
            uniforms.push_back({{"name", u.name}, {"type", u.type}, {"bits", bits}, {"values", values}});
        }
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
