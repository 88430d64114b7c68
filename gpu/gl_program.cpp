#include "gpu/gl_program.h"

#include <cstdlib>
#include <stdexcept>

#include "gpu/gl_objects.h"

namespace turf::gpu {

std::string readShaderFile(const std::string& name) {
    for (const EmbeddedShader& f : embeddedShaders())
        if (name == f.name) return f.text;
    throw std::runtime_error("shader file not embedded: " + name);
}

// A manifest's files (shaders/grass_stage.glsl): its `#include "shaders/X"`
// lines, expanded in order, for GL, which has no #include; a file without
// them stands for itself. A manifest holds nothing but includes and comments.
std::vector<std::string> shaderFiles(const std::string& name) {
    const std::string text = readShaderFile(name);
    const std::string tag = "#include \"shaders/";
    if (text.find(tag) == std::string::npos) return {name};
    std::vector<std::string> files;
    std::size_t at = 0;
    while (at < text.size()) {
        std::size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(at, end - at);
        at = end + 1;
        if (line.empty() || line.rfind("//", 0) == 0) continue;
        if (line.rfind(tag, 0) != 0 || line.back() != '"')
            throw std::runtime_error("shader manifest " + name + ": not an #include line: " + line);
        for (const std::string& f : shaderFiles(line.substr(tag.size(), line.size() - tag.size() - 1)))
            files.push_back(f);
    }
    return files;
}

std::vector<ShaderStage> programStages(Program program) {
    auto files = [](std::initializer_list<std::string> names) {
        std::vector<std::string> v;
        for (const std::string& n : names)
            for (const std::string& f : shaderFiles(n)) v.push_back(f);
        return v;
    };
    // The grass stage after its prerequisites (the order: grass_stage.glsl).
    const auto grass = [&](std::initializer_list<std::string> more) {
        std::vector<std::string> v =
            files({"lanes.glsl", "interface.glsl", "btf_common.glsl", "grass_stage.glsl"});
        for (const std::string& f : files(more)) v.push_back(f);
        return v;
    };
    switch (program) {
        case Program::Grass:
            return {{GL_VERTEX_SHADER, grass({"grass.vert"})},
                    {GL_FRAGMENT_SHADER, grass({"grass_samplers.glsl", "grass.frag"})}};
        case Program::GrassCapture:
            return {{GL_VERTEX_SHADER, grass({"grass.vert"})},
                    {GL_FRAGMENT_SHADER, grass({"grass_samplers.glsl", "grass_capture.frag"})}};
        case Program::GrassReplay:
            return {{GL_VERTEX_SHADER, {"replay.vert"}},
                    {GL_FRAGMENT_SHADER, grass({"grass_samplers.glsl", "replay.frag"})}};
        case Program::GrassReplaySteps:
            return {{GL_VERTEX_SHADER, {"replay.vert"}},
                    {GL_FRAGMENT_SHADER, grass({"grass_samplers.glsl", "replay_steps.frag"})}};
        case Program::ShadowCaster:
            return {{GL_VERTEX_SHADER, {"lanes.glsl", "btf_common.glsl", "sun.glsl", "shadow.vert"}},
                    {GL_FRAGMENT_SHADER, {"shadow.frag"}}};
        case Program::CoverageComposite:
            return {{GL_VERTEX_SHADER, {"coverage.vert"}}, {GL_FRAGMENT_SHADER, grass({"coverage.frag"})}};
        case Program::Lambert:
            break;
    }
    return {{GL_VERTEX_SHADER, grass({"lambert.glsl", "lambert.vert"})},
            {GL_FRAGMENT_SHADER, grass({"lambert.glsl", "lambert.frag"})}};
}

// Deliberate faults in the GL side alone, for the tests that show parity's
// verdict can say "outside" (docs/parity.md, "Evidence"): each replaces
// every occurrence of a text of the shader source in the stages that hold it.
struct GlMutation {
    const char* name;
    const char* original;
    const char* mutated;
};
constexpr GlMutation kGlMutations[] = {
    // A varying 1e-3 off: a hundred times GL's 1e-5 tolerance, past a sixteenth of a pixel's change.
    {"varying", "v_uv = o.uv;", "v_uv = o.uv * 1.001f;"},
    // The last coefficient of every channel left out of eq. 5's sum.
    {"coefficient", "int c = 4 * k;", "int c = 4 * k + 1;"},
    // YCbCr -> RGB's green reassociated, which `precise` forbids.
    {"reassociate", "(y - 0.187324273f * cb) - 0.468124273f * cr",
     "y - (0.187324273f * cb + 0.468124273f * cr)"},
    // The grass drawn a quarter pixel (at 240 wide) to the right: coverage and inputs move.
    {"coverage", "gl_Position = o.position;\n    v_uv",
     "gl_Position = o.position + vec4(0.002f * o.position.w, 0.0f, 0.0f, 0.0f);\n    v_uv"},
    // YCbCr -> RGB with a coefficient in its fifth digit off.
    {"ycbcr", "1.5748f * cr", "1.5749f * cr"},
};

const GlMutation* glMutation() {
    const char* want = std::getenv("TURF_GL_MUTATION");
    if (!want || !*want) return nullptr;
    for (const GlMutation& m : kGlMutations)
        if (std::string(want) == m.name) return &m;
    std::string known;
    for (const GlMutation& m : kGlMutations) known += std::string(known.empty() ? "" : ", ") + m.name;
    throw std::runtime_error(std::string("TURF_GL_MUTATION: no mutation ") + want + " (known: " + known +
                             ")");
}

std::string mutated(std::string src) {
    const GlMutation* m = glMutation();
    if (!m) return src;
    const std::string from = m->original, to = m->mutated;
    for (std::size_t at = src.find(from); at != std::string::npos; at = src.find(from, at + to.size()))
        src.replace(at, from.size(), to);
    return src;
}

std::vector<std::string> glMutationNames() {
    std::vector<std::string> v;
    for (const GlMutation& m : kGlMutations) v.push_back(m.name);
    return v;
}

std::string stageSource(const ShaderStage& stage, const std::string& defines) {
    std::string src = "#version 450 core\n" + defines;
    // "#line 1 N": driver messages name file N of stage.files (0-based).
    for (std::size_t i = 0; i < stage.files.size(); ++i)
        src += "#line 1 " + std::to_string(i) + "\n" + readShaderFile(stage.files[i]) + "\n";
    return mutated(src);
}

GLuint buildProgram(const std::vector<ShaderStage>& stages, const std::string& defines) {
    std::vector<GLuint> shaders;
    try {
        for (const ShaderStage& st : stages) {
            std::string files;
            for (const auto& f : st.files) files += f + " ";
            shaders.push_back(compileShader(st.type, stageSource(st, defines), "[" + files + "]"));
        }
    } catch (...) {
        for (GLuint sh : shaders) glDeleteShader(sh);
        throw;
    }
    return linkProgram(shaders);
}

}  // namespace turf::gpu
