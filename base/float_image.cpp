#include "base/float_image.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>

#include <OpenImageIO/imageio.h>

#include "base/error.h"
#include "base/files.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

void writeWith(const fs::path& path, const std::string& format, const OIIO::ImageSpec& spec,
               const void* data) {
    fs::path tmp = temporarySibling(path);
    auto out = OIIO::ImageOutput::create(format);
    if (!out) throw InputError(path.string(), "(file)", "no " + format + " writer available");
    bool ok = out->open(tmp.string(), spec) && out->write_image(spec.format, data) && out->close();
    if (!ok) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw InputError(path.string(), "(file)", "cannot be written: " + out->geterror());
    }
    commitPath(tmp, path);
}

}  // namespace

namespace {

OIIO::ImageSpec exrSpec(const FloatImage& img) {
    TURF_CHECK(img.pixels.size() == std::size_t(img.width) * img.height * img.channels.size(),
               "pixel count does not match the image size");
    OIIO::ImageSpec spec(img.width, img.height, int(img.channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = img.channels;
    spec.attribute("compression", "zip");
    // No timestamps: the same data must give the same bytes. (OpenImageIO
    // stamps the time of writing unless DateTime is set.)
    spec.attribute("DateTime", "2005:01:01 00:00:00");
    return spec;
}

}  // namespace

void writeExr(const fs::path& path, const FloatImage& img) {
    writeWith(path, "openexr", exrSpec(img), img.pixels.data());
}

void writeExrBand(const fs::path& path, const ImageBand& band) {
    TURF_CHECK(band.y0 >= 0 && band.y0 + band.rows.height <= band.fullHeight, "a band outside its image");
    OIIO::ImageSpec spec = exrSpec(band.rows);
    spec.y = band.y0;
    spec.full_x = spec.full_y = 0;
    spec.full_width = band.rows.width;
    spec.full_height = band.fullHeight;
    for (const auto& [key, value] : band.attributes) spec.attribute(key, value);
    writeWith(path, "openexr", spec, band.rows.pixels.data());
}

// OpenEXR trusts the sizes in a header: one attribute claiming 1.9 GB in a
// 272-byte file (found by fuzz_exr) kept it busy for 12 s and 2 GB before it
// failed. The header is walked here first — magic, version, then attributes
// (name, type, size, value) up to the terminating zero — and any size past
// the end of the file is refused at once.
void checkExrHeader(const fs::path& path, const std::string& field) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path.string(), field, "cannot be opened");
    f.seekg(0, std::ios::end);
    const std::int64_t size = std::int64_t(f.tellg());
    f.seekg(0);
    unsigned char head[8] = {};
    f.read(reinterpret_cast<char*>(head), 8);
    if (!f || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 || head[3] != 0x01)
        throw InputError(path.string(), field, "is not an OpenEXR file (no EXR magic number)");
    if (head[5] & 0x10)
        throw InputError(path.string(), field, "is a multi-part EXR; turf writes single-part files");
    auto readString = [&](const char* what) {
        std::string s;
        for (char c; f.get(c) && c != '\0';) {
            s += c;
            if (s.size() > 255)
                throw InputError(path.string(), field, std::string("EXR header: ") + what + " too long");
        }
        if (!f) throw InputError(path.string(), field, "EXR header is truncated");
        return s;
    };
    for (int attributes = 0;; ++attributes) {
        if (f.peek() == 0) return;  // the end of the header
        const std::string name = readString("attribute name");
        const std::string type = readString("attribute type");
        unsigned char b[4] = {};
        f.read(reinterpret_cast<char*>(b), 4);
        const std::int64_t n =
            std::int64_t(std::int32_t(std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                                      std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24));
        const std::int64_t left = size - std::int64_t(f.tellg());
        if (!f || n < 0 || n > left)
            throw InputError(path.string(), field,
                             "EXR header attribute \"" + name + "\" (" + type + ") claims " +
                                 std::to_string(n) + " bytes; " +
                                 std::to_string(std::max<std::int64_t>(left, 0)) + " are left in the file");
        f.seekg(n, std::ios::cur);
        if (attributes > 1000) throw InputError(path.string(), field, "EXR header has too many attributes");
    }
}

