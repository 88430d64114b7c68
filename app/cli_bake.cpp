// `turf bake` and `turf info`.
#include "app/commands.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>

#include <tbb/global_control.h>

#include "bake/bake.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"
#include "btf/asset.h"

namespace turf {

namespace {

// This process's peak resident memory so far, GB (the merge's bound,
// docs/cluster.md, is checked against it).
double peakResidentGb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KB on Linux
}

// turf bake: a preset (or a config on top of one) into NAME.btf, a shard's
// part, or the merge of the parts.
void addBake(CLI::App& app, SetRun setRun) {
    auto* bake = app.add_subcommand("bake", "Ray-trace a grass tile and compress it into a BTF asset");
    static std::string preset = "test", config, out, shard;
    static std::vector<std::string> merge;
    static bool resume = false;
    auto* presetOpt =
        bake->add_option("--preset", preset, "test | demo | paper | best | dense (docs/study/README.md)")
            ->capture_default_str();
    auto* configOpt = bake->add_option("--config", config, "bake config JSON (applied on top of the preset)");
    auto* resumeOpt =
        bake->add_flag("--resume", resume, "reuse the views a previous, interrupted bake finished");
    auto* shardOpt = bake->add_option("--shard", shard,
                                      "I/N: trace only shard I of N (views v with v mod N = I) into the part "
                                      "folder -o; join the parts with --merge (docs/cluster.md)");
    bake->add_option("--merge", merge, "PART...: check the parts of a sharded bake and compress them into -o")
        ->expected(1, -1)
        ->check(mergeParts())
        ->excludes(presetOpt)
        ->excludes(configOpt)
        ->excludes(resumeOpt)
        ->excludes(shardOpt);
    bake->add_option("-o,--output", out, "output folder NAME.btf (a part folder with --shard)")->required();
    bake->callback([=] {
        setRun([] {
            auto t0 = std::chrono::steady_clock::now();
            auto seconds = [&] {
                return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            };
            if (!merge.empty()) {
                std::printf("bake: merging %zu part%s into %s\n", merge.size(), merge.size() == 1 ? "" : "s",
                            out.c_str());
                std::fflush(stdout);
                std::vector<std::filesystem::path> parts(merge.begin(), merge.end());
                BakeStats s;
                try {
                    s = mergeShards(parts, out, BakeOptions{});
                } catch (const Interrupted&) {
                    throw Interrupted("no asset was written; the parts are unchanged");
                }
                std::printf("merged %s in %.1f s (checking and compression %.1f s), peak memory %.2f GB\n",
                            out.c_str(), seconds(), s.compressionSeconds, peakResidentGb());
                return 0;
            }
            BakeConfig c = presetConfig(preset);
            if (!config.empty()) c = readBakeConfig(config, c);
            const int nV = makeDirectionSet(c.viewRings).size(), nL = makeDirectionSet(c.lightRings).size();
            std::printf(
                "bake: %s preset, %d x %d texels, %d views x %d lights, %d samples per texel, %d "
                "bounce%s%s\n",
                c.name.c_str(), c.width, c.height, nV, nL, c.samplesPerTexel, c.effects.bounces,
                c.effects.bounces == 1 ? "" : "s", resume ? ", resuming" : "");
            std::fflush(stdout);
            BakeOptions opt;
            opt.resume = resume;
            if (!shard.empty()) {
                const Shard sh = parseShard(shard, "--shard");
                if (sh.count > nV)
                    throw InputError("--shard", shard,
                                     "N is more than the bake's " + std::to_string(nV) +
                                         " views: some shards would hold no view");
                int mine = 0;
                for (int v = 0; v < nV; ++v) mine += sh.holds(v);
                std::printf("bake: shard %d/%d: %d of the %d views, into the part %s\n", sh.index, sh.count,
                            mine, nV, out.c_str());
                std::fflush(stdout);
                BakeStats s;
                try {
                    s = bakeShard(c, sh, out, opt);
                } catch (const Interrupted&) {
                    throw Interrupted(
                        "the part is unfinished; its finished views are kept, and `turf bake ... "
                        "--shard " +
                        shard + " --resume -o " + out + "` continues from them");
                }
                std::printf(
                    "baked shard %d/%d into %s: %d views (%d traced, %d resumed), %.2f Mrays in %.1f s\n",
                    sh.index, sh.count, out.c_str(), mine, s.viewsTraced, s.viewsReused, s.rays * 1e-6,
                    seconds());
                return 0;
            }
            BakeStats s;
            try {
                s = bakeAsset(c, out, opt);
            } catch (const Interrupted&) {
                throw Interrupted("no asset was written; the finished views are kept in " + out +
                                  ".partial, and `turf bake ... --resume -o " + out +
                                  "` continues from them");
            }
            std::printf(
                "baked %s: %d x %d texels, %d views x %d lights, %.2f Mrays in %.1f s "
                "(acquisition %.1f s, compression %.1f s%s)\n",
                out.c_str(), c.width, c.height, nV, nL, s.rays * 1e-6, seconds(), s.acquisitionSeconds,
                s.compressionSeconds,
                s.viewsReused ? (", " + std::to_string(s.viewsReused) + " views resumed").c_str() : "");
            return 0;
        });
    });
}

// turf info NAME.btf: the asset's manifest in words.
void addInfo(CLI::App& app, SetRun setRun) {
    auto* info = app.add_subcommand("info", "Describe a BTF asset");
    static std::string dir;
    info->add_option("asset", dir, "NAME.btf folder")->required();
    info->callback([=] {
        setRun([] {
            BtfAsset a = loadAsset(dir);
            std::printf("%s\n", dir.c_str());
            std::printf("  images      %d views x %d lights = %d images of %d x %d texels\n", a.views.size(),
                        a.lights.size(), a.numImages(), a.width, a.height);
            auto rings = [](const DirectionSet& s) {
                std::string r;
                for (auto g : s.rings)
                    r += (r.empty() ? "" : ", ") + std::to_string(int(g.thetaDeg)) + "deg x" +
                         std::to_string(g.count);
                return r;
            };
            std::printf("  view set    %s (%zu triangles)\n", rings(a.views).c_str(),
                        a.views.triangles.size());
            std::printf("  light set   %s (%zu triangles)\n", rings(a.lights).c_str(),
                        a.lights.triangles.size());
            for (int k = 0; k < 3; ++k) {
                const ChannelBasis& b = a.channels[k];
                std::printf("  %-3s         %3d coefficients, energy %.5f, RMSE %.3g\n", kChannelNames[k],
                            b.count, b.energy, b.rmse);
            }
            const BakeRecord rec = bakeRecordOf(a);  // validated by loadAsset
            auto onOff = [](bool b) { return b ? "on" : "off"; };
            std::printf("  effects     sun %s, shadows %s, translucency %s, soil %s, bounces %d, sky %s\n",
                        onOff(rec.sun), onOff(rec.shadows), onOff(rec.translucency), onOff(rec.soil),
                        rec.bounces, onOff(rec.sky));
            std::printf("  samples     %d per texel\n", rec.samplesPerTexel);
            std::printf("  tile        %d blades, layer height %.3f\n", rec.blades, double(rec.layerHeight));
            std::filesystem::path timing = std::filesystem::path(dir) / "timing.json";
            if (std::filesystem::exists(timing)) {
                auto t = nlohmann::json::parse(readFileBytes(timing), nullptr, false);
                if (t.is_object())
                    std::printf(
                        "  bake time   %.1f s acquisition (%.2f Mrays), %.1f s compression (timing.json)\n",
                        t.value("acquisition_seconds", 0.0), t.value("rays", 0.0) * 1e-6,
                        t.value("compression_seconds", 0.0));
            }
            return 0;
        });
    });
}

}  // namespace

void addBakeCommands(CLI::App& app, SetRun setRun) {
    addBake(app, setRun);
    addInfo(app, setRun);
}

}  // namespace turf
