// Scene files: every mistake is one line naming the file and the field.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "btf/asset.h"
#include "scene/effect_plan.h"
#include "scene/frame.h"
#include "scene/geometry.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace turf;

namespace {

std::string errorOf(const std::string& json) {
    try {
        sceneFromJsonText(json, "s.json", ".");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const std::string kCamera = R"("camera": {"position": [0, -3, 1], "look_at": [0, 0, 0]})";

}  // namespace

TEST(SceneFile, TheDefaultSceneAndTheTestScenesLoad) {
    Scene d = defaultScene();
    EXPECT_EQ(d.terrain.kind, "hills");
    EXPECT_EQ(d.occluders.size(), 3u);
    for (const char* n : test::kGoldenScenes) EXPECT_NO_THROW(readScene(test::sceneFile(n))) << n;
}

TEST(SceneFile, UnknownKeysSuggestTheNearestKnownOne) {
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "terain": {}})"),
              "s.json: terain: unknown key (did you mean \"terrain\"?)");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "fov": 40}})"),
              "s.json: camera.fov: unknown key (did you mean \"far\"?)");
}

TEST(SceneFile, TypesRangesAndGeometryAreChecked) {
    EXPECT_EQ(errorOf(R"({"camera": {"look_at": [0,0,0]}})"), "s.json: camera.position: missing");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,"x"], "look_at": [0,0,0]}})"),
              "s.json: camera.position[2]: must be a number, found a string");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "width": "640"}})"),
              "s.json: camera.width: must be an integer, found a string");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "fov_y_deg": 200}})"),
              "s.json: camera.fov_y_deg: is 200, outside [1, 179]");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "samples": 2}})"),
              "s.json: camera.samples: must be 1, 4 or 16, found 2");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "samples": 64}})"),
              "s.json: camera.samples: is 64, outside [1, 16]");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "near": 2, "far": 1}})"),
              "s.json: camera.far: must be greater than camera.near");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,0,3], "look_at": [0,0,0], "up": [0,0,1]}})"),
              "s.json: camera.up: is parallel to the view direction");
    EXPECT_EQ(errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "width": 100000}})"),
              "s.json: camera.width: is 100000, outside [1, 16384]");
    EXPECT_EQ(
        errorOf(R"({"camera": {"position": [0,-3,1], "look_at": [0,0,0], "width": 16384, "height": 16384}})"),
        "s.json: camera.width: width x height above 64 Mpixels");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "sun": {"direction": [0,0,0]}})"),
              "s.json: sun.direction: is a zero vector");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "sun": {"radiance": [1, 1e400, 1]}})"),
              "s.json: (json): invalid JSON: number overflow parsing '1e400'");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "terrain": {"kind": "mountains"}})"),
              "s.json: terrain.kind: is \"mountains\", expected one of \"plane\", \"hills\", \"mesh\"");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "grass": {"tiling": "wang"}})"),
              "s.json: grass.tiling: is \"wang\", expected one of \"auto\", \"periodic\", \"turned\"");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "terrain": {"resolution": [10.5, 3]}})"),
              "s.json: terrain.resolution: must be whole numbers");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "occluders": [{"kind": "sphere", "center": [0,0,0]}]})"),
              "s.json: occluders[0].radius: missing");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "effects": {"chroma": "maybe"}})"),
              "s.json: effects.chroma: is \"maybe\", expected one of \"on\", \"off\", \"auto\"");
    EXPECT_EQ(errorOf("[1, 2]"), "s.json: (top level): must be a JSON object");
}

TEST(SceneFile, SyntaxErrorsNameLineAndColumn) {
    auto p = std::filesystem::temp_directory_path() / ("turf_scene_" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << "{\n  \"camera\": {\n    \"position\": [0, -3, 1],\n    oops\n  }\n}\n";
    try {
        readScene(p);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(p.string() + ":4:"), std::string::npos) << e.what();
    }
}

