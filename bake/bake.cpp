#include "bake/bake.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>

#include <tbb/parallel_for.h>

#include "bake/acquisition.h"
#include "bake/pca.h"
#include "bake/tile.h"
#include "bake/view_file.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"
#include "base/measure.h"
#include "base/progress.h"
#include "btf/ycbcr.h"

namespace turf {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kPartFormat = "turf-bake-part";
constexpr int kPartVersion = 1;
constexpr const char* kPartManifest = "manifest.json";

// Keyed by the asset version too: a view of an older depth rule is never
// reused or merged.
std::string configChecksum(const BakeConfig& c) {
    std::string s = toJson(c).dump() + " v" + std::to_string(kAssetVersion);
    return checksumHex(s.data(), s.size());
}

// Everything of the asset but what the views and the compression give.
BtfAsset assetFrame(const BakeConfig& c) {
    BtfAsset a;
    a.width = c.width;
    a.height = c.height;
    a.views = makeDirectionSet(c.viewRings);
    a.lights = makeDirectionSet(c.lightRings);
    a.tile = toJson(c.tile);
    a.bake = toJson(c);
    a.record = bakeRecordFromJson(a.tile, a.bake, "bake config");  // what a loaded asset would carry
    const int T = a.texels(), M = a.numImages();
    for (int k = 0; k < 3; ++k)
        if (c.coefficients[k] > std::min(T, M))
            throw InputError("bake config", std::string("coefficients.") + kChannelNames[k],
                             "is " + std::to_string(c.coefficients[k]) + ", more than the " +
                                 std::to_string(std::min(T, M)) + " the BTF matrix has");
    return a;
}

// The acquired views, in memory (bakeInMemory) or in view files (a merge).
struct AcquiredViews {
    int lights = 0, texels = 0;
    std::vector<ViewImages> memory;
    std::vector<fs::path> files;
    // Texels [t0, t0 + n) of every light image of view v (view_file.h's layout).
    void rgb(int v, int t0, int n, float* out) const {
        if (!files.empty()) return readViewRgb(files[v], lights, texels, t0, n, out);
        const std::vector<float>& src = memory[v].rgb;
        for (int l = 0; l < lights; ++l)
            std::memcpy(out + std::size_t(l) * n * 3, src.data() + (std::size_t(l) * texels + t0) * 3,
                        std::size_t(n) * 12);
    }
};

// Depth, sky (in YCbCr) and, when asked, the raw images of view v.
void placeView(BtfAsset& a, const BakeConfig& c, int v, const ViewImages& img) {
    const int T = a.texels();
    if (a.depth.empty()) {
        a.depth.assign(std::size_t(a.views.size()) * T, -1.0f);
        a.sky.assign(std::size_t(a.views.size()) * T * 3, 0.0f);
        if (c.storeImages) a.images.assign(std::size_t(a.numImages()) * T * 3, 0.0f);
    }
    std::copy(img.depth.begin(), img.depth.end(), a.depth.begin() + std::size_t(v) * T);
    for (int t = 0; t < T; ++t) {
        const float* rgb = &img.sky[std::size_t(t) * 3];
        auto ycc = rgbToYcbcr(rgb[0], rgb[1], rgb[2]);
        for (int k = 0; k < 3; ++k) a.sky[(std::size_t(v) * T + t) * 3 + k] = ycc[k];
    }
    if (c.storeImages)
        for (int l = 0; l < a.lights.size(); ++l)
            std::copy_n(img.rgb.begin() + std::ptrdiff_t(l) * T * 3, std::size_t(T) * 3,
                        a.images.begin() + std::ptrdiff_t(a.imageIndex(l, v)) * T * 3);
}

// Compression (paper §3.2): the PCA of the YCbCr BTF matrix, streamed from
// the views a block at a time.
void compress(BtfAsset& a, const BakeConfig& c, const AcquiredViews& views, bool showProgress) {
    const int T = a.texels(), M = a.numImages(), nV = a.views.size(), nL = a.lights.size();
    BtfMatrixBlocks F;
    F.texels = T;
    F.images = M;
    F.channels = 3;
    F.rows = [&](int t0, int n, std::vector<std::vector<float>>& out) {
        out.resize(3);
        for (auto& o : out) o.resize(std::size_t(n) * M);
        tbb::parallel_for(0, nV, [&](int v) {
            std::vector<float> rgb(std::size_t(nL) * n * 3);
            views.rgb(v, t0, n, rgb.data());
            for (int l = 0; l < nL; ++l) {
                const int m = a.imageIndex(l, v);
                for (int i = 0; i < n; ++i) {
                    const float* p = &rgb[(std::size_t(l) * n + i) * 3];
                    auto ycc = rgbToYcbcr(p[0], p[1], p[2]);
                    for (int k = 0; k < 3; ++k) out[k][std::size_t(i) * M + m] = ycc[k];
                }
            }
        });
    };
    F.groups = nV;
    F.columns = [&](int v, std::vector<int>& images, std::vector<std::vector<float>>& out) {
        std::vector<float> rgb(std::size_t(nL) * T * 3);
        views.rgb(v, 0, T, rgb.data());
        images.resize(nL);
        out.resize(3);
        for (auto& o : out) o.resize(std::size_t(nL) * T);
        for (int l = 0; l < nL; ++l) {
            images[l] = a.imageIndex(l, v);
            for (int t = 0; t < T; ++t) {
                const float* p = &rgb[(std::size_t(l) * T + t) * 3];
                auto ycc = rgbToYcbcr(p[0], p[1], p[2]);
                for (int k = 0; k < 3; ++k) out[k][std::size_t(l) * T + t] = ycc[k];
            }
        }
    };
    Progress progress(showProgress, 1, "merge: compressing", "block");
    std::vector<PcaResult> p =
        computePca(F, {c.coefficients[0], c.coefficients[1], c.coefficients[2]}, [&](int done, int total) {
            progress.setTotal(total);
            progress.update(done, 0);
        });
    progress.finish();
    a.mean.assign(std::size_t(T) * 3, 0.0f);
    for (int k = 0; k < 3; ++k) {
        for (int t = 0; t < T; ++t) a.mean[std::size_t(t) * 3 + k] = p[k].mean[t];
        ChannelBasis& b = a.channels[k];
        b.count = c.coefficients[k];
        b.eigen = std::move(p[k].eigen);
        b.weights = std::move(p[k].weights);
        b.spectrum = std::move(p[k].spectrum);
        b.rmse = p[k].rmse;
        b.energy = p[k].energy;
    }
}

// A manifest's field of one JSON type, or an InputError naming it.
std::string stringField(const json& m, const std::string& where, const char* key) {
    const auto it = m.find(key);
    if (it == m.end() || !it->is_string()) throw InputError(where, key, "missing or not a string");
    return it->get<std::string>();
}
long long integerField(const json& m, const std::string& where, const char* key) {
    const auto it = m.find(key);
    if (it == m.end() || !it->is_number_integer()) throw InputError(where, key, "missing or not an integer");
    return it->get<long long>();
}

// A part folder may hold only a part's own files (it is cleared on a fresh run).
bool isPartFile(const std::string& name) {
    return name == kPartManifest || name == "timing.json" ||
           (name.rfind("view_", 0) == 0 && name.size() > 4 &&
            name.compare(name.size() - 4, 4, ".bin") == 0) ||
           name.find(".tmp-") != std::string::npos;
}

// Makes `part` ready for a shard: created, or cleared of an earlier run's
// files (with `resume`, this shard's views stay). A folder that holds
// anything else is refused.
void preparePartFolder(const fs::path& part, Shard shard, int nV, bool resume) {
    std::error_code ec;
    if (fs::exists(part)) {
        if (!fs::is_directory(part)) throw InputError(part.string(), "-o", "exists and is not a folder");
        for (const auto& e : fs::directory_iterator(part))
            if (!isPartFile(e.path().filename().string()))
                throw InputError(part.string(), "-o",
                                 "holds " + e.path().filename().string() +
                                     ", which is not a bake part's file; choose another folder");
        // The manifest goes first: a part without one is unfinished.
        fs::remove(part / kPartManifest, ec);
        // Without --resume nothing is kept; with it, only this shard's views.
        for (const auto& e : fs::directory_iterator(part)) {
            const std::string name = e.path().filename().string();
            int v = -1;
            const bool ours = std::sscanf(name.c_str(), "view_%d.bin", &v) == 1 && v >= 0 && v < nV &&
                              shard.holds(v) && name == viewFileName(v);
            if (!resume || !ours) fs::remove(e.path(), ec);
        }
    }
    fs::create_directories(part);
}

// The merge replaces `dir` only when it is an asset (or absent), and never
// a part or a folder around one.
void checkMergeOutput(const fs::path& dir, const std::vector<fs::path>& parts) {
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(dir, ec);
    for (const fs::path& part : parts) {
        const fs::path p = fs::weakly_canonical(part, ec);
        auto inside = [](const fs::path& a, const fs::path& b) {  // a within b, or b itself
            auto [ai, bi] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
            return bi == b.end();
        };
        if (inside(out, p) || inside(p, out))
            throw InputError(dir.string(), "-o",
                             "is, or holds, the part " + part.string() + "; write the asset elsewhere");
    }
    if (fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) {
        const json m = fs::is_regular_file(dir / "manifest.json", ec)
                           ? json::parse(readFileBytes(dir / "manifest.json"), nullptr, false)
                           : json();
        if (!m.is_object() || !m.contains("format") || m["format"] != kAssetFormat)
            throw InputError(dir.string(), "-o",
                             "exists and is not a turf asset; turf replaces only an asset folder");
    } else if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
        throw InputError(dir.string(), "-o", "exists and is not a folder");
    }
}

}  // namespace

