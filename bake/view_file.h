// One acquired view on disk (docs/design.md §1.5): the images of the view
// under every light, its depth map and its sky part, as raw floats framed by
// a magic, the bake's config checksum, the view's index and a checksum of
// the whole. A bake's checkpoints and a sharded bake's parts are folders of
// these files; the merge reads them back in texel ranges (the compression
// streams them) after checking every one whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "bake/acquisition.h"

namespace turf {

// "view_0012.bin"
std::string viewFileName(int view);

// Writes atomically; returns the file's checksum (16 hex digits).
std::string writeViewFile(const std::filesystem::path& path, const std::string& configSum, int view,
                          const ViewImages& images);

// Reads and checks the whole file: "" on success (`images` filled), else
// what is wrong ("missing", "is 812 bytes, a view of this bake has 9000",
// "belongs to another bake", "holds view 3, not 4", "its checksum does not
// match"). `checksum` (optional) receives the stored checksum.
std::string readViewFile(const std::filesystem::path& path, const std::string& configSum, int view,
                         int lights, int texels, ViewImages& images, std::string* checksum = nullptr);

// Random access to the RGB images of a checked file: texels [t0, t0 + n) of
// every light image, out[(light * n + i) * 3 + channel].
void readViewRgb(const std::filesystem::path& path, int lights, int texels, int t0, int n, float* out);

}  // namespace turf
