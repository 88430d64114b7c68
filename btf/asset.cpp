#include "btf/asset.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/json_reader.h"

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
    f.push_back({"sky.exr", w, h * views, 3});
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
        payload.push_back(a.sky);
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
                names = (f.name == "mean.exr" || f.name == "sky.exr")
                            ? std::vector<std::string>{"Y", "Cb", "Cr"}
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
    if (!fs::exists(dir))
        throw InputError(dir.string(), "(folder)",
                         "does not exist (a BTF asset is a folder NAME.btf/ that turf bake writes)");
    if (!fs::is_directory(dir))
        throw InputError(dir.string(), "(folder)",
                         "is a file; a BTF asset is a folder NAME.btf/ that turf bake writes");
    if (!fs::exists(dir / kManifest))
        throw InputError(dir.string(), "(folder)",
                         std::string("is not a BTF asset: it has no ") + kManifest +
                             " (is it the folder turf bake wrote?)");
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
        throw InputError(
            file, "version",
            (m.contains("version") ? "is " + m["version"].dump() : std::string("is missing")) +
                "; this turf reads version " + std::to_string(kAssetVersion) +
                (m.contains("version") && m["version"].is_number() && m["version"] > kAssetVersion
                     ? " (the asset is newer than this turf: update turf)"
                     : " (version 2 added soil hits to the depth maps, version 3 the sky's part "
                       "alone): bake the asset again"));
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

BakeRecord bakeRecordFromJson(const json& tile, const json& bake, const std::string& file) {
    // Only the fields read here are checked; the rest of both records is
    // bakeConfigFromJson's (truth/ and lab/ read asset.bake through it).
    BakeRecord rec;
    JsonReader t(tile, file, "tile");
    rec.layerHeight = float(t.requiredNumber("layer_height", 0.01, 4.0));
    rec.blades = t.requiredInteger("blades", 0, 200000);
    JsonReader b(bake, file, "bake");
    rec.samplesPerTexel = b.requiredInteger("samples_per_texel", 1, 1024);
    JsonReader e = b.object("effects");
    rec.sun = e.requiredBoolean("sun");
    rec.shadows = e.requiredBoolean("shadows");
    rec.translucency = e.requiredBoolean("translucency");
    rec.soil = e.requiredBoolean("soil");
    rec.bounces = e.requiredInteger("bounces", 0, 8);
    rec.sky = e.requiredBoolean("sky");
    if (rec.sky) {
        auto sky = b.numbers<3>("sky_radiance", {0, 0, 0}, 0.0, 100.0, true);
        rec.skyRadiance = {float(sky[0]), float(sky[1]), float(sky[2])};
    }
    rec.turnedContext = b.choice("tiling", "periodic", {"periodic", "turned"}) == "turned";
    return rec;
}

BakeRecord bakeRecordOf(const BtfAsset& a) {
    return a.record ? *a.record : bakeRecordFromJson(a.tile, a.bake, "(asset built in memory)");
}

namespace {

BtfAsset readAsset(const fs::path& dir, bool withImages, bool verify) {
    json m = readManifest(dir, verify);
    const std::string file = (dir / kManifest).string();
    // Every number is checked before it is narrowed (base/json_reader.h).
    JsonReader r(m, file, "");
    BtfAsset a;
    a.width = r.requiredInteger("width", 1, kMaxSide);
    a.height = r.requiredInteger("height", 1, kMaxSide);
    if (!r.has("views")) throw InputError(file, "views", "missing");
    if (!r.has("lights")) throw InputError(file, "lights", "missing");
    a.views = directionSetFromJson(*r.raw("views"), file, "views");
    a.lights = directionSetFromJson(*r.raw("lights"), file, "lights");
    a.tile = r.has("tile") ? *r.raw("tile") : json::object();
    a.bake = r.has("bake") ? *r.raw("bake") : json::object();
    a.record = bakeRecordFromJson(a.tile, a.bake, file);
    const long long T = a.texels(), M = a.numImages();
    std::array<int, 3> counts{};
    JsonReader channels = r.object("channels");
    for (int c = 0; c < 3; ++c) {
        std::string key = std::string("channels.") + kChannelNames[c];
        if (!channels.has(kChannelNames[c])) throw InputError(file, key, "missing");
        JsonReader cj = channels.object(kChannelNames[c]);
        counts[c] = cj.requiredInteger("coefficients", 1, int(std::min<long long>(M, T)));
        if ((long long)counts[c] * T > kMaxFloats)
            throw InputError(file, key + ".coefficients", "makes the eigen-textures too large");
        ChannelBasis& b = a.channels[c];
        b.count = counts[c];
        // Singular values, RMS error and the kept fraction of the variance.
        b.spectrum = cj.numberList("spectrum", 0.0, 1e30, 0, std::size_t(1) << 20);
        b.rmse = cj.requiredNumber("rmse", 0.0, 1e30);
        b.energy = cj.requiredNumber("energy", 0.0, 1.01);
    }
    if (M * T * 3 > kMaxFloats) throw InputError(file, "views", "too many images for one asset");
    JsonReader filesJson = r.object("files");
    if (withImages && !filesJson.has("images.exr"))
        throw InputError(file, "files.images.exr",
                         "missing: this asset was baked without its uncompressed images");
    auto files = dataFiles(a.width, a.height, a.views.size(), int(M), counts, withImages);
    std::vector<FloatImage> data;
    for (const DataFile& f : files) {
        std::string key = "files." + f.name;
        fs::path path = dir / f.name;
        if (!filesJson.has(f.name)) throw InputError(file, key, "missing");
        JsonReader fj = filesJson.object(f.name);
        const int intMax = std::numeric_limits<int>::max();
        if (fj.requiredInteger("width", 0, intMax) != f.width ||
            fj.requiredInteger("height", 0, intMax) != f.height ||
            fj.requiredInteger("channels", 0, intMax) != f.channels)
            throw InputError(file, key, "size disagrees with the manifest's sizes");
        const std::int64_t manifestBytes = fj.requiredInteger64("bytes", 0, std::int64_t(1) << 50);
        const std::string manifestSum = fj.string("xxh64", "");
        if (!fs::exists(path)) throw InputError(path.string(), "(file)", "missing");
        std::uintmax_t size = fs::file_size(path);
        if (size != std::uintmax_t(manifestBytes))
            throw InputError(path.string(), "(file)",
                             "is " + std::to_string(size) + " bytes, the manifest says " +
                                 std::to_string(manifestBytes) + " (truncated?)");
        std::string bytes = readFileBytes(path);
        if (verify && checksumHex(bytes.data(), bytes.size()) != manifestSum)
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
    a.sky = std::move(data[8].pixels);
    for (std::size_t i = 0; i < a.sky.size(); ++i)
        if (!std::isfinite(a.sky[i]))
            throw InputError((dir / "sky.exr").string(), "texel " + std::to_string(i / 3),
                             "is not a finite number");
    if (withImages) a.images = std::move(data[9].pixels);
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