BakeStats bakeShard(const BakeConfig& c, Shard shard, const fs::path& part, const BakeOptions& opt) {
    const BtfAsset a = assetFrame(c);  // refuses a bad config before any tracing
    const int T = a.texels(), nV = a.views.size(), nL = a.lights.size();
    const std::string configSum = configChecksum(c);
    if (shard.count > nV)
        throw InputError(
            "--shard", shard.name(),
            "N is more than the bake's " + std::to_string(nV) + " views: some shards would hold no view");
    try {
        preparePartFolder(part, shard, nV, opt.resume);
    } catch (const fs::filesystem_error& e) {
        throw InputError(part.string(), "-o", std::string("cannot be prepared: ") + e.code().message());
    }

    BakeStats st;
    TileMesh mesh = makeTileMesh(c.tile);
    Acquisition acq(c, mesh, a.views, a.lights);
    std::vector<int> mine;
    for (int v = 0; v < nV; ++v)
        if (shard.holds(v)) mine.push_back(v);
    const std::string label = shard.count > 1 ? "bake " + shard.name() : "bake";
    Progress progress(opt.progress, int(mine.size()), label, "view");
    json views = json::array();
    auto t0 = Clock::now();
    for (std::size_t i = 0; i < mine.size(); ++i) {
        const int v = mine[i];
        if (int(i) == opt.interruptAfterViews) throw Interrupted();
        throwIfInterrupted();
        const fs::path file = part / viewFileName(v);
        ViewImages img;
        std::string sum;
        if (opt.resume && readViewFile(file, configSum, v, nL, T, img, &sum).empty()) {
            ++st.viewsReused;
        } else {
            img = acq.renderView(v);
            throwIfInterrupted();  // a view cut short is never kept
            sum = writeViewFile(file, configSum, v, img);
            ++st.viewsTraced;
        }
        views.push_back({{"view", v}, {"file", viewFileName(v)}, {"checksum", sum}});
        progress.update(int(i) + 1, acq.raysTraced());
    }
    progress.finish();
    st.acquisitionSeconds = secondsSince(t0);
    st.rays = acq.raysTraced();
    // No times or counts in the manifest: a re-run writes the same bytes.
    json m = {{"format", kPartFormat},        {"version", kPartVersion}, {"asset_version", kAssetVersion},
              {"shard", shard.index},         {"shards", shard.count},   {"views_in_bake", nV},
              {"config_checksum", configSum}, {"config", toJson(c)},     {"views", views}};
    writeFileAtomic(part / kPartManifest, m.dump(1) + "\n");
    json timing = {{"acquisition_seconds", st.acquisitionSeconds},
                   {"rays", st.rays},
                   {"views_traced", st.viewsTraced},
                   {"views_reused", st.viewsReused}};
    writeFileAtomic(part / "timing.json", timing.dump(2) + "\n");
    return st;
}

