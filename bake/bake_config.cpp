#include "bake/bake_config.h"

#include "base/error.h"
#include "base/json_reader.h"

namespace turf {

using nlohmann::json;

BakeConfig presetConfig(const std::string& name) {
    BakeConfig c;
    c.name = name;
    if (name == "test") {
        // Small enough to bake in well under 5 s on 2 cores (CI uses it).
        c.width = c.height = 32;
        c.viewRings = {{0, 1}, {30, 6}, {60, 8}, {75, 8}};
        c.lightRings = {{0, 1}, {45, 4}, {75, 4}};
        c.samplesPerTexel = 1;
        c.tile.blades = 400;
        c.tile.width = 0.03f;
        c.effects.bounces = 0;
        c.coefficients = {16, 4, 4};
        c.storeImages = true;
    } else if (name == "demo") {
        c.width = c.height = 64;
        c.samplesPerTexel = 2;
        c.tile.blades = 400;
        c.tile.width = 0.02f;
        c.coefficients = {40, 6, 6};
        // Turned tiling (docs/design.md §1.4): no line along the tile axes in
        // the default scene, and nearer the truth on every study scene
        // (docs/study/turned/README.md); scenes turn their cells with it
        // (grass.tiling auto).
        c.turnedContext = true;
    } else if (name == "paper") {
        // The paper's dataset: 81 views x 21 lights x 128^2, 140/6/6 (§3.2, §4).
        c.width = c.height = 128;
        c.samplesPerTexel = 2;
        c.coefficients = {140, 6, 6};
    } else if (name == "best") {
        // The study's recommendation (docs/study/README.md, "Closer to the
        // truth"): the densest direction set it measured (its largest error
        // term, at no render time), 16 samples per texel, 64^2 texels (with
        // the pyramid a finer BTF gains nothing measurable), 40 luma and 16
        // chroma coefficients (more luma gains nothing against the truth;
        // chroma does). Render it with effects.pyramid on and
        // grass.direction_interpolation "parallax".
        c.width = c.height = 64;
        c.viewRings = {{0, 1}, {12, 8}, {25, 12}, {38, 16}, {50, 20}, {62, 24}, {75, 28}, {85, 28}};
        c.lightRings = {{0, 1}, {20, 6}, {40, 10}, {60, 12}, {80, 14}};
        c.samplesPerTexel = 16;
        c.coefficients = {40, 16, 16};
        // The periodic tile: turned, with the pyramid and parallax, lawn_standing
        // and lawn_sitting measured 3 % further from the truth, at the edges
        // (docs/study/turned/README.md); "tiling": "turned" in a config turns it.
    } else if (name == "dense") {
        // The bake that outgrows one machine (docs/cluster.md): best's
        // direction sets at the paper's 128^2 with 2 bounces; shard it.
        c = presetConfig("best");
        c.name = name;
        c.width = c.height = 128;
        c.effects.bounces = 2;
    } else {
        const std::string near = nearestWord(name, {"test", "demo", "paper", "best", "dense"});
        throw InputError("--preset", name,
                         "unknown preset (known: test, demo, paper, best, dense)" +
                             (near.empty() ? std::string() : "; did you mean \"" + near + "\"?"));
    }
    return c;
}

namespace {

std::vector<DirectionRing> readRings(JsonReader& r, const std::string& key,
                                     const std::vector<DirectionRing>& fallback) {
    const json* v = r.raw(key);
    if (!v) return fallback;
    auto bad = [&](const std::string& what) { throw InputError(r.file(), r.field(key), what); };
    if (!v->is_array() || v->empty() || v->size() > 64)
        bad("must be an array of 1 to 64 rings [theta_deg, count]");
    std::vector<DirectionRing> rings;
    int total = 0;
    float lastTheta = -1;
    for (std::size_t i = 0; i < v->size(); ++i) {
        const json& e = (*v)[i];
        if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number_integer())
            bad("each ring must be [theta_deg, count]");
        // Checked before narrowing: a theta beyond float's range or a count
        // beyond int's is named, not cast (base/json_reader.h).
        const std::string at = r.field(JsonReader::entry(key, i));
        float t = float(checkedNumber(e[0], 0.0, 90.0, r.file(), at + "[0]"));
        int n = int(checkedInteger(e[1], 1, 360, r.file(), at + "[1]"));
        if (!(t >= 0 && t < 90)) bad("ring theta must be in [0, 90)");
        if (t <= lastTheta) bad("rings must be listed with theta increasing");
        if ((t == 0) != (n == 1) || n < 1 || n > 360)
            bad("the ring at theta 0 has exactly 1 direction, other rings 3 to 360");
        if (t != 0 && n < 3) bad("a ring needs at least 3 directions");
        lastTheta = t;
        total += n;
        rings.push_back({t, n});
    }
    if (total < 3 || total > 4096) bad("needs 3 to 4096 directions in all");
    if (rings.back().count < 3) bad("the last ring must have at least 3 directions");
    return rings;
}

std::array<float, 3> color(JsonReader& r, const std::string& key, std::array<float, 3> c) {
    auto a = r.numbers<3>(key, {double(c[0]), double(c[1]), double(c[2])}, 0.0, 1.0);
    return {float(a[0]), float(a[1]), float(a[2])};
}

std::array<float, 2> range(JsonReader& r, const std::string& key, std::array<float, 2> c, double lo,
                           double hi) {
    auto a = r.numbers<2>(key, {double(c[0]), double(c[1])}, lo, hi);
    if (a[0] > a[1]) throw InputError(r.file(), r.field(key), "must be [min, max] with min <= max");
    return {float(a[0]), float(a[1])};
}

}  // namespace

