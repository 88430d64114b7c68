// What a bake computes: tile parameters, direction sets, resolution, samples,
// the light-transport effects and the coefficient counts. Read from JSON
// strictly (unknown or ill-typed keys are errors naming the key), or from a
// built-in preset.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "btf/direction_set.h"

namespace turf {

struct TileParams {
    int blades = 600;
    std::uint64_t seed = 1;
    float layerHeight = 0.24f;                  // h, tile units (the tile is 1 x 1)
    std::array<float, 2> height{0.55f, 0.95f};  // blade height as a fraction of h
    float width = 0.016f;                       // blade width at the root, tile units
    std::array<float, 2> lean{0.05f, 0.45f};    // tip displacement / height
    float curvature = 0.5f;                     // how much the lean grows toward the tip
    int segments = 6;                           // gentle Hermite segments per blade
    std::array<float, 3> colorDark{0.05f, 0.16f, 0.03f};
    std::array<float, 3> colorLight{0.16f, 0.36f, 0.06f};
    std::array<float, 3> soilColor{0.12f, 0.09f, 0.06f};
    float translucency = 0.35f;         // fraction of the albedo transmitted through a blade
    std::array<float, 2> offset{0, 0};  // shifts every root (mod 1): tests of periodicity
};

struct BakeEffects {
    bool sun = true;           // direct light from the light direction
    bool shadows = true;       // blades shadow each other and the soil
    bool translucency = true;  // light through blades
    bool soil = true;          // the soil reflects (off: black soil)
    int bounces = 1;           // inter-reflection bounces
    bool sky = true;           // a constant sky
};

struct BakeConfig {
    std::string name = "custom";
    int width = 32, height = 32;
    std::vector<DirectionRing> viewRings = bonnViewRings();
    std::vector<DirectionRing> lightRings = defaultLightRings();
    int samplesPerTexel = 1;
    TileParams tile;
    BakeEffects effects;
    std::array<float, 3> skyRadiance{0.25f, 0.3f, 0.38f};  // relative to unit sun irradiance
    std::array<int, 3> coefficients{140, 6, 6};            // Y, Cb, Cr
    bool storeImages = false;
    // Depth maps: a ray that travels this far (in layer heights, along the
    // ray) without hitting a blade gets the sentinel -1, as one that reaches
    // the soil does (docs/design.md §1.2; the paper's "outside the grass tile").
    // 0 (the default): no limit but the soil, which keeps the interior of a
    // field right (a discarded fragment reveals the soil it really shows).
    // Crest silhouettes come from the horizon fade in the shader instead.
    float depthTravelLimit = 0;
    // The neighbours a texel's paths see (docs/design.md §1.4, tiling):
    // false, the periodic tile's own copies; true ("tiling": "turned"), the
    // cells of a turned arrangement (bake/tile_tracer.h), each path in a cell
    // of its own, so the texels see the average of turned neighbours, as a
    // scene with grass.tiling "turned" shows them.
    bool turnedContext = false;
    std::uint64_t seed = 7;  // keys every random number with (texel, image, sample)
};

BakeConfig presetConfig(const std::string& name);  // "test", "demo", "paper", "best", "dense"
// Reads a config file on top of `base` (only the keys present change).
BakeConfig readBakeConfig(const std::string& path, BakeConfig base);
BakeConfig bakeConfigFromJson(const nlohmann::json& j, const std::string& file, BakeConfig base);
nlohmann::json toJson(const BakeConfig& c);
nlohmann::json toJson(const TileParams& t);

}  // namespace turf
