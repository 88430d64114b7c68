#include "gpu/replay_kit.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>

#include "base/ulp.h"
#include "gpu/replay_frame.h"

namespace turf::gpu {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little, "the kit's files are little-endian");

namespace {

struct GlName {
    GLenum value;
    const char* name;
};
// The GL enums a kit may name: the ones turf's textures use.
const GlName kGlNames[] = {{GL_TEXTURE_2D, "GL_TEXTURE_2D"},
                           {GL_TEXTURE_3D, "GL_TEXTURE_3D"},
                           {GL_TEXTURE_2D_ARRAY, "GL_TEXTURE_2D_ARRAY"},
                           {GL_RGBA32F, "GL_RGBA32F"},
                           {GL_RG32F, "GL_RG32F"},
                           {GL_R32F, "GL_R32F"},
                           {GL_RGBA32I, "GL_RGBA32I"},
                           {GL_RGBA, "GL_RGBA"},
                           {GL_RG, "GL_RG"},
                           {GL_RED, "GL_RED"},
                           {GL_RGBA_INTEGER, "GL_RGBA_INTEGER"},
                           {GL_FLOAT, "GL_FLOAT"},
                           {GL_INT, "GL_INT"}};

// A text file of the kit (kit.json, a shader): a regular file of at most
// 64 MiB (not a device, a FIFO or a link to one).
std::string readAll(const fs::path& p) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
        throw KitError(p.string() + ": cannot be read (missing, or not a file?)");
    const auto size = fs::file_size(p, ec);
    if (ec || size > (std::uintmax_t(64) << 20))
        throw KitError(p.string() + ": " + (ec ? "cannot be read" : "over 64 MiB: not a kit's file"));
    std::ifstream f(p, std::ios::binary);
    if (!f) throw KitError(p.string() + ": cannot be read (missing?)");
    return std::string(std::istreambuf_iterator<char>(f), {});
}

// Strict field access: every message names the file and the field.
struct Fields {
    const fs::path& file;
    const nlohmann::json& j;
    std::string where;
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw KitError(file.string() + ": " + where + field + " " + what);
    }
    const nlohmann::json& get(const std::string& key) const {
        if (!j.is_object() || !j.contains(key)) fail(key, "is missing");
        return j.at(key);
    }
    std::string str(const std::string& key) const {
        const auto& v = get(key);
        if (!v.is_string()) fail(key, "must be a string");
        return v.get<std::string>();
    }
    std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
        const auto& v = get(key);
        if (!v.is_number_integer()) fail(key, "must be an integer");
        const std::int64_t x = v.get<std::int64_t>();
        if (x < lo || x > hi)
            fail(key,
                 "is " + std::to_string(x) + "; must be " + std::to_string(lo) + " to " + std::to_string(hi));
        return x;
    }
    const nlohmann::json& array(const std::string& key) const {
        const auto& v = get(key);
        if (!v.is_array()) fail(key, "must be an array");
        return v;
    }
    GLenum glEnum(const std::string& key) const {
        const std::string n = str(key);
        for (const GlName& g : kGlNames)
            if (n == g.name) return g.value;
        fail(key, "is \"" + n + "\", not a GL name a kit may use");
    }
    Fields at(const nlohmann::json& child, const std::string& name) const {
        return {file, child, where + name + "."};
    }
};

std::string relativeFile(const Fields& f, const std::string& key) {
    const std::string name = f.str(key);
    const fs::path p(name);
    if (name.empty() || p.is_absolute() || name.find("..") != std::string::npos ||
        name.find('\0') != std::string::npos)
        f.fail(key, "is \"" + name + "\"; must be a path inside the kit");
    return name;
}

// A file of the kit that must have exactly `bytes` bytes.
std::vector<std::uint8_t> readSized(const fs::path& p, std::size_t bytes, const std::string& what) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
        throw KitError(p.string() + " (" + what + "): cannot be read (missing, or not a file?)");
    const auto size = fs::file_size(p, ec);
    if (ec) throw KitError(p.string() + " (" + what + "): cannot be read (missing?)");
    if (size != bytes)
        throw KitError(p.string() + " (" + what + "): " + std::to_string(size) + " bytes; the kit says " +
                       std::to_string(bytes) + " (truncated or replaced?)");
    std::vector<std::uint8_t> v(bytes);
    std::ifstream f(p, std::ios::binary);
    if (!f.read(reinterpret_cast<char*>(v.data()), std::streamsize(bytes)))
        throw KitError(p.string() + " (" + what + "): cannot be read");
    return v;
}

