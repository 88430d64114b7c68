// A ground truth split into bands of rows (docs/cluster.md): shard I of N
// renders rows [I H / N, (I + 1) H / N) into an EXR whose data window is that
// band, tagged with the truth's key; the merge checks the parts (one truth,
// every band exactly once) and assembles them. Sampling is keyed by pixel
// and sample, so the merged image has the same bytes as one process's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/float_image.h"
#include "base/shard.h"

namespace turf {

// What every part of one truth shares: a checksum of the scene file's text,
// the asset's bake, the image size and the sampling options.
std::string truthKey(const std::string& sceneText, const std::string& bakeJson, int width, int height,
                     int samplesPerPixel, std::uint64_t seed, bool cull);

void writeTruthPart(const std::filesystem::path& path, const FloatImage& rows, Shard shard, int fullHeight,
                    const std::string& key);

// The whole image from its parts; every problem is an InputError naming the
// part and what is wrong.
FloatImage mergeTruthParts(const std::vector<std::filesystem::path>& parts);

}  // namespace turf
