#include "bake/bake.h"

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "bake/acquisition.h"
#include "bake/pca.h"
#include "bake/tile.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"
#include "base/progress.h"
#include "btf/ycbcr.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// A checkpoint is one view's images and depth as raw floats, framed by a
// magic, the config's checksum and a checksum of the payload.
const char kCheckpointMagic[8] = {'t', 'u', 'r', 'f', 'v', 'i', 'e', 'w'};

std::string checkpointName(int v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "view_%04d.bin", v);
    return buf;
}

void writeCheckpoint(const fs::path& p, const std::string& configSum, const ViewImages& img) {
    std::string bytes(kCheckpointMagic, 8);
    bytes += configSum;
    auto append = [&](const std::vector<float>& v) {
        std::uint64_t n = v.size();
        bytes.append(reinterpret_cast<const char*>(&n), 8);
        bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
    };
    append(img.rgb);
    append(img.depth);
    append(img.sky);
    bytes += checksumHex(bytes.data(), bytes.size());
    writeFileAtomic(p, bytes);
}

bool readCheckpoint(const fs::path& p, const std::string& configSum, std::size_t rgbSize,
                    std::size_t depthSize, ViewImages& img) {
    if (!fs::exists(p)) return false;
    std::string b = readFileBytes(p);
    std::size_t want = 8 + configSum.size() + 24 + (rgbSize + depthSize * 4) * 4 + 16;
    if (b.size() != want || std::memcmp(b.data(), kCheckpointMagic, 8) != 0) return false;
    if (b.compare(8, configSum.size(), configSum) != 0) return false;
    if (checksumHex(b.data(), b.size() - 16) != b.substr(b.size() - 16)) return false;
    std::size_t off = 8 + configSum.size();
    auto take = [&](std::vector<float>& v, std::size_t n) {
        std::uint64_t count;
        std::memcpy(&count, b.data() + off, 8);
        off += 8;
        if (count != n) return false;
        v.resize(n);
        std::memcpy(v.data(), b.data() + off, n * 4);
        off += n * 4;
        return true;
    };
    return take(img.rgb, rgbSize) && take(img.depth, depthSize) && take(img.sky, depthSize * 3);
}

struct Baked {
    BtfAsset asset;
    BakeStats stats;
};