namespace {

// width, height or channels < 0: whatever the file has (within kMaxExrValues).
FloatImage readExrChecked(const fs::path& path, int width, int height, int channels, const std::string& field,
                          ImageBand* band = nullptr) {
    checkExrHeader(path, field);
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw InputError(path.string(), field, "is not a readable EXR image");
    const OIIO::ImageSpec& spec = in->spec();
    const bool sized = width >= 0 && height >= 0 && channels >= 0;
    if (sized && (spec.width != width || spec.height != height || spec.nchannels != channels))
        throw InputError(path.string(), field,
                         "has size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                             std::to_string(spec.nchannels) + ", expected " + std::to_string(width) + "x" +
                             std::to_string(height) + "x" + std::to_string(channels));
    const std::uint64_t values = std::uint64_t(std::max(spec.width, 0)) *
                                 std::uint64_t(std::max(spec.height, 0)) *
                                 std::uint64_t(std::max(spec.nchannels, 0));
    if (!sized && (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || values > kMaxExrValues))
        throw InputError(path.string(), field,
                         "has size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                             std::to_string(spec.nchannels) + "; turf reads 1 to " +
                             std::to_string(kMaxExrValues) + " values");
    if (band) {
        band->y0 = spec.y;
        band->fullHeight = spec.full_height;
        if (spec.x != 0 || spec.full_x != 0 || spec.full_y != 0 || spec.full_width != spec.width ||
            spec.y < 0 || spec.y + spec.height > spec.full_height)
            throw InputError(path.string(), field,
                             "is not a band of rows: data window x " + std::to_string(spec.x) + ", y " +
                                 std::to_string(spec.y) + ", " + std::to_string(spec.width) + "x" +
                                 std::to_string(spec.height) + " in a " + std::to_string(spec.full_width) +
                                 "x" + std::to_string(spec.full_height) + " image");
        band->attributes.clear();
        for (const auto& p : spec.extra_attribs)
            if (p.type() == OIIO::TypeDesc::STRING)
                band->attributes.push_back({p.name().string(), p.get_string()});
    }
    FloatImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.channelnames;
    img.pixels.resize(values);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
        throw InputError(path.string(), field, "cannot be decoded: " + in->geterror());
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
        if (!std::isfinite(img.pixels[i]))
            throw InputError(path.string(), field,
                             "holds a non-finite value at element " + std::to_string(i));
    return img;
}

}  // namespace

FloatImage readExr(const fs::path& path, int width, int height, int channels, const std::string& field) {
    return readExrChecked(path, width, height, channels, field);
}

FloatImage readExr(const fs::path& path, const std::string& field) {
    return readExrChecked(path, -1, -1, -1, field);
}

ImageBand readExrBand(const fs::path& path, const std::string& field) {
    ImageBand band;
    band.rows = readExrChecked(path, -1, -1, -1, field, &band);
    return band;
}

FloatImage firstChannels(const FloatImage& img, int n) {
    const int nc = int(img.channels.size());
    TURF_CHECK(n >= 1 && n <= nc, "asked for more channels than the image has");
    FloatImage out{img.width, img.height, {img.channels.begin(), img.channels.begin() + n}, {}};
    out.pixels.resize(std::size_t(img.width) * img.height * n);
    for (std::size_t p = 0; p < std::size_t(img.width) * img.height; ++p)
        for (int c = 0; c < n; ++c) out.pixels[p * n + c] = img.pixels[p * nc + c];
    return out;
}

unsigned char encodeSrgb8(float linear) {
    float c = std::isfinite(linear) ? std::fmin(std::fmax(linear, 0.0f), 1.0f) : 0.0f;
    float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(s * 255.0f));
}

void writePngSrgb(const fs::path& path, const FloatImage& img) {
    const int nc = int(img.channels.size());
    TURF_CHECK(nc >= 3, "a PNG needs three colour channels");
    std::vector<unsigned char> rgb(std::size_t(img.width) * img.height * 3);
    for (std::size_t p = 0; p < std::size_t(img.width) * img.height; ++p)
        for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = encodeSrgb8(img.pixels[p * nc + c]);
    OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
    writeWith(path, "png", spec, rgb.data());
}

ImageFormat checkImageOutput(const std::filesystem::path& path, const std::string& field) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".png" && ext != ".exr")
        throw InputError(path.string(), field,
                         ext.empty()
                             ? "has no extension; turf writes .png (8-bit sRGB) or .exr (linear float)"
                             : "\"" + ext +
                                   "\" is not an image turf writes (.png: 8-bit sRGB, "
                                   ".exr: linear float)");
    const std::filesystem::path parent = path.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
        throw InputError(path.string(), field, "its folder does not exist");
    if (std::filesystem::is_directory(path)) throw InputError(path.string(), field, "is a folder");
    return ext == ".png" ? ImageFormat::Png : ImageFormat::Exr;
}

void writeImage(const std::filesystem::path& path, const FloatImage& img, const std::string& field) {
    if (checkImageOutput(path, field) == ImageFormat::Png)
        writePngSrgb(path, img);
    else
        writeExr(path, img);
}

}  // namespace turf