TEST(Obj, GarbageAndBadIndicesAreNamed) {
    auto dir = std::filesystem::temp_directory_path();
    auto p = dir / ("turf_obj_" + std::to_string(::getpid()) + ".obj");
    std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
    try {
        loadObj(p);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
    std::ofstream(p) << "this is not an obj file\n";
    EXPECT_THROW(loadObj(p), InputError);
    std::ofstream(p) << "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n";
    EXPECT_THROW(loadObj(p), InputError);
    // Each malformed line is refused with its number, in one line of text.
    auto errorOfObj = [&](const std::string& text) {
        std::ofstream(p) << text;
        try {
            loadObj(p);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string at = p.string() + ":";
    EXPECT_EQ(errorOfObj("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
              at + "1: v: has 2 values; a vertex is x y z [w] or x y z r g b");
    EXPECT_EQ(errorOfObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nhello world\nf 1 2 3\n"),
              at + "4: hello: is not an OBJ statement (v, vn, vt, f, l, p, o, g, s, usemtl, ...)");
    EXPECT_EQ(errorOfObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
              at + "4: f: \"x\" is not a vertex reference (v, v/t, v//n or v/t/n)");
    EXPECT_EQ(errorOfObj("v 0 0 0\nv 1 0 0\nf 1 2\n"), at + "3: f: has 2 corners; needs at least 3");
    EXPECT_EQ(errorOfObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # one\n"),
              at + "4: f: has a comment after it; put the comment on a line of its own");
    // Windows (\r\n) and old Mac (\r) line ends, the format's other
    // statements, a comment after a vertex: all read.
    EXPECT_EQ(errorOfObj("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n"), "");
    EXPECT_EQ(errorOfObj("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r"), "");
    EXPECT_EQ(errorOfObj("v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nvp 0.5 0.5\ncstype bezier\nf -3 -2 -1\n"), "");
    EXPECT_EQ(errorOfObj("v 0 0 0\r\nv 1 0\r\n"),
              at + "2: v: has 2 values; a vertex is x y z [w] or x y z r g b");
    // What an OBJ exporter writes is accepted: comments, groups, materials,
    // v//n corners, colours after a vertex, quads.
    EXPECT_EQ(errorOfObj("# made by hand\nmtllib m.mtl\no box\nv 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                         "vt 0 0\nvn 0 0 1\ng side\nusemtl stone\ns off\nf 1//1 2//1 3//1 4//1\n"),
              "");
    std::filesystem::remove(p);
}

// A required key spelled wrong gets the key it was meant to be; a mesh file
// that is not there names the scene and the field.
TEST(SceneFile, MistakesPointAtTheFix) {
    EXPECT_EQ(errorOf(R"({"camera": {"positon": [0,-3,1], "look_at": [0,0,0]}})"),
              "s.json: camera.position: missing (found \"positon\": did you mean \"position\"?)");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "occluders": [{"kind": "mesh", "path": "no_such.obj"}]})"),
              "s.json: occluders[0].path: \"no_such.obj\" does not exist (looked for ./no_such.obj)");
    EXPECT_EQ(errorOf("{" + kCamera + R"(, "terrain": {"kind": "mesh", "path": "/no/such.obj"}})"),
              "s.json: terrain.path: \"/no/such.obj\" does not exist");
}

// A point far off the terrain, or NaN, has no soil below it, and finding
// that converts no float out of int's range (UBSan's float-cast-overflow
// fails this test without the check before the conversion).
TEST(Terrain, PointsFarOffTheTerrainHaveNoSoil) {
    Terrain t;
    t.kind = "hills";
    t.size = {4, 4};
    t.resolution = {8, 8};
    const Mesh m = buildTerrain(t, 0.25f);
    const SoilLocator soil(m);
    EXPECT_TRUE(std::isfinite(soil.below(glm::vec3(0.3f, -0.2f, 1.0f)).height));
    for (const glm::vec3 p : {glm::vec3(1e30f, 0, 0), glm::vec3(0, -1e30f, 0), glm::vec3(3e9f, 3e9f, 0),
                              glm::vec3(std::nanf(""), 0, 0)})
        EXPECT_TRUE(std::isinf(soil.below(p).height)) << p.x << " " << p.y;
}

// A camera the method cannot serve gets a warning that says what the
// picture will be and what to do (issue 31, item 7); an ordinary one none.
TEST(EffectPlan, CamerasTheMethodCannotServeAreWarnedOf) {
    auto warningsAt = [](const std::string& position) {
        const Scene s = sceneFromJsonText(R"({"camera": {"position": )" + position +
                                              R"(, "look_at": [0, 0, 0.5], "width": 32, "height": 24},
                "terrain": {"kind": "hills", "size": [8, 8], "resolution": [32, 32], "amplitude": 0.3},
                "occluders": [{"kind": "sphere", "center": [2, 2, 1.5], "radius": 0.5},
                              {"kind": "rock", "center": [-2, 2, 0.3], "size": 0.6, "seed": 3}]})",
                                          "s.json", ".");
        const Frame f = prepareFrame(s, loadAsset(test::sourceDir() / "tests" / "data" / "small.btf"));
        std::string all;
        for (const std::string& w : f.effects.warnings) all += w + "\n";
        EXPECT_EQ(f.effects.summary().find("\nwarning: ") != std::string::npos, !all.empty());
        return all;
    };
    EXPECT_EQ(warningsAt("[0, -3, 1.5]"), "");
    EXPECT_NE(warningsAt("[0, -1, -2]").find("under the terrain"), std::string::npos);
    EXPECT_NE(warningsAt("[2, 2, 1.5]").find("inside occluders[0]"), std::string::npos);
    EXPECT_NE(warningsAt("[-2, 2, 0.3]").find("inside occluders[1]"), std::string::npos);
    EXPECT_EQ(warningsAt("[2, 2, 2.2]"), "") << "just above the sphere";
    // An open mesh has no inside: the post without its foot, the camera in
    // it, gets no warning.
    {
        const Scene open = sceneFromJsonText(
            R"({"camera": {"position": [1, 1, 0.9], "look_at": [0, 0, 0.5]},
                "terrain": {"kind": "plane", "size": [8, 8]},
                "occluders": [{"kind": "mesh", "path": ")" +
                (test::sourceDir() / "tests" / "scenes" / "post.obj").string() +
                R"(", "translate": [1, 1, 0.5]}]})",
            "s.json", ".");
        const Frame f = prepareFrame(open, loadAsset(test::sourceDir() / "tests" / "data" / "small.btf"));
        for (const std::string& w : f.effects.warnings)
            EXPECT_EQ(w.find("inside occluders"), std::string::npos) << w;
    }
    // Inside the blade layer and grazing it: measured from the soil below.
    const Scene s = sceneFromJsonText(R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0]},
                                          "terrain": {"kind": "plane"}})",
                                      "s.json", ".");
    const Frame f = prepareFrame(s, loadAsset(test::sourceDir() / "tests" / "data" / "small.btf"));
    const float layer = f.layerHeight;
    EXPECT_NE(cameraWarnings({0, -3, 0.5f * layer}, f.geometry, layer).at(0).find("inside the"),
              std::string::npos);
    EXPECT_NE(cameraWarnings({0, -3, 1.5f * layer}, f.geometry, layer).at(0).find("grazing the"),
              std::string::npos);
    EXPECT_TRUE(cameraWarnings({0, -3, 2.5f * layer}, f.geometry, layer).empty());
    // A level camera over the default 8 m terrain sees the world end; over
    // a terrain the scene sized, that is the scene's choice.
    auto level = [](const std::string& terrain) {
        const Scene s = sceneFromJsonText(
            R"({"camera": {"position": [0, -3, 1.5], "look_at": [0, 0, 1.2]}, "terrain": )" + terrain + "}",
            "s.json", ".");
        const Frame f = prepareFrame(s, loadAsset(test::sourceDir() / "tests" / "data" / "small.btf"));
        return f.effects.warnings;
    };
    const auto byDefault = level(R"({"kind": "plane"})");
    ASSERT_EQ(byDefault.size(), 1u);
    EXPECT_NE(byDefault[0].find("the default terrain (8 x 8 m) ends in view"), std::string::npos)
        << byDefault[0];
    EXPECT_TRUE(level(R"({"kind": "plane", "size": [8, 8]})").empty());
}

TEST(Terrain, TileCoordinatesRepeatEveryTileSize) {
    Terrain t;
    t.kind = "hills";
    t.size = {4, 4};
    t.resolution = {8, 8};
    Mesh m = buildTerrain(t, 0.25f);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        EXPECT_FLOAT_EQ(m.uvs[v].x, m.positions[v].x / 0.25f);
        EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(m.normals[v], m.tangents[v]), 0.0f, 1e-5f);
    }
}