std::vector<float> asFloats(const std::vector<std::uint8_t>& b) {
    std::vector<float> v(b.size() / 4);
    std::memcpy(v.data(), b.data(), v.size() * 4);
    return v;
}

void writeFileReplacing(const fs::path& p, const void* data, std::size_t bytes) {
    const fs::path tmp = p.string() + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f.write(static_cast<const char*>(data), std::streamsize(bytes));
        if (!f.flush()) {
            f.close();
            fs::remove(tmp);
            throw KitError(p.string() + ": cannot be written");
        }
    }
    fs::rename(tmp, p);
}

// textures[i]: its GL target and formats by name, its size, and its bytes
// from its file, checked against the size and format.
ReplayTexture readKitTexture(const Fields& t, const fs::path& dir) {
    ReplayTexture r;
    r.sampler = t.str("sampler");
    r.spec.target = t.glEnum("target");
    r.spec.internalFormat = t.glEnum("internal_format");
    r.spec.format = t.glEnum("format");
    r.spec.type = t.glEnum("type");
    r.spec.width = int(t.integer("width", 1, 16384));
    r.spec.height = int(t.integer("height", 1, 16384));
    r.spec.depth = int(t.integer("depth", 1, 16384));
    const std::size_t texel = texelBytes(r.spec.format, r.spec.type);
    if (!uploadFormatKnown(r.spec.internalFormat, r.spec.format, r.spec.type))
        t.fail("internal_format", "format and type are not one of the uploads turf makes");
    const std::uint64_t bytes =
        std::uint64_t(texel) * std::uint64_t(r.spec.width) * r.spec.height * r.spec.depth;
    if (bytes > (std::uint64_t(1) << 32)) t.fail("width", "height and depth make a texture over 4 GiB");
    if (std::uint64_t(t.integer("bytes", 0, std::int64_t(1) << 40)) != bytes)
        t.fail("bytes", "disagrees with the size and format (" + std::to_string(bytes) + ")");
    auto storage = std::make_shared<std::vector<std::uint8_t>>(
        readSized(dir / relativeFile(t, "file"), bytes, "texture " + r.sampler));
    r.spec.data = storage->data();
    r.spec.bytes = storage->size();
    r.storage = storage;
    return r;
}

// uniforms[i]: its name, GLSL type and the components' bits as hex.
ReplayUniform readKitUniform(const Fields& u) {
    ReplayUniform r{u.str("name"), u.str("type"), {}};
    const int n = uniformComponents(r.type);
    if (n == 0) u.fail("type", "is \"" + r.type + "\"; one of float, int, vec3, ivec4, mat4");
    const nlohmann::json& bits = u.array("bits");
    if (int(bits.size()) != n) u.fail("bits", "must hold " + std::to_string(n) + " values for a " + r.type);
    for (const auto& b : bits) {
        if (!b.is_string()) u.fail("bits", "must be hex strings such as \"0x3f800000\"");
        const std::string s = b.get<std::string>();
        char* end = nullptr;
        const unsigned long v = std::strtoul(s.c_str(), &end, 16);
        if (s.size() != 10 || s.compare(0, 2, "0x") != 0 || *end != '\0' || v > 0xFFFFFFFFul)
            u.fail("bits", "holds \"" + s + "\"; must be 0x and 8 hex digits");
        r.bits.push_back(std::uint32_t(v));
    }
    return r;
}

