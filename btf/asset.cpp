#include "btf/asset.h"

#include <cmath>

#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"

namespace turf {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* kManifest = "manifest.json";
// Bounds checked before anything is allocated.
const int kMaxSide = 4096;
const long long kMaxFloats = 1LL << 29;  // 2 GiB of floats in one data file

std::string manifestText(const json& j) {
    return j.dump(2) + "\n";
}

struct DataFile {
    std::string name;
    int width, height, channels;
};

std::vector<DataFile> dataFiles(int w, int h, int views, int images, const std::array<int, 3>& counts,
                                bool withImages) {
    std::vector<DataFile> f;
    f.push_back({"mean.exr", w, h, 3});
    for (int c = 0; c < 3; ++c) {
        f.push_back({std::string("eigen_") + kChannelNames[c] + ".exr", w, h * counts[c], 1});
        f.push_back({std::string("weights_") + kChannelNames[c] + ".exr", counts[c], images, 1});
    }
    f.push_back({"depth.exr", w, h * views, 1});
    if (withImages) f.push_back({"images.exr", w, h * images, 3});
    return f;
}

FloatImage asImage(int w, int h, std::vector<std::string> ch, const std::vector<float>& px) {
    return FloatImage{w, h, std::move(ch), px};
}

}  // namespace

void saveAsset(const BtfAsset& a, const fs::path& dir) {
    fs::path tmp = temporarySibling(dir);
    fs::create_directories(tmp);
    try {
        const int T = a.texels(), M = a.numImages();
        std::array<int, 3> counts{a.channels[0].count, a.channels[1].count, a.channels[2].count};
        bool withImages = !a.images.empty();
        auto files = dataFiles(a.width, a.height, a.views.size(), M, counts, withImages);
        std::vector<std::vector<float>> payload;
        payload.push_back(a.mean);
        for (int c = 0; c < 3; ++c) {
            payload.push_back(a.channels[c].eigen);
            payload.push_back(a.channels[c].weights);
        }
        payload.push_back(a.depth);
        if (withImages) payload.push_back(a.images);
        TURF_CHECK(T > 0 && M > 0, "empty asset");

        json m;
        m["format"] = kAssetFormat;
        m["version"] = kAssetVersion;
        m["width"] = a.width;
        m["height"] = a.height;
        m["views"] = toJson(a.views);
        m["lights"] = toJson(a.lights);
        m["image_index"] = "light * views + view";
        m["tile"] = a.tile;
        m["bake"] = a.bake;
        for (int c = 0; c < 3; ++c) {
            json cj;
            cj["coefficients"] = a.channels[c].count;
            cj["spectrum"] = a.channels[c].spectrum;
            cj["rmse"] = a.channels[c].rmse;
            cj["energy"] = a.channels[c].energy;
            m["channels"][kChannelNames[c]] = cj;
        }
        for (std::size_t i = 0; i < files.size(); ++i) {
            const DataFile& f = files[i];
            std::vector<std::string> names;
            if (f.channels == 3)
                names = (f.name == "mean.exr") ? std::vector<std::string>{"Y", "Cb", "Cr"}
                                               : std::vector<std::string>{"R", "G", "B"};
            else
                names = {"Y"};
            writeExr(tmp / f.name, asImage(f.width, f.height, names, payload[i]));
            std::string bytes = readFileBytes(tmp / f.name);
            m["files"][f.name] = {{"width", f.width},
                                  {"height", f.height},
                                  {"channels", f.channels},
                                  {"bytes", bytes.size()},
                                  {"xxh64", checksumHex(bytes.data(), bytes.size())}};
        }
        std::string body = manifestText(m);
        m["checksum"] = checksumHex(body.data(), body.size());
        writeFileAtomic(tmp / kManifest, manifestText(m));
        commitPath(tmp, dir);
    } catch (...) {
        std::error_code ec;
        fs::remove_all(tmp, ec);
        throw;
    }
}

namespace {

json readManifest(const fs::path& dir, bool verify) {
    const std::string file = (dir / kManifest).string();
    if (!fs::is_directory(dir)) throw InputError(dir.string(), "(folder)", "is not a BTF asset folder");
    std::string text = readFileBytes(dir / kManifest);
    json m;
    try {
        m = json::parse(text);
    } catch (const json::exception& e) {
        throw InputError(file, "(json)", std::string("is not valid JSON: ") + e.what());
    }
    if (!m.is_object()) throw InputError(file, "(json)", "is not a JSON object");
    if (!m.contains("format") || m["format"] != kAssetFormat)
        throw InputError(file, "format", std::string("is not \"") + kAssetFormat + "\"");
    if (!m.contains("version") || m["version"] != kAssetVersion)
        throw InputError(file, "version",
                         "is not " + std::to_string(kAssetVersion) + " (the version this turf reads)");
    if (!verify) return m;
    if (manifestText(m) != text)
        throw InputError(file, "(text)", "is not in the exact form turf writes (was it edited by hand?)");
    if (!m.contains("checksum") || !m["checksum"].is_string()) throw InputError(file, "checksum", "missing");
    json body = m;
    body.erase("checksum");
    std::string bt = manifestText(body);
    if (checksumHex(bt.data(), bt.size()) != m["checksum"].get<std::string>())
        throw InputError(file, "checksum", "does not match the manifest's contents");
    return m;
}

}  // namespace

json loadManifest(const fs::path& dir) {
    return readManifest(dir, true);
}

