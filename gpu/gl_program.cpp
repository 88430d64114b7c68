#include "gpu/gl_program.h"

#include <stdexcept>

#include "gpu/gl_objects.h"

namespace turf::gpu {

std::string readShaderFile(const std::string& name) {
    for (const EmbeddedShader& f : embeddedShaders())
        if (name == f.name) return f.text;
    throw std::runtime_error("shader file not embedded: " + name);
}

std::vector<ShaderStage> programStages(Program program) {
    const std::vector<std::string> grass = {"lanes.glsl", "interface.glsl", "btf_common.glsl", "sun.glsl",
                                            "grass.glsl"};
    auto with = [](std::vector<std::string> v, std::initializer_list<std::string> more) {
        v.insert(v.end(), more);
        return v;
    };
    switch (program) {
        case Program::Grass:
            return {{GL_VERTEX_SHADER, with(grass, {"grass.vert"})},
                    {GL_FRAGMENT_SHADER, with(grass, {"grass_samplers.glsl", "grass.frag"})}};
        case Program::GrassReplay:
            return {{GL_VERTEX_SHADER, {"replay.vert"}},
                    {GL_FRAGMENT_SHADER, with(grass, {"grass_samplers.glsl", "replay.frag"})}};
        case Program::GrassReplaySteps:
            return {{GL_VERTEX_SHADER, {"replay.vert"}},
                    {GL_FRAGMENT_SHADER, with(grass, {"grass_samplers.glsl", "replay_steps.frag"})}};
        case Program::ShadowCaster:
            return {{GL_VERTEX_SHADER, {"lanes.glsl", "btf_common.glsl", "sun.glsl", "shadow.vert"}},
                    {GL_FRAGMENT_SHADER, {"shadow.frag"}}};
        case Program::Lambert:
            break;
    }
    const std::vector<std::string> lambert = {"lanes.glsl", "interface.glsl", "btf_common.glsl",
                                              "sun.glsl",   "grass.glsl",     "lambert.glsl"};
    return {{GL_VERTEX_SHADER, with(lambert, {"lambert.vert"})},
            {GL_FRAGMENT_SHADER, with(lambert, {"lambert.frag"})}};
}

std::string stageSource(const ShaderStage& stage, const std::string& defines) {
    std::string src = "#version 450 core\n" + defines;
    // "#line 1 N": driver messages name file N of stage.files (0-based).
    for (std::size_t i = 0; i < stage.files.size(); ++i)
        src += "#line 1 " + std::to_string(i) + "\n" + readShaderFile(stage.files[i]) + "\n";
    return src;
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