// steps: the replay of every step on every stride-th fragment, its own
// grid of inputs, the oracle's values and their allowance.
void readKitSteps(const Fields& st, const fs::path& dir, ReplayKit& kit) {
    kit.hasSteps = true;
    kit.stepValues = int(st.integer("values", kKitStepValues, kKitStepValues));
    kit.stepStride = std::uint32_t(st.integer("stride", 1, 1 << 30));
    kit.stepFragments = std::uint64_t(st.integer("fragments", 0, std::int64_t(kit.fragments)));
    ReplayJob& sj = kit.stepsJob;
    sj = kit.job;
    const Fields sg = st.at(st.get("grid"), "grid");
    sj.width = int(sg.integer("width", 1, 16384));
    sj.height = int(sg.integer("height", 1, 16384));
    const std::uint64_t stepCells = std::uint64_t(sj.width) * std::uint64_t(sj.height);
    if (kit.stepFragments > stepCells) st.fail("fragments", "exceeds its grid");
    sj.fragmentSource = readAll(dir / relativeFile(st, "fragment"));
    sj.outputs = 1;
    sj.storageFloats = kit.stepValues;
    ReplayTexture& in = sj.textures.back();
    in.spec.width = sj.width;
    in.spec.height = sj.height;
    auto storage = std::make_shared<std::vector<std::uint8_t>>(
        readSized(dir / relativeFile(st, "inputs"), std::size_t(stepCells) * 64, "the steps' inputs"));
    in.spec.data = storage->data();
    in.spec.bytes = storage->size();
    in.storage = storage;
    sj.uniforms.push_back({"u_gridWidth", "int", {std::uint32_t(sj.width)}});
    kit.oracleSteps =
        asFloats(readSized(dir / relativeFile(st, "oracle"),
                           std::size_t(stepCells) * std::size_t(kit.stepValues) * 4, "the oracle's steps"));
    const auto allowance =
        readSized(dir / relativeFile(st, "allowance"),
                  std::size_t(kit.stepFragments) * std::size_t(kit.stepValues) * 4, "the steps' allowance");
    kit.stepAllowance.resize(allowance.size() / 2);
    std::memcpy(kit.stepAllowance.data(), allowance.data(), allowance.size());
}

// n floats from their bits, "0x3f800000" each.
void floatsFromBits(const Fields& f, const std::string& key, int n, float* out) {
    const nlohmann::json& a = f.array(key);
    if (int(a.size()) != n) f.fail(key, "must hold " + std::to_string(n) + " values");
    for (int i = 0; i < n; ++i) {
        const std::string s = a[std::size_t(i)].is_string() ? a[std::size_t(i)].get<std::string>() : "";
        char* end = nullptr;
        const unsigned long v = std::strtoul(s.c_str(), &end, 16);
        if (s.size() != 10 || s.compare(0, 2, "0x") != 0 || *end != '\0' || v > 0xFFFFFFFFul)
            f.fail(key, "must hold 0x and 8 hex digits per value");
        out[i] = std::bit_cast<float>(std::uint32_t(v));
    }
}

bool flag(const Fields& f, const std::string& key) {
    const nlohmann::json& v = f.get(key);
    if (!v.is_boolean()) f.fail(key, "must be true or false");
    return v.get<bool>();
}

std::vector<ReplayUniform> readUniformList(const Fields& f, const std::string& key) {
    std::vector<ReplayUniform> out;
    const nlohmann::json& a = f.array(key);
    for (std::size_t i = 0; i < a.size(); ++i)
        out.push_back(readKitUniform(f.at(a[i], key + "[" + std::to_string(i) + "]")));
    return out;
}

template <class T>
void takeArray(const std::vector<std::uint8_t>& bytes, std::size_t& at, std::size_t count,
               std::vector<T>& out) {
    out.resize(count);
    if (count) std::memcpy(out.data(), bytes.data() + at, count * sizeof(T));
    at += count * sizeof(T);
}

// A mesh of the pipeline (replay_kit_write.cpp writeMesh): every array of
// the vertex count or empty, indices inside it.
Mesh readKitMesh(const Fields& m, const fs::path& dir, std::initializer_list<const char*> needed) {
    const Fields a = m.at(m.get("arrays"), "arrays");
    const std::int64_t kMax = std::int64_t(1) << 24;
    const std::size_t n = std::size_t(a.integer("positions", 0, kMax));
    const char* names[] = {"normals",      "tangents",      "uvs",         "curvatures",
                           "soil_normals", "soil_tangents", "soil_heights"};
    const std::size_t sizes[] = {12, 12, 8, 12, 12, 12, 4};
    std::size_t counts[7], bytes = n * 12;
    for (int i = 0; i < 7; ++i) {
        counts[i] = std::size_t(a.integer(names[i], 0, kMax));
        if (counts[i] != 0 && counts[i] != n) a.fail(names[i], "must be 0 or the vertex count (positions)");
        // What the renderer binds for this mesh's role must be there: an
        // empty attribute buffer would be read past its end.
        for (const char* want : needed)
            if (std::string(want) == names[i] && counts[i] != n)
                a.fail(names[i],
                       "must hold the vertex count (" + std::to_string(n) + "): this mesh's draw reads it");
        bytes += counts[i] * sizes[i];
    }
    const std::size_t indices = std::size_t(m.integer("indices", 0, 3 * kMax));
    if (indices % 3) m.fail("indices", "must be a multiple of 3 (triangles)");
    bytes += indices * 4;
    if (std::uint64_t(m.integer("bytes", 0, std::int64_t(1) << 40)) != bytes)
        m.fail("bytes", "disagrees with the arrays (" + std::to_string(bytes) + ")");
    const std::vector<std::uint8_t> b = readSized(dir / relativeFile(m, "file"), bytes, "a mesh");
    Mesh out;
    std::size_t at = 0;
    takeArray(b, at, n, out.positions);
    takeArray(b, at, counts[0], out.normals);
    takeArray(b, at, counts[1], out.tangents);
    takeArray(b, at, counts[2], out.uvs);
    takeArray(b, at, counts[3], out.curvatures);
    takeArray(b, at, counts[4], out.soilNormals);
    takeArray(b, at, counts[5], out.soilTangents);
    takeArray(b, at, counts[6], out.soilHeights);
    takeArray(b, at, indices, out.indices);
    for (std::uint32_t i : out.indices)
        if (i >= n)
            m.fail("file",
                   "has an index " + std::to_string(i) + " past its " + std::to_string(n) + " vertices");
    return out;
}