namespace {

// The parts' manifests, checked: one bake (the same config, untouched),
// every view exactly once.
struct PartManifests {
    BakeConfig config;
    std::string configSum;
    int views = -1;
    std::map<int, std::pair<fs::path, std::string>> owner;  // view -> (part, checksum)
};

PartManifests readPartManifests(const std::vector<fs::path>& parts) {
    PartManifests pm;
    BakeConfig& c = pm.config;
    std::string& configSum = pm.configSum;
    int& nV = pm.views;
    auto& owner = pm.owner;
    for (const fs::path& part : parts) {
        const fs::path mf = part / kPartManifest;
        const std::string where = mf.string();
        std::error_code ec;
        if (!fs::is_regular_file(mf, ec))
            throw InputError(
                part.string(), kPartManifest,
                fs::is_directory(part, ec)
                    ? "missing: the shard has not finished (run it again, with --resume to keep its "
                      "views)"
                    : "the part folder does not exist");
        const json m = json::parse(readFileBytes(mf), nullptr, false);
        if (!m.is_object()) throw InputError(where, "(file)", "is not JSON, or not an object");
        if (stringField(m, where, "format") != kPartFormat)
            throw InputError(where, "format", "is not a turf bake part's manifest");
        const long long version = integerField(m, where, "version"),
                        asset = integerField(m, where, "asset_version");
        if (version != kPartVersion || asset != kAssetVersion)
            throw InputError(where, "version",
                             "was written by another turf version (part " + std::to_string(version) +
                                 ", asset " + std::to_string(asset) + "; this turf writes " +
                                 std::to_string(kPartVersion) + ", " + std::to_string(kAssetVersion) + ")");
        if (!m.contains("config") || !m["config"].is_object())
            throw InputError(where, "config", "missing or not an object");
        if (!m.contains("views") || !m["views"].is_array())
            throw InputError(where, "views", "missing or not an array");
        BakeConfig pc = bakeConfigFromJson(m["config"], where + " (config)", BakeConfig{});
        const std::string sum = configChecksum(pc);
        if (stringField(m, where, "config_checksum") != sum)
            throw InputError(where, "config_checksum",
                             "does not match its config (the manifest was changed)");
        if (configSum.empty()) {
            c = pc;
            configSum = sum;
            nV = makeDirectionSet(c.viewRings).size();
        } else if (sum != configSum) {
            throw InputError(where, "config",
                             "belongs to another bake (config checksum " + sum + "; " + parts[0].string() +
                                 " has " + configSum + ")");
        }
        for (const json& e : m["views"]) {
            const bool wellFormed = e.is_object() && e.contains("view") && e["view"].is_number_integer() &&
                                    e.contains("checksum") && e["checksum"].is_string();
            const long long v = wellFormed ? e["view"].get<long long>() : -1;
            if (v < 0 || v >= nV)
                throw InputError(
                    where, "views",
                    "holds an entry that is not a view of this bake: " + e.dump().substr(0, 120));
            auto [it, fresh] = owner.try_emplace(int(v), part, e["checksum"].get<std::string>());
            if (!fresh)
                throw InputError(where, "views",
                                 "view " + std::to_string(v) + " is also in " + it->second.first.string() +
                                     " (every view must be in exactly one part)");
        }
    }
    if (int(owner.size()) != nV) {
        const MissingItems missing = missingItems(nV, [&](int v) { return owner.count(v) > 0; });
        throw InputError("bake", "--merge",
                         std::to_string(missing.count) + " of the bake's " + std::to_string(nV) +
                             " views are in no part (views " + missing.first + "): merge every shard's part");
    }
    return pm;
}

// The parts' own times and ray counts, summed into st (informational: a
// part without its timing.json, or with a value of the wrong type, adds
// nothing).
void addPartTimings(const std::vector<fs::path>& parts, BakeStats& st) {
    // Wall-clock times and ray counts are not part of the asset (a resumed
    // or sharded bake gives the same bytes): the parts' sums go to timing.json.
    for (const fs::path& part : parts) {
        std::error_code ec;
        if (!fs::is_regular_file(part / "timing.json", ec)) continue;
        json t = json::parse(readFileBytes(part / "timing.json"), nullptr, false);
        if (!t.is_object()) continue;
        // Informational: a value of the wrong type is skipped, never fatal.
        auto number = [&](const char* key) {
            const auto it = t.find(key);
            return it != t.end() && it->is_number() ? it->get<double>() : 0.0;
        };
        st.acquisitionSeconds += number("acquisition_seconds");
        st.rays += std::uint64_t(std::max(0.0, number("rays")));
        st.viewsTraced += int(number("views_traced"));
        st.viewsReused += int(number("views_reused"));
    }
}

}  // namespace

