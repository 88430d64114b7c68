#include "gpu/gl_objects.h"

#include <stdexcept>

namespace turf::gpu {

std::size_t texelBytes(GLenum format, GLenum type) {
    std::size_t channels = 0;
    switch (format) {
        case GL_RED:
        case GL_RED_INTEGER:
            channels = 1;
            break;
        case GL_RG:
        case GL_RG_INTEGER:
            channels = 2;
            break;
        case GL_RGB:
        case GL_RGB_INTEGER:
            channels = 3;
            break;
        case GL_RGBA:
        case GL_RGBA_INTEGER:
            channels = 4;
            break;
        default:
            return 0;
    }
    return type == GL_FLOAT || type == GL_INT || type == GL_UNSIGNED_INT ? 4 * channels : 0;
}

bool uploadFormatKnown(GLenum internalFormat, GLenum format, GLenum type) {
    return (internalFormat == GL_RGBA32F && format == GL_RGBA && type == GL_FLOAT) ||
           (internalFormat == GL_RG32F && format == GL_RG && type == GL_FLOAT) ||
           (internalFormat == GL_R32F && format == GL_RED && type == GL_FLOAT) ||
           (internalFormat == GL_RGBA32I && format == GL_RGBA_INTEGER && type == GL_INT);
}

GLuint uploadTexture(const TextureSpec& t) {
    GLuint id;
    glGenTextures(1, &id);
    glBindTexture(t.target, id);
    // Integer fetches only: nearest filtering with no mipmaps keeps the
    // texture complete (an incomplete one would read as zero).
    glTexParameteri(t.target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(t.target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(t.target, GL_TEXTURE_MAX_LEVEL, 0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (t.target == GL_TEXTURE_3D || t.target == GL_TEXTURE_2D_ARRAY)
        glTexImage3D(t.target, 0, GLint(t.internalFormat), t.width, t.height, t.depth, 0, t.format, t.type,
                     t.data);
    else
        glTexImage2D(t.target, 0, GLint(t.internalFormat), t.width, t.height, 0, t.format, t.type, t.data);
    return id;
}

FloatTarget::FloatTarget(int w, int h, int colorCount, GLenum colorFormat) : width(w), height(h) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    std::vector<GLenum> bufs;
    for (int i = 0; i < colorCount; ++i) {
        GLuint c;
        glGenTextures(1, &c);
        glBindTexture(GL_TEXTURE_2D, c);
        glTexImage2D(GL_TEXTURE_2D, 0, GLint(colorFormat), w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + GLenum(i), GL_TEXTURE_2D, c, 0);
        colors.push_back(c);
        bufs.push_back(GL_COLOR_ATTACHMENT0 + GLenum(i));
    }
    glDrawBuffers(GLsizei(bufs.size()), bufs.data());
    glGenTextures(1, &depth);
    glBindTexture(GL_TEXTURE_2D, depth);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, w, h, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        release();  // a constructor that throws runs no destructor
        throw std::runtime_error("float render target incomplete");
    }
    glViewport(0, 0, w, h);
}

FloatTarget::~FloatTarget() {
    release();
}

void FloatTarget::release() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (!colors.empty()) glDeleteTextures(GLsizei(colors.size()), colors.data());
    if (depth) glDeleteTextures(1, &depth);
    if (fbo) glDeleteFramebuffers(1, &fbo);
    colors.clear();
    depth = fbo = 0;
}

std::vector<float> FloatTarget::read(int i) const {
    std::vector<float> px(std::size_t(width) * height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + GLenum(i));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, px.data());
    return px;
}

GLuint compileShader(GLenum type, const std::string& source, const std::string& what) {
    const char* text = source.c_str();
    GLuint sh = glCreateShader(type);
    glShaderSource(sh, 1, &text, nullptr);
    glCompileShader(sh);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[8192];
        glGetShaderInfoLog(sh, sizeof log, nullptr, log);
        glDeleteShader(sh);
        throw std::runtime_error("GLSL compile error in " + what + ": " + log);
    }
    return sh;
}

GLuint linkProgram(const std::vector<GLuint>& shaders) {
    GLuint prog = glCreateProgram();
    for (GLuint sh : shaders) glAttachShader(prog, sh);
    glLinkProgram(prog);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    for (GLuint sh : shaders) glDeleteShader(sh);
    if (!ok) {
        char log[8192];
        glGetProgramInfoLog(prog, sizeof log, nullptr, log);
        glDeleteProgram(prog);
        throw std::runtime_error(std::string("GLSL link error: ") + log);
    }
    return prog;
}

}  // namespace turf::gpu
