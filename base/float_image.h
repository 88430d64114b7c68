// Float images on disk through OpenImageIO: OpenEXR (lossless zip) for data,
// 8-bit sRGB PNG for pictures. Every write goes to a temporary name first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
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
// Reads whatever size and channels an EXR has, up to kMaxExrValues floats
// (`turf compare`).
inline constexpr std::uint64_t kMaxExrValues = std::uint64_t(1) << 28;
FloatImage readExr(const std::filesystem::path& path, const std::string& field);
// A band of rows of a taller image (a sharded ground truth's part): `rows`
// holds rows [y0, y0 + rows.height) of a rows.width x fullHeight image. In
// the EXR the data window is the band and the display window the whole
// image; `attributes` are string attributes (say "turf:shard").
struct ImageBand {
    FloatImage rows;
    int fullHeight = 0, y0 = 0;
    std::vector<std::pair<std::string, std::string>> attributes;
};
void writeExrBand(const std::filesystem::path& path, const ImageBand& band);
// Reads any band (within kMaxExrValues floats) with its string attributes.
ImageBand readExrBand(const std::filesystem::path& path, const std::string& field);
// The first n channels (e.g. RGB of an RGBA or RGBZ image).
FloatImage firstChannels(const FloatImage& img, int n);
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