BakeStats mergeShards(const std::vector<fs::path>& parts, const fs::path& dir, const BakeOptions& opt) {
    if (parts.empty()) throw InputError("bake", "--merge", "names no part");
    checkMergeOutput(dir, parts);
    for (std::size_t i = 0; i < parts.size(); ++i)
        for (std::size_t j = 0; j < i; ++j) {
            std::error_code ec;
            if (fs::equivalent(parts[i], parts[j], ec))
                throw InputError(parts[i].string(), "--merge", "is given twice");
        }
    // 1. The manifests: one bake, every view exactly once.
    const PartManifests pm = readPartManifests(parts);
    const BakeConfig& c = pm.config;
    const std::string& configSum = pm.configSum;
    const int nV = pm.views;
    const auto& owner = pm.owner;

    // 2. Every view file whole and the one its manifest names.
    BtfAsset a = assetFrame(c);
    const int T = a.texels(), nL = a.lights.size();
    AcquiredViews views;
    views.lights = nL;
    views.texels = T;
    std::vector<fs::file_time_type> checkedAt;  // each view file's time when it was checked
    auto t0 = Clock::now();
    {
        Progress progress(opt.progress, nV, "merge: checking", "view");
        for (int v = 0; v < nV; ++v) {
            throwIfInterrupted();
            const fs::path file = owner.at(v).first / viewFileName(v);
            ViewImages img;
            std::string sum;
            const std::string wrong = readViewFile(file, configSum, v, nL, T, img, &sum);
            if (!wrong.empty()) throw InputError(file.string(), "view " + std::to_string(v), wrong);
            if (sum != owner.at(v).second)
                throw InputError(file.string(), "view " + std::to_string(v),
                                 "is not the file its part's manifest lists (checksum differs)");
            placeView(a, c, v, img);
            views.files.push_back(file);
            checkedAt.push_back(fs::last_write_time(file));
            progress.update(v + 1, 0);
        }
        progress.finish();
    }

    // 3. Compression, streamed from the view files, which must not change
    // meanwhile (a shard re-run writes the same bytes, but anew).
    compress(a, c, views, opt.progress);
    for (std::size_t v = 0; v < views.files.size(); ++v) {
        std::error_code ec;
        if (fs::last_write_time(views.files[v], ec) != checkedAt[v] || ec)
            throw InputError(views.files[v].string(), "view " + std::to_string(v),
                             "changed while the merge read it (a shard still running?); merge again");
    }
    BakeStats st;
    st.compressionSeconds = secondsSince(t0);
    throwIfInterrupted();
    saveAsset(a, dir);
    addPartTimings(parts, st);
    json timing = {{"acquisition_seconds", st.acquisitionSeconds},
                   {"compression_seconds", st.compressionSeconds},
                   {"rays", st.rays},
                   {"views_reused", st.viewsReused},
                   {"parts", parts.size()}};
    writeFileAtomic(dir / "timing.json", timing.dump(2) + "\n");
    return st;
}

