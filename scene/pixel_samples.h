// Supersampling (docs/design.md §1.4): `camera.samples` = n x n positions per
// pixel on an ordered grid, one full pass of the pipeline per position, and
// a box resolve — the pixel filter of the ground truth (truth/, a stratified
// n x n grid of paths per pixel), so a render and its truth are compared with
// the same filter. Both back ends take the positions, the jittered
// projection and the resolve from here, so they agree to the bit.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace turf {

// 1, 4 or 16 samples: 1, 2 or 4 per side.
int samplesPerSide(int samples);

// Radians per pixel at the image centre (a sample's share of it when
// supersampled): what the level of detail and fractional coverage's
// footprint read (GrassParams pixelAngle).
float pixelAngle(float fovYDeg, int height, int samples);

// Sample s (row-major from the bottom-left, s = j n + i) of the n x n grid,
// in pixels from the pixel's centre, window axes (x right, y up):
// ((i + 1/2) / n - 1/2, (j + 1/2) / n - 1/2). Exact binary fractions; a
// single sample is the centre itself (every bit as without supersampling).
glm::vec2 sampleOffset(int samples, int s);

// viewProj moved so that the pixel centres of a width x height image fall on
// the sample `offset` pixels from them: clip x += -2 offset.x / width * w
// (the same for y), i.e. the geometry moves the other way.
glm::mat4 jitteredViewProj(const glm::mat4& viewProj, glm::vec2 offset, int width, int height);

// The box resolve, accumulated pass by pass in sample order: sum += pass,
// then sum * (1 / samples) (exact: a power of two). One order of float
// additions on both back ends, so the resolved pixel is the same bits.
void addSample(std::vector<glm::vec4>& sum, const std::vector<glm::vec4>& pass);
void finishResolve(std::vector<glm::vec4>& sum, int samples);

}  // namespace turf
