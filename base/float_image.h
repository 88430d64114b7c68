// Float images on disk through OpenImageIO: OpenEXR (lossless zip) for data,
// 8-bit sRGB PNG for pictures. Every write goes to a temporary name first.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace turf {

struct FloatImage {
    int width = 0, height = 0;
    std::vector<std::string> channels;  // names, e.g. {"R","G","B"}
    std::vector<float> pixels;          // interleaved, top row first
};

void writeExr(const std::filesystem::path& path, const FloatImage& img);
// Reads an EXR, checking that it has exactly the expected size and channel
// count; `field` names what it is in error messages.
FloatImage readExr(const std::filesystem::path& path, int width, int height, int channels,
                   const std::string& field);
// Writes linear RGB (first three channels) as 8-bit sRGB PNG.
void writePngSrgb(const std::filesystem::path& path, const FloatImage& img);
unsigned char encodeSrgb8(float linear);

// The image files turf writes, chosen by the output's extension (any case):
// .png (8-bit sRGB) or .exr (linear float). checkImageOutput refuses anything
// else, or a folder that does not exist, before any work is done:
// "PATH: FIELD: ..." naming the extensions turf writes.
enum class ImageFormat { Png, Exr };
ImageFormat checkImageOutput(const std::filesystem::path& path, const std::string& field);
// Writes by extension (after checkImageOutput's checks).
void writeImage(const std::filesystem::path& path, const FloatImage& img, const std::string& field);

}  // namespace turf
