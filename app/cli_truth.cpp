// turf truth: the full-geometry ground truth, whole, as a shard's band of
// rows, or merged from the parts (docs/cluster.md). Errors are reported by
// main().
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/shard.h"
#include "lab/asset_cache.h"
#include "lab/run.h"
#include "scene/frame.h"
#include "truth/ground_truth.h"
#include "truth/truth_parts.h"

namespace turf {

// turf truth SCENE -o truth.exr|png [--shard I/N], turf truth --merge PART...
void addTruthCommand(CLI::App& app, SetRun setRun) {
    auto* truth =
        app.add_subcommand("truth", "Ray-trace the scene with the full blade geometry (ground truth)");
    static std::string truthScene, truthOut;
    static int truthSpp = 16;
    static std::uint64_t truthSeed = 1;
    truth->add_option("scene", truthScene, "scene JSON (empty: the default scene)");
    truth->add_option("-o,--output", truthOut, "truth.exr (linear) or truth.png (sRGB)")->required();
    truth->add_option("--spp", truthSpp, "paths per pixel")
        ->check(CLI::Range(1, 1 << 16))
        ->capture_default_str();
    truth->add_option("--seed", truthSeed, "keys every random number with (pixel, sample)")
        ->capture_default_str();
    static double truthMaxMemoryGb = 0;
    static bool truthNoCull = false;
    truth
        ->add_option(
            "--max-memory", truthMaxMemoryGb,
            "GB the planted field may use (0: half of this machine's memory); refused before planting")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    truth->add_flag("--no-cull", truthNoCull, "plant every tile, also those the camera cannot see");
    static std::string truthShard;
    static std::vector<std::string> truthMerge;
    auto* truthShardOpt = truth->add_option(
        "--shard", truthShard,
        "I/N: trace only shard I's band of rows into the EXR part -o; join with --merge (docs/cluster.md)");
    truth
        ->add_option("--merge", truthMerge, "PART.exr...: check the parts of a sharded truth and assemble -o")
        ->expected(1, -1)
        ->check(mergeParts())
        ->excludes(truthShardOpt);
    truth->callback([=] {
        setRun([truth] {
            const std::filesystem::path out(truthOut);
            const ImageFormat format = checkImageOutput(out, "-o");
            if (!truthMerge.empty()) {
                if (!truthScene.empty())
                    throw InputError("truth", "--merge", "takes no scene: the parts carry what they are");
                for (const char* o : {"--spp", "--seed", "--max-memory", "--no-cull"})
                    if (truth->count(o) > 0)
                        throw InputError(
                            "truth", "--merge",
                            std::string("takes no ") + o + ": the parts were rendered with theirs");
                std::vector<std::filesystem::path> parts(truthMerge.begin(), truthMerge.end());
                std::error_code ec;
                for (const auto& p : parts)
                    if (std::filesystem::equivalent(p, out, ec))
                        throw InputError(truthOut, "-o", "is one of the parts; write the image elsewhere");
                FloatImage img = mergeTruthParts(parts);
                writeImage(out, img, "-o");
                std::printf("merged %zu parts: %dx%d\nwrote %s\n", parts.size(), img.width, img.height,
                            std::filesystem::absolute(out).c_str());
                return 0;
            }
            Scene s = sceneOrDefault(truthScene);
            // The text a part's key is made of, read now: the key is of what is rendered.
            const std::string sceneText =
                truthScene.empty() ? std::string(defaultSceneJson()) : readFileBytes(truthScene);
            Shard shard;
            if (!truthShard.empty()) {
                shard = parseShard(truthShard, "--shard");
                if (format != ImageFormat::Exr)
                    throw InputError(truthOut, "-o",
                                     "a shard's part is an EXR (its data window is the band)");
                if (shard.count > s.camera.height)
                    throw InputError(
                        "--shard", truthShard,
                        "N is more than the image's " + std::to_string(s.camera.height) + " rows");
            }
            BtfAsset asset;
            Frame frame = loadFrame(s, &asset);
            BakeConfig bake = bakeConfigFromJson(asset.bake, s.grass.btf + " (manifest bake)", BakeConfig{});
            // A first line before the long work (and for a watcher to know it began).
            const auto [rowBegin, rowEnd] = shard.band(s.camera.height);
            if (shard.count > 1)
                std::printf("truth: shard %s, rows %d to %d of %d\n", shard.name().c_str(), rowBegin,
                            rowEnd - 1, s.camera.height);
            std::printf("truth: %dx%d at %d paths per pixel, planting the field\n", s.camera.width,
                        s.camera.height, truthSpp);
            std::fflush(stdout);
            TruthOptions opt;
            opt.samplesPerPixel = truthSpp;
            opt.seed = truthSeed;
            opt.cull = !truthNoCull;
            // 0 means "half of this machine's memory"; a tiny positive limit stays positive.
            opt.maxMemoryBytes =
                truthMaxMemoryGb > 0
                    ? std::max<std::uint64_t>(1, std::uint64_t(truthMaxMemoryGb * double(1ull << 30)))
                    : 0;
            opt.onEstimate = [](const TruthEstimate& e) {
                std::printf("truth: %s\n", e.summary().c_str());
                std::fflush(stdout);
            };
            opt.rowBegin = rowBegin;
            opt.rowEnd = rowEnd;
            TruthStats st;
            FloatImage img = renderGroundTruth(frame, bake, opt, &st);
            if (truthShard.empty()) {
                writeImage(out, img, "-o");
            } else {
                writeTruthPart(out, img, shard, s.camera.height,
                               truthKey(sceneText, asset.bake.dump(), s.camera.width, s.camera.height,
                                        truthSpp, truthSeed, opt.cull));
            }
            std::printf(
                "traced %dx%d at %d spp: %llu blades (%llu triangles) planted in %.1f s, %.1f Mrays in %.1f "
                "s\n"
                "wrote %s\n",
                img.width, img.height, truthSpp, (unsigned long long)st.blades,
                (unsigned long long)st.triangles, st.buildSeconds, double(st.rays) * 1e-6, st.traceSeconds,
                std::filesystem::absolute(out).c_str());
            return 0;
        });
    });
}

}  // namespace turf