namespace {

int getInt(const json& m, const std::string& file, const std::string& key, int lo, int hi) {
    if (!m.contains(key) || !m[key].is_number_integer())
        throw InputError(file, key, "missing or not an integer");
    long long v = m[key].get<long long>();
    if (v < lo || v > hi)
        throw InputError(
            file, key,
            "is " + std::to_string(v) + ", outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
}

}  // namespace

namespace {

BtfAsset readAsset(const fs::path& dir, bool withImages, bool verify) {
    json m = readManifest(dir, verify);
    const std::string file = (dir / kManifest).string();
    BtfAsset a;
    a.width = getInt(m, file, "width", 1, kMaxSide);
    a.height = getInt(m, file, "height", 1, kMaxSide);
    if (!m.contains("views")) throw InputError(file, "views", "missing");
    if (!m.contains("lights")) throw InputError(file, "lights", "missing");
    a.views = directionSetFromJson(m["views"], file, "views");
    a.lights = directionSetFromJson(m["lights"], file, "lights");
    a.tile = m.value("tile", json::object());
    a.bake = m.value("bake", json::object());
    const long long T = a.texels(), M = a.numImages();
    std::array<int, 3> counts{};
    for (int c = 0; c < 3; ++c) {
        std::string key = std::string("channels.") + kChannelNames[c];
        if (!m.contains("channels") || !m["channels"].contains(kChannelNames[c]))
            throw InputError(file, key, "missing");
        const json& cj = m["channels"][kChannelNames[c]];
        counts[c] = getInt(cj, file, "coefficients", 1, int(std::min<long long>(M, T)));
        if ((long long)counts[c] * T > kMaxFloats)
            throw InputError(file, key + ".coefficients", "makes the eigen-textures too large");
        ChannelBasis& b = a.channels[c];
        b.count = counts[c];
        try {
            b.spectrum = cj.at("spectrum").get<std::vector<double>>();
            b.rmse = cj.at("rmse").get<double>();
            b.energy = cj.at("energy").get<double>();
        } catch (const json::exception&) {
            throw InputError(file, key, "spectrum, rmse or energy missing or mistyped");
        }
    }
    if (M * T * 3 > kMaxFloats) throw InputError(file, "views", "too many images for one asset");
    bool hasImages = m.contains("files") && m["files"].contains("images.exr");
    if (withImages && !hasImages)
        throw InputError(file, "files.images.exr",
                         "missing: this asset was baked without its uncompressed images");
    auto files = dataFiles(a.width, a.height, a.views.size(), int(M), counts, withImages);
    std::vector<FloatImage> data;
    for (const DataFile& f : files) {
        std::string key = "files." + f.name;
        fs::path path = dir / f.name;
        if (!m.contains("files") || !m["files"].contains(f.name)) throw InputError(file, key, "missing");
        const json& fj = m["files"][f.name];
        if (fj.value("width", -1) != f.width || fj.value("height", -1) != f.height ||
            fj.value("channels", -1) != f.channels)
            throw InputError(file, key, "size disagrees with the manifest's sizes");
        if (!fs::exists(path)) throw InputError(path.string(), "(file)", "missing");
        std::uintmax_t size = fs::file_size(path);
        if (size != fj.value("bytes", std::uintmax_t(0)))
            throw InputError(path.string(), "(file)",
                             "is " + std::to_string(size) + " bytes, the manifest says " +
                                 std::to_string(fj.value("bytes", 0ull)) + " (truncated?)");
        std::string bytes = readFileBytes(path);
        if (verify && checksumHex(bytes.data(), bytes.size()) != fj.value("xxh64", std::string()))
            throw InputError(path.string(), "(checksum)",
                             "does not match the manifest: the file was changed");
        data.push_back(readExr(path, f.width, f.height, f.channels, f.name));
    }
    a.mean = std::move(data[0].pixels);
    for (int c = 0; c < 3; ++c) {
        a.channels[c].eigen = std::move(data[1 + 2 * c].pixels);
        a.channels[c].weights = std::move(data[2 + 2 * c].pixels);
        // F' = U^T (F - mean): every coefficient sums to zero over the images.
        const ChannelBasis& b = a.channels[c];
        double scale = 0;
        for (float w : b.weights) scale = std::max(scale, double(std::abs(w)));
        for (int i = 0; i < b.count; ++i) {
            double s = 0;
            for (long long k = 0; k < M; ++k) s += double(b.weights[k * b.count + i]);
            if (std::abs(s) > 1e-3 * std::max(1.0, scale) * std::sqrt(double(M)))
                throw InputError((dir / (std::string("weights_") + kChannelNames[c] + ".exr")).string(),
                                 "coefficient " + std::to_string(i),
                                 "does not sum to zero over the images (not a mean-adjusted PCA)");
        }
    }
    a.depth = std::move(data[7].pixels);
    for (std::size_t i = 0; i < a.depth.size(); ++i)
        if (a.depth[i] != -1.0f && !(a.depth[i] >= 0.0f))
            throw InputError((dir / "depth.exr").string(), "texel " + std::to_string(i),
                             "is neither a distance >= 0 nor the sentinel -1");
    if (withImages) a.images = std::move(data[8].pixels);
    return a;
}

}  // namespace

BtfAsset loadAsset(const fs::path& dir, bool withImages) {
    return readAsset(dir, withImages, true);
}
BtfAsset loadAssetUnchecked(const fs::path& dir) {
    return readAsset(dir, false, false);
}

}  // namespace turf
