// Shader programs from the one shader source (docs/design.md §3): the GL side
// prepends `#version 450 core` and its defines, then the files of shaders/
// unchanged, then the small wrapper with main() from gpu/glsl/.
#pragma once

#include <string>
#include <vector>

#include "gpu/gl_api.h"

namespace turf::gpu {

// The GLSL files of shaders/ and gpu/glsl/, compiled into the library at
// build time (cmake/embed_shaders.cmake), by file name.
struct EmbeddedShader {
    const char* name;
    const char* text;
};
const std::vector<EmbeddedShader>& embeddedShaders();
std::string readShaderFile(const std::string& name);  // a file name of shaders/ or gpu/glsl/

struct ShaderStage {
    GLenum type;
    std::vector<std::string> files;
};

// The files a manifest of shaders/ lists (shaders/grass_stage.glsl), in
// order; a file that is not a manifest stands for itself.
std::vector<std::string> shaderFiles(const std::string& name);

// The stages of turf's programs: the files of shaders/ in dependency order,
// then the wrapper with main() from gpu/glsl/. The one list, used by the
// renderer and by the tests that compile every stage offline.
enum class Program {
    Grass,
    GrassCapture,
    GrassReplay,
    GrassReplaySteps,
    Lambert,
    ShadowCaster,
    CoverageComposite
};
std::vector<ShaderStage> programStages(Program program);

// Compiles and links; on failure throws with the driver's log and the
// stage's file list.
GLuint buildProgram(const std::vector<ShaderStage>& stages, const std::string& defines = "");

// The concatenated source of one stage, as given to the driver (tests feed
// it to glslangValidator). With TURF_GL_MUTATION=NAME set, one of the
// deliberate faults of glMutationNames() is applied to it (the tests of
// parity's verdict; docs/parity.md).
std::string stageSource(const ShaderStage& stage, const std::string& defines = "");
std::vector<std::string> glMutationNames();

}  // namespace turf::gpu
