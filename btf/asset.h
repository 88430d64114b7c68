// The BTF asset: a folder NAME.btf/ with a JSON manifest and OpenEXR data
// files (docs/design.md §1.3, docs/asset-format.md). Everything the renderers need
// lives here, already validated.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "btf/direction_set.h"

namespace turf {

inline constexpr const char* kAssetFormat = "turf-btf";
// 2: the depth maps hold soil hits too (version 1 stored -1 there).
// 3: the sky's part of every view alone (sky.exr), for shadows.
inline constexpr int kAssetVersion = 3;
inline constexpr const char* kChannelNames[3] = {"Y", "Cb", "Cr"};

// One colour channel's PCA (paper §3.2, eq. 2-4): F ~ mean + U F'.
struct ChannelBasis {
    int count = 0;                 // eigen-textures kept (c)
    std::vector<float> eigen;      // texels x count: eigen-texture i at [i * texels]
    std::vector<float> weights;    // images x count: F' of image m at [m * count]
    std::vector<double> spectrum;  // singular values, all of them, descending
    double rmse = 0;               // RMS reconstruction error over all texels and images
    double energy = 0;             // fraction of the variance the kept eigen-textures hold
};

// What the renderers and `turf info` read of the manifest's "tile" and "bake"
// records, typed. readAsset reads and validates it (a missing or malformed
// field is "manifest.json: tile.layer_height: missing"); the ranges are those
// bake/bake_config.cpp accepts for the same keys.
struct BakeRecord {
    float layerHeight = 0;    // tile.layer_height, in tile units (0.01 to 4)
    int blades = 0;           // tile.blades
    int samplesPerTexel = 0;  // bake.samples_per_texel
    // bake.effects
    bool sun = false, shadows = false, translucency = false, soil = false, sky = false;
    int bounces = 0;
    // bake.sky_radiance: the sky the BTF was baked under; required when
    // bake.effects.sky is on, (0, 0, 0) when it is off.
    std::array<float, 3> skyRadiance{};
    // bake.tiling: "turned" where the paths saw turned neighbours (the
    // bake's turned context, docs/design.md §1.4); absent: periodic.
    bool turnedContext = false;
};

// Reads and validates a BakeRecord from the manifest's "tile" and "bake"
// objects; errors name `file` and the field.
BakeRecord bakeRecordFromJson(const nlohmann::json& tile, const nlohmann::json& bake,
                              const std::string& file);

struct BtfAsset {
    int width = 0, height = 0;  // texels of one BTF image
    DirectionSet views, lights;
    std::vector<float> mean;               // texels x 3 (Y, Cb, Cr)
    std::array<ChannelBasis, 3> channels;  // Y, Cb, Cr
    std::vector<float> depth;  // views x texels: first hit (blade or soil), -1 = none within the limit
    // views x texels x 3 (Y, Cb, Cr): the radiance with the sun hidden, the
    // sky's part alone (zero when the bake had no sky). What a texel keeps in
    // shadow or under a sun below its horizon (docs/design.md §5).
    std::vector<float> sky;
    std::vector<float> images;  // optional: images x texels x 3, linear RGB
    nlohmann::json tile;        // tile parameters the bake used
    nlohmann::json bake;        // bake config, effects included
    // The typed part of tile and bake, set by loadAsset; empty for an asset
    // built in memory (bakeInMemory), see bakeRecordOf.
    std::optional<BakeRecord> record;

    int texels() const { return width * height; }
    int numImages() const { return views.size() * lights.size(); }
    // Column of F for the (light, view) pair (docs/design.md §1.2).
    int imageIndex(int light, int view) const { return light * views.size() + view; }
};

// The asset's BakeRecord: the one loadAsset validated, or for an asset built
// in memory without one, bakeRecordFromJson of its tile and bake now.
BakeRecord bakeRecordOf(const BtfAsset& asset);

// Writes the asset folder atomically (a temporary folder renamed into place).
void saveAsset(const BtfAsset& asset, const std::filesystem::path& dir);
// Loads and validates everything: format, version, sizes, checksums, finite
// values, zero-mean weights. Throws InputError naming the file and the field.
BtfAsset loadAsset(const std::filesystem::path& dir, bool withImages = false);
// The manifest only (for `turf info`), validated the same way.
nlohmann::json loadManifest(const std::filesystem::path& dir);

// For the fuzz targets only: the same loader with the checksum checks off,
// so that malformed manifests and EXR files reach the validation behind them.
BtfAsset loadAssetUnchecked(const std::filesystem::path& dir);

}  // namespace turf