// kit.json's "pipeline" into a Frame that turf's GL renderer draws.
void readKitPipeline(const Fields& p, const fs::path& dir, ReplayKit& kit) {
    kit.hasPipeline = true;
    Frame& f = kit.pipeline;
    f.scene.camera.width = int(p.integer("width", 1, 16384));
    f.scene.camera.height = int(p.integer("height", 1, 16384));
    if (f.scene.camera.width != kit.frameWidth || f.scene.camera.height != kit.frameHeight)
        p.fail("width", "and height must be the frame's");
    f.scene.camera.samples = 1;
    const std::string coverage = p.str("coverage");
    if (coverage != "fractional" && coverage != "discard")
        p.fail("coverage", "must be \"fractional\" or \"discard\"");
    f.effects.fractionalCoverage = coverage == "fractional";
    floatsFromBits(p, "background", 3, &f.background.x);
    const Fields sh = p.at(p.get("shadow"), "shadow");
    f.effects.shadows = flag(sh, "on");
    f.shadow.size = int(sh.integer("size", 0, 16384));
    floatsFromBits(sh, "view_proj", 16, &f.shadow.viewProj[0][0]);
    floatsFromBits(sh, "texel_meters", 1, &f.shadow.texelMeters);
    f.shadow.terrainCasts = flag(sh, "terrain_casts");
    f.shadow.casterCount = std::size_t(sh.integer("casters", 0, 1 << 20));
    if (f.effects.shadows && f.shadow.casterCount > 0 && f.shadow.size < 1)
        sh.fail("size", "must be at least 1 with casters");
    f.geometry.proxy =
        readKitMesh(p.at(p.get("proxy"), "proxy"), dir, {"normals", "tangents", "uvs", "curvatures"});
    f.geometry.soil = readKitMesh(p.at(p.get("soil"), "soil"), dir, {"normals"});
    try {
        f.grass = grassUniformsFrom(readUniformList(p, "grass_uniforms"));
    } catch (const std::invalid_argument& e) {
        p.fail("grass_uniforms", e.what());
    }
    const nlohmann::json& occ = p.array("occluders");
    for (std::size_t i = 0; i < occ.size(); ++i) {
        const Fields o = p.at(occ[i], "occluders[" + std::to_string(i) + "]");
        f.geometry.occluders.push_back(
            readKitMesh(o.at(o.get("mesh"), "mesh"), dir,
                        {"normals", "uvs", "soil_normals", "soil_tangents", "soil_heights"}));
        try {
            f.occluders.push_back(lambertUniformsFrom(readUniformList(o, "uniforms")));
        } catch (const std::invalid_argument& e) {
            o.fail("uniforms", e.what());
        }
    }
    if (f.shadow.casterCount > f.geometry.occluders.size() + 1) sh.fail("casters", "exceeds the meshes");
    kit.sceneJson = readAll(dir / relativeFile(p, "scene"));
    kit.sceneBase = p.str("scene_base");
}

}  // namespace

