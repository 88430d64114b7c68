// The few OpenGL objects that turf's renderer and turf-replay both make:
// textures from a plain description, float render targets, programs from
// complete stage sources. Entry points through gl_api.h (libepoxy in turf,
// the runner's own loader in turf-replay).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gpu/gl_api.h"

namespace turf::gpu {

// A texture's upload: glTexImage2D/3D's arguments and the bytes (tightly
// packed, bottom row first). Nearest filtering and one level: every fetch
// of turf's shaders is a texelFetch.
struct TextureSpec {
    GLenum target = GL_TEXTURE_2D;  // GL_TEXTURE_2D, GL_TEXTURE_3D or GL_TEXTURE_2D_ARRAY
    GLenum internalFormat = GL_RGBA32F, format = GL_RGBA, type = GL_FLOAT;
    int width = 1, height = 1, depth = 1;
    const void* data = nullptr;
    std::size_t bytes = 0;
};
GLuint uploadTexture(const TextureSpec& t);
// Bytes per texel of the formats turf uses (0 for any other).
std::size_t texelBytes(GLenum format, GLenum type);
// Whether (internal format, format, type) is one of the uploads turf makes:
// RGBA32F, RG32F, R32F from floats, RGBA32I from ints.
bool uploadFormatKnown(GLenum internalFormat, GLenum format, GLenum type);

// A framebuffer of `colorCount` float colour textures and a 32-bit float depth texture.
struct FloatTarget {
    GLuint fbo = 0, depth = 0;
    std::vector<GLuint> colors;
    int width = 0, height = 0;
    FloatTarget(int w, int h, int colorCount, GLenum colorFormat = GL_RGBA32F);
    ~FloatTarget();
    FloatTarget(const FloatTarget&) = delete;
    FloatTarget& operator=(const FloatTarget&) = delete;
    // Attachment i as RGBA floats, bottom row first.
    std::vector<float> read(int i) const;

private:
    void release();
};

// Compiles one stage; throws std::runtime_error with the driver's log, naming `what`.
GLuint compileShader(GLenum type, const std::string& source, const std::string& what);
// Links compiled stages (and deletes them); throws with the driver's log.
GLuint linkProgram(const std::vector<GLuint>& shaders);

}  // namespace turf::gpu