BakeConfig bakeConfigFromJson(const json& j, const std::string& file, BakeConfig c) {
    JsonReader r(j, file, "");
    c.name = r.string("name", c.name);
    auto res = r.numbers<2>("resolution", {double(c.width), double(c.height)}, 1, 1024);
    c.width = int(res[0]);
    c.height = int(res[1]);
    if (res[0] != c.width || res[1] != c.height)
        throw InputError(file, "resolution", "must be whole numbers");
    {
        JsonReader v = r.object("views");
        c.viewRings = readRings(v, "rings", c.viewRings);
        v.finish();
        JsonReader l = r.object("lights");
        c.lightRings = readRings(l, "rings", c.lightRings);
        l.finish();
    }
    c.samplesPerTexel = r.integer("samples_per_texel", c.samplesPerTexel, 1, 1024);
    c.seed = std::uint64_t(r.integer("seed", int(c.seed), 0, 1 << 30));
    c.storeImages = r.boolean("store_images", c.storeImages);
    c.depthTravelLimit = float(r.number("depth_travel_limit", double(c.depthTravelLimit), 0.0, 1000.0));
    c.turnedContext =
        r.choice("tiling", c.turnedContext ? "turned" : "periodic", {"periodic", "turned"}) == "turned";
    auto sky =
        r.numbers<3>("sky_radiance",
                     {double(c.skyRadiance[0]), double(c.skyRadiance[1]), double(c.skyRadiance[2])}, 0, 100);
    c.skyRadiance = {float(sky[0]), float(sky[1]), float(sky[2])};
    {
        JsonReader t = r.object("tile");
        TileParams& p = c.tile;
        p.blades = t.integer("blades", p.blades, 0, 200000);
        p.seed = std::uint64_t(t.integer("seed", int(p.seed), 0, 1 << 30));
        p.layerHeight = float(t.number("layer_height", double(p.layerHeight), 0.01, 4.0));
        p.height = range(t, "height", p.height, 0.01, 1.0);
        p.width = float(t.number("width", double(p.width), 0.0005, 0.5));
        p.lean = range(t, "lean", p.lean, 0.0, 0.95);
        p.curvature = float(t.number("curvature", double(p.curvature), 0.0, 1.0));
        p.segments = t.integer("segments", p.segments, 1, 32);
        p.colorDark = color(t, "color_dark", p.colorDark);
        p.colorLight = color(t, "color_light", p.colorLight);
        p.soilColor = color(t, "soil_color", p.soilColor);
        p.translucency = float(t.number("translucency", double(p.translucency), 0.0, 1.0));
        auto off = t.numbers<2>("offset", {double(p.offset[0]), double(p.offset[1])}, -1.0, 1.0);
        p.offset = {float(off[0]), float(off[1])};
        t.finish();
    }
    {
        JsonReader e = r.object("effects");
        BakeEffects& f = c.effects;
        f.sun = e.boolean("sun", f.sun);
        f.shadows = e.boolean("shadows", f.shadows);
        f.translucency = e.boolean("translucency", f.translucency);
        f.soil = e.boolean("soil", f.soil);
        f.bounces = e.integer("bounces", f.bounces, 0, 8);
        f.sky = e.boolean("sky", f.sky);
        e.finish();
    }
    {
        JsonReader k = r.object("coefficients");
        c.coefficients[0] = k.integer("Y", c.coefficients[0], 1, 4096);
        c.coefficients[1] = k.integer("Cb", c.coefficients[1], 1, 4096);
        c.coefficients[2] = k.integer("Cr", c.coefficients[2], 1, 4096);
        k.finish();
    }
    r.finish();
    return c;
}

BakeConfig readBakeConfig(const std::string& path, BakeConfig base) {
    return bakeConfigFromJson(parseJsonFile(path), path, std::move(base));
}

json toJson(const TileParams& p) {
    return {{"blades", p.blades},
            {"seed", p.seed},
            {"layer_height", p.layerHeight},
            {"height", p.height},
            {"width", p.width},
            {"lean", p.lean},
            {"curvature", p.curvature},
            {"segments", p.segments},
            {"color_dark", p.colorDark},
            {"color_light", p.colorLight},
            {"soil_color", p.soilColor},
            {"translucency", p.translucency},
            {"offset", p.offset}};
}

json toJson(const BakeConfig& c) {
    json j;
    j["name"] = c.name;
    j["resolution"] = {c.width, c.height};
    for (auto r : c.viewRings) j["views"]["rings"].push_back({r.thetaDeg, r.count});
    for (auto r : c.lightRings) j["lights"]["rings"].push_back({r.thetaDeg, r.count});
    j["samples_per_texel"] = c.samplesPerTexel;
    j["seed"] = c.seed;
    j["store_images"] = c.storeImages;
    j["depth_travel_limit"] = c.depthTravelLimit;
    // Only where it is not the default: every periodic asset's record, and
    // the preset cache's keys, stay as they were.
    if (c.turnedContext) j["tiling"] = "turned";
    j["sky_radiance"] = c.skyRadiance;
    j["tile"] = toJson(c.tile);
    j["effects"] = {
        {"sun", c.effects.sun},   {"shadows", c.effects.shadows}, {"translucency", c.effects.translucency},
        {"soil", c.effects.soil}, {"bounces", c.effects.bounces}, {"sky", c.effects.sky}};
    j["coefficients"] = {{"Y", c.coefficients[0]}, {"Cb", c.coefficients[1]}, {"Cr", c.coefficients[2]}};
    return j;
}

}  // namespace turf