ReplayKit readReplayKit(const fs::path& dir) {
    const fs::path file = dir / "kit.json";
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(readAll(file));
    } catch (const nlohmann::json::exception& e) {
        throw KitError(file.string() + ": not JSON (" + e.what() + ")");
    }
    const Fields top{file, j, ""};
    if (top.str("format") != kKitFormat) top.fail("format", "is not \"" + std::string(kKitFormat) + "\"");
    if (top.integer("version", 0, 1 << 30) != kKitVersion)
        top.fail("version", "is not " + std::to_string(kKitVersion) + " (a kit of another turf)");
    ReplayKit kit;
    if (j.contains("about")) kit.about = j["about"];
    const Fields grid = top.at(top.get("grid"), "grid");
    kit.job.width = int(grid.integer("width", 1, 16384));
    kit.job.height = int(grid.integer("height", 1, 16384));
    const std::uint64_t cells = std::uint64_t(kit.job.width) * std::uint64_t(kit.job.height);
    kit.fragments = std::uint64_t(top.integer("fragments", 0, std::int64_t(cells)));
    const Fields frame = top.at(top.get("frame"), "frame");
    kit.frameWidth = int(frame.integer("width", 1, 16384));
    kit.frameHeight = int(frame.integer("height", 1, 16384));
    if (std::int64_t(kit.frameWidth) * kit.frameHeight > (std::int64_t(1) << 26))
        frame.fail("width", "and height make a frame over 64 megapixels");
    const std::uint64_t framePixels = std::uint64_t(kit.frameWidth) * std::uint64_t(kit.frameHeight);

    const Fields program = top.at(top.get("program"), "program");
    kit.job.vertexSource = readAll(dir / relativeFile(program, "vertex"));
    kit.job.fragmentSource = readAll(dir / relativeFile(program, "fragment"));

    const nlohmann::json& textures = top.array("textures");
    for (std::size_t i = 0; i < textures.size(); ++i) {
        const Fields t = top.at(textures[i], "textures[" + std::to_string(i) + "]");
        ReplayTexture r = readKitTexture(t, dir);
        kit.job.textures.push_back(std::move(r));
    }
    const nlohmann::json& uniforms = top.array("uniforms");
    for (std::size_t i = 0; i < uniforms.size(); ++i) {
        const Fields u = top.at(uniforms[i], "uniforms[" + std::to_string(i) + "]");
        ReplayUniform r = readKitUniform(u);
        kit.job.uniforms.push_back(std::move(r));
    }
    // Replay's own inputs: the last texture, four RGBA32F layers over the grid.
    const auto inputsOk = [](const ReplayTexture& t, int w, int h) {
        return t.sampler == "u_inputs" && t.spec.target == GL_TEXTURE_2D_ARRAY &&
               t.spec.internalFormat == GL_RGBA32F && t.spec.width == w && t.spec.height == h &&
               t.spec.depth == 4;
    };
    if (kit.job.textures.empty() || !inputsOk(kit.job.textures.back(), kit.job.width, kit.job.height))
        top.fail("textures",
                 "must end with u_inputs: a GL_TEXTURE_2D_ARRAY, GL_RGBA32F, the grid's size, depth 4");
    kit.job.outputs = int(std::size(kKitOutputs));
    const std::size_t outputBytes = std::size_t(cells) * 16;
    for (const char* name : kKitOutputs)
        kit.oracle.push_back(asFloats(readSized(dir / "oracle" / (std::string(name) + ".f32"), outputBytes,
                                                "the oracle's " + std::string(name))));
    const auto pix = readSized(dir / "pixels.u32", std::size_t(kit.fragments) * 4, "the fragments' pixels");
    kit.pixels.resize(std::size_t(kit.fragments));
    if (!pix.empty()) std::memcpy(kit.pixels.data(), pix.data(), pix.size());
    for (std::size_t i = 0; i < kit.pixels.size(); ++i)
        if (kit.pixels[i] >= framePixels)
            throw KitError((dir / "pixels.u32").string() + ": fragment " + std::to_string(i) +
                           " names pixel " + std::to_string(kit.pixels[i]) + ", outside the " +
                           std::to_string(kit.frameWidth) + " x " + std::to_string(kit.frameHeight) +
                           " frame");
    if (j.contains("steps")) readKitSteps(top.at(top.get("steps"), "steps"), dir, kit);
    if (j.contains("pass2")) {
        const Fields p2 = top.at(top.get("pass2"), "pass2");
        kit.pass2Uniforms = readUniformList(p2, "uniforms");
        // The job's uniforms, name for name, but coveragePass: 1 there, 2 here.
        if (kit.pass2Uniforms.size() != kit.job.uniforms.size())
            p2.fail("uniforms",
                    "must be the job's uniforms (" + std::to_string(kit.job.uniforms.size()) + ")");
        for (std::size_t i = 0; i < kit.pass2Uniforms.size(); ++i) {
            const ReplayUniform &a = kit.job.uniforms[i], &b = kit.pass2Uniforms[i];
            const bool pass = a.name == "u_grass.coveragePass";
            if (a.name != b.name || a.type != b.type)
                p2.fail("uniforms", "[" + std::to_string(i) + "] must be the job's " + a.name);
            if (pass ? !(a.bits == std::vector<std::uint32_t>{1} && b.bits == std::vector<std::uint32_t>{2})
                     : a.bits != b.bits)
                p2.fail("uniforms", "[" + std::to_string(i) + "] (" + a.name + ") " +
                                        (pass ? "must be 2, the job's 1" : "must be the job's"));
        }
        for (const char* name : kKitOutputs)
            kit.oraclePass2.push_back(
                asFloats(readSized(dir / "oracle" / ("pass2_" + std::string(name) + ".f32"), outputBytes,
                                   "the oracle's pass-2 " + std::string(name))));
    }
    if (j.contains("pipeline")) readKitPipeline(top.at(top.get("pipeline"), "pipeline"), dir, kit);
    return kit;
}

