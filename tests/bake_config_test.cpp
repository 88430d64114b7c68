#include <gtest/gtest.h>

#include "bake/bake_config.h"
#include "base/error.h"

using namespace turf;
using nlohmann::json;

namespace {
std::string errorOf(const json& j) {
    try {
        bakeConfigFromJson(j, "cfg.json", presetConfig("test"));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(BakeConfig, PresetsHaveThePapersSizes) {
    BakeConfig p = presetConfig("paper");
    EXPECT_EQ(p.width, 128);
    EXPECT_EQ(makeDirectionSet(p.viewRings).size(), 81);
    EXPECT_EQ(makeDirectionSet(p.lightRings).size(), 21);
    EXPECT_EQ(p.coefficients, (std::array<int, 3>{140, 6, 6}));
    EXPECT_THROW(presetConfig("huge"), InputError);
    // The study's recommendation (docs/study/README.md): its densest direction set.
    BakeConfig b = presetConfig("best");
    EXPECT_EQ(makeDirectionSet(b.viewRings).size(), 137);
    EXPECT_EQ(makeDirectionSet(b.lightRings).size(), 43);
    EXPECT_EQ(b.samplesPerTexel, 16);
    // Turned tiling where it measured better (docs/study/turned/README.md):
    // demo; best measured worse at the lawns' edges, and the paper's preset
    // keeps the paper's periodic tile.
    EXPECT_FALSE(b.turnedContext);
    EXPECT_TRUE(presetConfig("demo").turnedContext);
    EXPECT_FALSE(p.turnedContext);
    EXPECT_FALSE(presetConfig("test").turnedContext);
    // Its coefficients fit what it stores and what the shader takes.
    const int M = 137 * 43, T = b.width * b.height;
    for (int c : b.coefficients) EXPECT_LE(c, std::min({T, M, 256}));
}

TEST(BakeConfig, UnknownKeysAreNamedWithASuggestion) {
    EXPECT_EQ(errorOf({{"tile", {{"bldes", 3}}}}),
              "cfg.json: tile.bldes: unknown key (did you mean \"blades\"?)");
    EXPECT_EQ(errorOf({{"samples_per_texl", 3}}),
              "cfg.json: samples_per_texl: unknown key (did you mean \"samples_per_texel\"?)");
}

TEST(BakeConfig, WrongTypesAndRangesAreNamed) {
    EXPECT_EQ(errorOf({{"samples_per_texel", "four"}}),
              "cfg.json: samples_per_texel: must be an integer, found a string");
    EXPECT_EQ(errorOf({{"tile", {{"width", -1}}}}), "cfg.json: tile.width: is -1, outside [0.0005, 0.5]");
    EXPECT_EQ(errorOf({{"effects", {{"shadows", 1}}}}), "cfg.json: effects.shadows: must be true or false");
    EXPECT_EQ(errorOf({{"resolution", {32}}}), "cfg.json: resolution: must be an array of 2 numbers");
    EXPECT_EQ(errorOf({{"views", {{"rings", {{0, 1}, {30, 2}}}}}}),
              "cfg.json: views.rings: a ring needs at least 3 directions");
    EXPECT_EQ(errorOf({{"tile", {{"height", {0.9, 0.2}}}}}),
              "cfg.json: tile.height: must be [min, max] with min <= max");
    EXPECT_EQ(errorOf(json::array()), "cfg.json: (top level): must be a JSON object");
    EXPECT_EQ(errorOf({{"tiling", "aperiodic"}}),
              "cfg.json: tiling: is \"aperiodic\", expected one of \"periodic\", \"turned\"");
}

TEST(BakeConfig, RoundTripsThroughJson) {
    BakeConfig c = presetConfig("demo");
    BakeConfig d = bakeConfigFromJson(toJson(c), "x", presetConfig("test"));
    EXPECT_EQ(toJson(c), toJson(d));
}