BakeStats bakeAsset(const BakeConfig& c, const fs::path& dir, const BakeOptions& opt) {
    const fs::path partial = dir.string() + ".partial";
    BakeStats st = bakeShard(c, Shard{}, partial, opt);
    BakeStats merged = mergeShards({partial}, dir, opt);
    st.compressionSeconds = merged.compressionSeconds;
    std::error_code ec;
    fs::remove_all(partial, ec);
    return st;
}

BtfAsset bakeInMemory(const BakeConfig& c, BakeStats* stats) {
    BtfAsset a = assetFrame(c);
    TileMesh mesh = makeTileMesh(c.tile);
    Acquisition acq(c, mesh, a.views, a.lights);
    AcquiredViews views;
    views.lights = a.lights.size();
    views.texels = a.texels();
    BakeStats st;
    auto t0 = Clock::now();
    for (int v = 0; v < a.views.size(); ++v) {
        throwIfInterrupted();
        views.memory.push_back(acq.renderView(v));
        throwIfInterrupted();
        placeView(a, c, v, views.memory.back());
    }
    st.acquisitionSeconds = secondsSince(t0);
    st.rays = acq.raysTraced();
    st.viewsTraced = a.views.size();
    auto t1 = Clock::now();
    compress(a, c, views, false);
    st.compressionSeconds = secondsSince(t1);
    if (stats) *stats = st;
    return a;
}

}  // namespace turf