void writeGpuOutputs(const fs::path& dir, const std::vector<std::vector<float>>& outputs,
                     const std::vector<float>& steps, const nlohmann::json& run,
                     const std::vector<std::vector<float>>& pass2) {
    const fs::path out = dir / "gpu";
    fs::create_directories(out);
    // run.json last: its presence says the outputs beside it are complete.
    fs::remove(out / "run.json");
    for (std::size_t i = 0; i < outputs.size() && i < std::size(kKitOutputs); ++i)
        writeFileReplacing(out / (std::string(kKitOutputs[i]) + ".f32"), outputs[i].data(),
                           outputs[i].size() * 4);
    if (!steps.empty()) writeFileReplacing(out / "steps.f32", steps.data(), steps.size() * 4);
    for (std::size_t i = 0; i < pass2.size() && i < std::size(kKitOutputs); ++i)
        writeFileReplacing(out / ("pass2_" + std::string(kKitOutputs[i]) + ".f32"), pass2[i].data(),
                           pass2[i].size() * 4);
    const std::string text = run.dump(2) + "\n";
    writeFileReplacing(out / "run.json", text.data(), text.size());
}

namespace {

template <class T>
void writeVector(const fs::path& p, const std::vector<T>& v) {
    writeFileReplacing(p, v.data(), v.size() * sizeof(T));
}

template <class T>
std::vector<T> readVector(const fs::path& p, std::size_t count, const std::string& what) {
    const std::vector<std::uint8_t> b = readSized(p, count * sizeof(T), what);
    std::vector<T> v(count);
    if (count) std::memcpy(v.data(), b.data(), b.size());
    return v;
}

}  // namespace

void writeGpuPipeline(const fs::path& dir, const GpuPipeline& g) {
    const fs::path out = dir / "gpu" / "pipeline";
    fs::create_directories(out);
    writeVector(out / "render_color.f32", g.render.color);
    writeVector(out / "render_depth.f32", g.render.depth);
    writeVector(out / "capture_color.f32", g.capture.color);
    writeVector(out / "capture_depth.f32", g.capture.depth);
    writeVector(out / "capture_inputs.f32", g.capture.inputs);
    writeVector(out / "capture_grass.u8", g.capture.grass);
    if (!g.partial.color.empty()) {  // fractional coverage: pass 2's capture
        writeVector(out / "partial_color.f32", g.partial.color);
        writeVector(out / "partial_depth.f32", g.partial.depth);
        writeVector(out / "partial_inputs.f32", g.partial.inputs);
        writeVector(out / "partial_grass.u8", g.partial.grass);
    }
    writeVector(out / "shadow_map.f32", g.shadowMap);
    const nlohmann::json about = {{"subpixel_bits", g.capture.subpixelBits},
                                  {"milliseconds", g.render.milliseconds},
                                  {"shadow_milliseconds", g.render.shadowMilliseconds},
                                  {"shadow_map_floats", g.shadowMap.size()}};
    const std::string text = about.dump(2) + "\n";
    writeFileReplacing(out / "pipeline.json", text.data(), text.size());
}

