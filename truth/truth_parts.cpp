#include "truth/truth_parts.h"

#include <cstring>
#include <map>

#include "base/error.h"
#include "base/files.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

constexpr const char* kKeyAttribute = "turf:truth";
constexpr const char* kShardAttribute = "turf:shard";

std::string attribute(const ImageBand& b, const char* name) {
    for (const auto& [k, v] : b.attributes)
        if (k == name) return v;
    return "";
}

std::string rowsText(int begin, int end) {
    return "rows " + std::to_string(begin) + " to " + std::to_string(end - 1);
}

}  // namespace

std::string truthKey(const std::string& sceneText, const std::string& bakeJson, int width, int height,
                     int spp, std::uint64_t seed, bool cull) {
    const std::string s = sceneText + "\n" + bakeJson + "\n" + std::to_string(width) + "x" +
                          std::to_string(height) + " spp " + std::to_string(spp) + " seed " +
                          std::to_string(seed) + (cull ? " cull" : " no-cull");
    return checksumHex(s.data(), s.size());
}

void writeTruthPart(const fs::path& path, const FloatImage& rows, Shard shard, int fullHeight,
                    const std::string& key) {
    ImageBand band;
    band.rows = rows;
    band.fullHeight = fullHeight;
    band.y0 = shard.band(fullHeight).first;
    band.attributes = {{kKeyAttribute, key}, {kShardAttribute, shard.name()}};
    writeExrBand(path, band);
}

FloatImage mergeTruthParts(const std::vector<fs::path>& parts) {
    if (parts.empty()) throw InputError("truth", "--merge", "names no part");
    std::string key;
    int N = 0, W = 0, H = 0;
    std::vector<std::string> channels;
    std::map<int, std::pair<fs::path, ImageBand>> bands;
    for (const fs::path& p : parts) {
        ImageBand b = readExrBand(p, "--merge");
        const std::string k = attribute(b, kKeyAttribute), sh = attribute(b, kShardAttribute);
        if (k.empty() || sh.empty())
            throw InputError(p.string(), kShardAttribute,
                             "missing: not a part of a sharded truth (`turf truth --shard I/N` writes them)");
        const Shard s = parseShard(sh, p.string() + ": " + kShardAttribute);
        if (key.empty()) {
            key = k;
            N = s.count;
            W = b.rows.width;
            H = b.fullHeight;
            channels = b.rows.channels;
        } else if (k != key) {
            throw InputError(p.string(), kKeyAttribute,
                             "belongs to another truth (scene, asset, size or sampling differ from " +
                                 parts[0].string() + ")");
        } else if (s.count != N) {
            throw InputError(
                p.string(), kShardAttribute,
                "is shard " + sh + "; " + parts[0].string() + " was split " + std::to_string(N) + " ways");
        }
        if (b.rows.width != W || b.fullHeight != H || b.rows.channels != channels)
            throw InputError(p.string(), "size", "differs from " + parts[0].string() + "'s");
        const auto [y0, y1] = s.band(H);
        if (b.y0 != y0 || b.rows.height != y1 - y0)
            throw InputError(p.string(), "data window",
                             "holds " + rowsText(b.y0, b.y0 + b.rows.height) + "; shard " + sh +
                                 "'s band is " + rowsText(y0, y1));
        auto [it, fresh] = bands.try_emplace(s.index, p, std::move(b));
        if (!fresh)
            throw InputError(p.string(), kShardAttribute,
                             "shard " + sh + " is also " + it->second.first.string());
    }
    if (int(bands.size()) != N) {
        const MissingItems missing = missingItems(N, [&](int i) { return bands.count(i) > 0; });
        int first = 0;
        while (bands.count(first)) ++first;
        const auto [y0, y1] = Shard{first, N}.band(H);
        throw InputError("truth", "--merge",
                         std::to_string(missing.count) + " of the " + std::to_string(N) +
                             " shards missing: shard " + missing.first + " (the first holds " +
                             rowsText(y0, y1) + ")");
    }
    FloatImage img;
    img.width = W;
    img.height = H;
    img.channels = channels;
    img.pixels.resize(std::size_t(W) * H * channels.size());
    for (const auto& [i, entry] : bands) {
        const ImageBand& b = entry.second;
        std::memcpy(img.pixels.data() + std::size_t(b.y0) * W * channels.size(), b.rows.pixels.data(),
                    b.rows.pixels.size() * sizeof(float));
    }
    return img;
}

}  // namespace turf
