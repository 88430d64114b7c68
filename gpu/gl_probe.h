// Runs a small fragment function over a grid of inputs on the GL back end and
// reads the results back: the unit-level parity check of shader functions
// (tests/gl_test.cpp, GlProbe.SharedFunctionsAgreeBitForBit). `body` defines `vec4 probe(vec4 a, vec4 b)` and
// may use everything in `files` (from shaders/).
#pragma once

#include <string>
#include <vector>

#include <glm/vec4.hpp>

namespace turf::gpu {

// Needs a current GL context. One output per input pair.
std::vector<glm::vec4> runProbe(const std::vector<std::string>& files, const std::string& body,
                                const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b);

}  // namespace turf::gpu