GpuPipeline readGpuPipeline(const fs::path& dir, const ReplayKit& kit) {
    const fs::path in = dir / "gpu" / "pipeline";
    const fs::path about = in / "pipeline.json";
    if (!fs::exists(about))
        throw KitError(about.string() + ": missing; the kit has a pipeline, run " +
                       (dir / "turf-replay").string() + " of this turf again");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(readAll(about));
    } catch (const nlohmann::json::exception& e) {
        throw KitError(about.string() + ": not JSON (" + e.what() + ")");
    }
    const Fields f{about, j, ""};
    const int W = kit.pipeline.scene.camera.width, H = kit.pipeline.scene.camera.height;
    const std::size_t N = std::size_t(W) * std::size_t(H);
    GpuPipeline g;
    g.render.width = g.capture.width = W;
    g.render.height = g.capture.height = H;
    g.capture.subpixelBits = int(f.integer("subpixel_bits", 0, 32));
    const std::size_t shadowFloats = std::size_t(f.integer("shadow_map_floats", 0, std::int64_t(1) << 28));
    const std::size_t n = std::size_t(kit.pipeline.shadow.size);
    const bool drawn = kit.pipeline.effects.shadows && kit.pipeline.shadow.casterCount > 0;
    if (shadowFloats != (drawn ? n * n : 0))
        f.fail("shadow_map_floats",
               drawn ? "must be the kit's shadow size squared (the GPU drew the shadow map)"
                     : "must be 0 (the kit draws no shadow map)");
    const nlohmann::json& ms = f.get("milliseconds");
    g.render.milliseconds = ms.is_number() ? ms.get<double>() : 0.0;
    g.render.color = readVector<glm::vec4>(in / "render_color.f32", N, "the GPU's render");
    g.render.depth = readVector<float>(in / "render_depth.f32", N, "the GPU's depth");
    // The capture pass, and with fractional coverage pass 2's as well.
    auto readCapture = [&](GlCapture& c, const std::string& prefix, const std::string& what) {
        c.width = W, c.height = H;
        c.subpixelBits = g.capture.subpixelBits;
        c.color = readVector<glm::vec4>(in / (prefix + "_color.f32"), N, "the GPU's " + what);
        c.depth = readVector<float>(in / (prefix + "_depth.f32"), N, "the GPU's " + what + " depth");
        c.inputs = readVector<float>(in / (prefix + "_inputs.f32"), N * shader::kCaptureFloats,
                                     "the GPU's " + what + " grass inputs");
        c.grass =
            readVector<std::uint8_t>(in / (prefix + "_grass.u8"), N, "the GPU's " + what + " grass mask");
    };
    readCapture(g.capture, "capture", "capture pass");
    if (kit.pipeline.effects.fractionalCoverage) readCapture(g.partial, "partial", "pass-2 capture");
    g.shadowMap = readVector<float>(in / "shadow_map.f32", shadowFloats, "the GPU's shadow map");
    return g;
}

std::vector<ReplayTexture> pipelineTextures(const ReplayKit& kit) {
    std::vector<ReplayTexture> v;
    for (const ReplayTexture& t : kit.job.textures)
        if (t.sampler.rfind("u_textures.", 0) == 0 && t.sampler != "u_textures.shadowMap") v.push_back(t);
    return v;
}

namespace {

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

std::string meshDifference(const Mesh& a, const Mesh& b, const std::string& name) {
    if (!sameBytes(a.positions, b.positions)) return name + ".positions";
    if (!sameBytes(a.normals, b.normals)) return name + ".normals";
    if (!sameBytes(a.tangents, b.tangents)) return name + ".tangents";
    if (!sameBytes(a.uvs, b.uvs)) return name + ".uvs";
    if (!sameBytes(a.curvatures, b.curvatures)) return name + ".curvatures";
    if (!sameBytes(a.soilNormals, b.soilNormals)) return name + ".soil_normals";
    if (!sameBytes(a.soilTangents, b.soilTangents)) return name + ".soil_tangents";
    if (!sameBytes(a.soilHeights, b.soilHeights)) return name + ".soil_heights";
    if (!sameBytes(a.indices, b.indices)) return name + ".indices";
    return "";
}

std::string uniformDifference(const std::vector<ReplayUniform>& a, const std::vector<ReplayUniform>& b) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (a[i].name != b[i].name || a[i].bits != b[i].bits) return a[i].name;
    return a.size() == b.size() ? "" : "the uniform count";
}

}  // namespace