Baked runBake(const BakeConfig& c, const fs::path* checkpoints, const BakeOptions& opt) {
    Baked out;
    BtfAsset& a = out.asset;
    a.width = c.width;
    a.height = c.height;
    a.views = makeDirectionSet(c.viewRings);
    a.lights = makeDirectionSet(c.lightRings);
    a.tile = toJson(c.tile);
    a.bake = toJson(c);
    a.record = bakeRecordFromJson(a.tile, a.bake, "bake config");  // what a loaded asset would carry
    const int T = a.texels(), nV = a.views.size(), nL = a.lights.size(), M = a.numImages();
    for (int k = 0; k < 3; ++k)
        if (c.coefficients[k] > std::min(T, M))
            throw InputError("bake config", std::string("coefficients.") + kChannelNames[k],
                             "is " + std::to_string(c.coefficients[k]) + ", more than the " +
                                 std::to_string(std::min(T, M)) + " the BTF matrix has");
    TileMesh mesh = makeTileMesh(c.tile);
    Acquisition acq(c, mesh, a.views, a.lights);
    // Keyed by the asset version too: a checkpoint of an older depth rule
    // is never resumed.
    const std::string configSum = [&] {
        std::string s = toJson(c).dump() + " v" + std::to_string(kAssetVersion);
        return checksumHex(s.data(), s.size());
    }();

    // Acquisition, view by view; F is assembled per channel as it comes.
    auto t0 = Clock::now();
    std::array<std::vector<float>, 3> F;
    for (auto& f : F) f.assign(std::size_t(T) * M, 0.0f);
    if (c.storeImages) a.images.assign(std::size_t(M) * T * 3, 0.0f);
    a.depth.assign(std::size_t(nV) * T, -1.0f);
    a.sky.assign(std::size_t(nV) * T * 3, 0.0f);
    Progress progress(opt.progress, nV, "bake", "view");
    for (int v = 0; v < nV; ++v) {
        if (v == opt.interruptAfterViews) throw Interrupted();
        throwIfInterrupted();
        ViewImages img;
        fs::path cp = checkpoints ? *checkpoints / checkpointName(v) : fs::path();
        if (checkpoints && opt.resume && readCheckpoint(cp, configSum, std::size_t(nL) * T * 3, T, img)) {
            ++out.stats.viewsReused;
        } else {
            img = acq.renderView(v);
            throwIfInterrupted();  // a view cut short is never kept
            if (checkpoints) writeCheckpoint(cp, configSum, img);
        }
        for (int l = 0; l < nL; ++l) {
            int m = a.imageIndex(l, v);
            for (int t = 0; t < T; ++t) {
                const float* rgb = &img.rgb[(std::size_t(l) * T + t) * 3];
                auto ycc = rgbToYcbcr(rgb[0], rgb[1], rgb[2]);
                for (int k = 0; k < 3; ++k) F[k][std::size_t(m) * T + t] = ycc[k];
                if (c.storeImages)
                    for (int k = 0; k < 3; ++k) a.images[(std::size_t(m) * T + t) * 3 + k] = rgb[k];
            }
        }
        std::copy(img.depth.begin(), img.depth.end(), a.depth.begin() + std::size_t(v) * T);
        for (int t = 0; t < T; ++t) {
            const float* rgb = &img.sky[std::size_t(t) * 3];
            auto ycc = rgbToYcbcr(rgb[0], rgb[1], rgb[2]);
            for (int k = 0; k < 3; ++k) a.sky[(std::size_t(v) * T + t) * 3 + k] = ycc[k];
        }
        progress.update(v + 1, acq.raysTraced());
    }
    progress.finish();
    out.stats.acquisitionSeconds = secondsSince(t0);
    out.stats.rays = acq.raysTraced();

    // Compression (paper §3.2).
    auto t1 = Clock::now();
    for (int k = 0; k < 3; ++k) {
        throwIfInterrupted();
        PcaResult p = computePca(F[k], T, M, c.coefficients[k]);
        F[k].clear();
        F[k].shrink_to_fit();
        if (k == 0) a.mean.assign(std::size_t(T) * 3, 0.0f);
        for (int t = 0; t < T; ++t) a.mean[std::size_t(t) * 3 + k] = p.mean[t];
        ChannelBasis& b = a.channels[k];
        b.count = c.coefficients[k];
        b.eigen = std::move(p.eigen);
        b.weights = std::move(p.weights);
        b.spectrum = std::move(p.spectrum);
        b.rmse = p.rmse;
        b.energy = p.energy;
    }
    out.stats.compressionSeconds = secondsSince(t1);
    // Wall-clock time and ray counts are not part of the asset (an
    // interrupted-then-resumed bake must give the same bytes): they go to
    // timing.json.
    return out;
}

}  // namespace

BakeStats bakeAsset(const BakeConfig& c, const fs::path& dir, const BakeOptions& opt) {
    fs::path checkpoints = dir.string() + ".partial";
    if (!opt.resume) {
        std::error_code ec;
        fs::remove_all(checkpoints, ec);
    }
    fs::create_directories(checkpoints);
    Baked b = runBake(c, &checkpoints, opt);
    saveAsset(b.asset, dir);
    nlohmann::json timing = {{"acquisition_seconds", b.stats.acquisitionSeconds},
                             {"compression_seconds", b.stats.compressionSeconds},
                             {"rays", b.stats.rays},
                             {"views_reused", b.stats.viewsReused}};
    writeFileAtomic(dir / "timing.json", timing.dump(2) + "\n");
    std::error_code ec;
    fs::remove_all(checkpoints, ec);
    return b.stats;
}

BtfAsset bakeInMemory(const BakeConfig& c, BakeStats* stats) {
    BakeOptions opt;
    opt.progress = false;
    Baked b = runBake(c, nullptr, opt);
    if (stats) *stats = b.stats;
    return std::move(b.asset);
}

}  // namespace turf
