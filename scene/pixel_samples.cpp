#include "scene/pixel_samples.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/trigonometric.hpp>

namespace turf {

int samplesPerSide(int samples) {
    switch (samples) {
        case 1:
            return 1;
        case 4:
            return 2;
        case 16:
            return 4;
        default:
            throw std::invalid_argument("pixel samples must be 1, 4 or 16, not " + std::to_string(samples));
    }
}

glm::vec2 sampleOffset(int samples, int s) {
    const int n = samplesPerSide(samples);
    if (s < 0 || s >= samples) throw std::invalid_argument("sample index out of range");
    const float step = 1.0f / float(n);
    return glm::vec2((float(s % n) + 0.5f) * step - 0.5f, (float(s / n) + 0.5f) * step - 0.5f);
}

glm::mat4 jitteredViewProj(const glm::mat4& vp, glm::vec2 offset, int width, int height) {
    if (offset.x == 0.0f && offset.y == 0.0f) return vp;  // the centre: every bit as without
    const float sx = -2.0f * offset.x / float(width), sy = -2.0f * offset.y / float(height);
    glm::mat4 m = vp;
    for (int c = 0; c < 4; ++c) {
        m[c][0] = vp[c][0] + sx * vp[c][3];
        m[c][1] = vp[c][1] + sy * vp[c][3];
    }
    return m;
}

void addSample(std::vector<glm::vec4>& sum, const std::vector<glm::vec4>& pass) {
    if (sum.empty()) {
        sum = pass;
        return;
    }
    if (sum.size() != pass.size()) throw std::invalid_argument("addSample: passes of different sizes");
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = sum[i] + pass[i];
}

void finishResolve(std::vector<glm::vec4>& sum, int samples) {
    const float k = 1.0f / float(samples);
    for (glm::vec4& v : sum) v = v * k;
}

float pixelAngle(float fovYDeg, int height, int samples) {
    return 2.0f * std::tan(glm::radians(fovYDeg) * 0.5f) / float(height * samplesPerSide(samples));
}

}  // namespace turf