std::string pipelineDifference(const Frame& a, const Frame& b) {
    if (a.scene.camera.width != b.scene.camera.width || a.scene.camera.height != b.scene.camera.height)
        return "width and height";
    if (std::memcmp(&a.background, &b.background, sizeof a.background)) return "background";
    if (a.effects.fractionalCoverage != b.effects.fractionalCoverage) return "effects.coverage";
    if (a.effects.shadows != b.effects.shadows || a.shadow.size != b.shadow.size ||
        a.shadow.terrainCasts != b.shadow.terrainCasts || a.shadow.casterCount != b.shadow.casterCount ||
        std::memcmp(&a.shadow.viewProj, &b.shadow.viewProj, sizeof a.shadow.viewProj) ||
        std::memcmp(&a.shadow.texelMeters, &b.shadow.texelMeters, sizeof(float)))
        return "shadow";
    for (const std::string& d : {meshDifference(a.geometry.proxy, b.geometry.proxy, "proxy"),
                                 meshDifference(a.geometry.soil, b.geometry.soil, "soil"),
                                 uniformDifference(grassUniforms(a.grass), grassUniforms(b.grass))})
        if (!d.empty()) return d;
    if (a.geometry.occluders.size() != b.geometry.occluders.size() ||
        a.occluders.size() != b.occluders.size())
        return "occluders";
    for (std::size_t i = 0; i < a.occluders.size(); ++i) {
        const std::string name = "occluders[" + std::to_string(i) + "]";
        std::string d = meshDifference(a.geometry.occluders[i], b.geometry.occluders[i], name + ".mesh");
        if (d.empty())
            d = uniformDifference(lambertUniforms(a.occluders[i]), lambertUniforms(b.occluders[i]));
        if (!d.empty()) return d;
    }
    return "";
}

std::vector<std::vector<float>> readGpuOutputs(const fs::path& dir, const ReplayKit& kit, nlohmann::json* run,
                                               std::vector<float>* steps,
                                               std::vector<std::vector<float>>* pass2) {
    const fs::path runFile = dir / "gpu" / "run.json";
    if (!fs::exists(runFile))
        throw KitError(runFile.string() + ": missing; run " + (dir / "turf-replay").string() + " first");
    if (run) {
        try {
            *run = nlohmann::json::parse(readAll(runFile));
        } catch (const nlohmann::json::exception& e) {
            throw KitError(runFile.string() + ": not JSON (" + e.what() + ")");
        }
    }
    std::vector<std::vector<float>> v;
    const std::size_t bytes = std::size_t(kit.job.width) * kit.job.height * 16;
    for (const char* name : kKitOutputs)
        v.push_back(asFloats(
            readSized(dir / "gpu" / (std::string(name) + ".f32"), bytes, "the GPU's " + std::string(name))));
    if (steps && kit.hasSteps)
        *steps =
            asFloats(readSized(dir / "gpu" / "steps.f32", kit.oracleSteps.size() * 4, "the GPU's steps"));
    if (pass2 && kit.hasPass2()) {
        pass2->clear();
        for (const char* name : kKitOutputs)
            pass2->push_back(asFloats(readSized(dir / "gpu" / ("pass2_" + std::string(name) + ".f32"), bytes,
                                                "the GPU's pass-2 " + std::string(name))));
    }
    return v;
}

std::vector<FragmentDifference> fragmentDifferences(const std::vector<std::vector<float>>& a,
                                                    const std::vector<std::vector<float>>& b,
                                                    std::uint64_t fragments) {
    std::vector<FragmentDifference> out(static_cast<std::size_t>(fragments));
    for (std::size_t i = 0; i < out.size(); ++i) {
        FragmentDifference& d = out[i];
        auto add = [&](float x, float y) {
            d.bits = d.bits || bitsDiffer(x, y);
            d.ulp = std::max(d.ulp, ulpDistance(x, y));
        };
        for (int k = 0; k < 4; ++k) add(a[0][4 * i + k], b[0][4 * i + k]);
        add(a[1][4 * i], b[1][4 * i]);
        if ((a[1][4 * i + 1] > 0.5f) != (b[1][4 * i + 1] > 0.5f)) d.bits = true, d.ulp = 0xFFFFFFFFu;
    }
    return out;
}

}  // namespace turf::gpu
