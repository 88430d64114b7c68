#include <cmath>
#include <filesystem>
#include <system_error>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "base/error.h"
#include "base/json_reader.h"
#include "scene/scene.h"

namespace turf {

using nlohmann::json;

glm::mat4 Camera::view() const {
    return glm::lookAt(position, lookAt, up);
}

glm::mat4 Camera::projection() const {
    return glm::perspective(glm::radians(fovYDeg), float(width) / float(height), nearPlane, farPlane);
}

namespace {

constexpr double kHuge = 1e6;  // metres: anything beyond is a mistake

glm::vec3 vec3Of(JsonReader& r, const std::string& key, glm::vec3 fallback, double lo, double hi,
                 bool required = false) {
    auto a =
        r.numbers<3>(key, {double(fallback.x), double(fallback.y), double(fallback.z)}, lo, hi, required);
    return glm::vec3(float(a[0]), float(a[1]), float(a[2]));
}

Toggle toggle(JsonReader& r, const std::string& key, Toggle fallback) {
    std::string f = fallback == Toggle::On ? "on" : fallback == Toggle::Off ? "off" : "auto";
    std::string s = r.choice(key, f, {"on", "off", "auto"});
    return s == "on" ? Toggle::On : s == "off" ? Toggle::Off : Toggle::Auto;
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
    std::filesystem::path path(p);
    return path.is_absolute() ? path : base / path;
}

// A mesh file the scene names, checked here so that the error names the
// scene and the field, not only a path.
std::filesystem::path meshFile(JsonReader& r, const std::string& key, const std::filesystem::path& base) {
    const std::string given = r.requiredString(key);
    const std::filesystem::path path = resolve(base, given);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(r.file(), r.field(key),
                         "\"" + given + "\" " +
                             (std::filesystem::exists(path, ec) ? "is not a file" : "does not exist") +
                             (path.string() == given ? "" : " (looked for " + path.string() + ")"));
    return path;
}

// camera: where it is, where it looks, its lens and its image.
void readCamera(JsonReader& r, const std::string& name, Camera& cam) {
    JsonReader c = r.object("camera");
    cam.position = vec3Of(c, "position", cam.position, -kHuge, kHuge, true);
    cam.lookAt = vec3Of(c, "look_at", cam.lookAt, -kHuge, kHuge, true);
    cam.up = vec3Of(c, "up", cam.up, -kHuge, kHuge);
    cam.fovYDeg = float(c.number("fov_y_deg", double(cam.fovYDeg), 1, 179));
    cam.nearPlane = float(c.number("near", double(cam.nearPlane), 1e-4, kHuge));
    cam.farPlane = float(c.number("far", double(cam.farPlane), 1e-4, kHuge));
    cam.width = c.integer("width", cam.width, 1, 16384);
    cam.height = c.integer("height", cam.height, 1, 16384);
    cam.samples = c.integer("samples", cam.samples, 1, 16);
    c.finish();
    if (!(cam.farPlane > cam.nearPlane))
        throw InputError(name, "camera.far", "must be greater than camera.near");
    if (double(cam.farPlane) / double(cam.nearPlane) > 1e7)
        throw InputError(name, "camera.far", "far / near above 1e7 leaves no depth precision");
    if (double(cam.width) * cam.height > 64.0 * 1024 * 1024)
        throw InputError(name, "camera.width", "width x height above 64 Mpixels");
    if (cam.samples != 1 && cam.samples != 4 && cam.samples != 16)
        throw InputError(name, "camera.samples", "must be 1, 4 or 16, found " + std::to_string(cam.samples));
    glm::vec3 fwd = cam.lookAt - cam.position;
    if (glm::length(fwd) < 1e-6f) throw InputError(name, "camera.look_at", "coincides with camera.position");
    if (glm::length(cam.up) < 1e-6f) throw InputError(name, "camera.up", "is a zero vector");
    if (glm::length(glm::cross(glm::normalize(fwd), glm::normalize(cam.up))) < 1e-4f)
        throw InputError(name, "camera.up", "is parallel to the view direction");
}

// sun: its direction, radiance and shadow map.
void readSun(JsonReader& r, const std::string& name, Scene& s) {
    JsonReader sun = r.object("sun");
    glm::vec3 d = vec3Of(sun, "direction", s.sunDirection, -kHuge, kHuge);
    if (!(glm::length(d) > 1e-6f)) throw InputError(name, "sun.direction", "is a zero vector");
    s.sunDirection = glm::normalize(d);
    s.sunRadiance = vec3Of(sun, "radiance", s.sunRadiance, 0, 1e4);
    s.shadowMapSize = sun.integer("shadow_map_size", s.shadowMapSize, 16, 8192);
    sun.finish();
}

// sky: the background (by default the bake's sky times the sun).
void readSky(JsonReader& r, Scene& s) {
    if (r.has("sky")) {
        JsonReader sky = r.object("sky");
        s.skyRadiance = vec3Of(sky, "radiance", s.skyRadiance, 0, 1e4, true);
        s.skyGiven = true;
        sky.finish();
    }
}

// terrain: its kind, size and resolution, or its mesh file.
void readTerrain(JsonReader& r, const std::string& name, const std::filesystem::path& baseDir, Terrain& ter) {
    JsonReader t = r.object("terrain");
    ter.kind = t.choice("kind", ter.kind, {"plane", "hills", "mesh"});
    ter.sizeGiven = t.has("size");
    auto size = t.numbers<2>("size", {double(ter.size[0]), double(ter.size[1])}, 1e-3, kHuge);
    ter.size = {float(size[0]), float(size[1])};
    auto res = t.numbers<2>("resolution", {double(ter.resolution[0]), double(ter.resolution[1])}, 1, 2048);
    ter.resolution = {int(res[0]), int(res[1])};
    if (res[0] != ter.resolution[0] || res[1] != ter.resolution[1])
        throw InputError(name, "terrain.resolution", "must be whole numbers");
    ter.amplitude = float(t.number("amplitude", double(ter.amplitude), -1e4, 1e4));
    ter.seed = std::uint64_t(t.integer("seed", int(ter.seed), 0, 1 << 30));
    if (ter.kind == "mesh") ter.path = meshFile(t, "path", baseDir);
    t.finish();
}

// grass: the BTF, the tile and layer sizes, the coefficients, the interpolation, the tiling.
void readGrass(JsonReader& r, const std::filesystem::path& baseDir, Grass& gr) {
    JsonReader g = r.object("grass");
    gr.btf = g.string("btf", gr.btf);
    if (gr.btf.rfind("preset:", 0) != 0) gr.btf = resolve(baseDir, gr.btf).string();
    gr.tileSize = float(g.number("tile_size", double(gr.tileSize), 1e-4, 1e4));
    gr.layerHeight = float(g.number("layer_height", double(gr.layerHeight), 0, 1e3));
    gr.lumaCoefficients = g.integer("luma_coefficients", gr.lumaCoefficients, 1, 256);
    gr.chromaCoefficients = g.integer("chroma_coefficients", gr.chromaCoefficients, 1, 256);
    const std::string interp = g.choice("direction_interpolation",
                                        gr.nearestDirection ? "nearest"
                                        : gr.parallax       ? "parallax"
                                                            : "three",
                                        {"three", "parallax", "nearest"});
    gr.nearestDirection = interp == "nearest";
    gr.parallax = interp == "parallax";
    gr.tiling = g.choice("tiling", gr.tiling, {"auto", "periodic", "turned"});
    g.finish();
}

// occluders[]: spheres, rocks and meshes.
void readOccluders(JsonReader& r, const std::filesystem::path& baseDir, std::vector<Occluder>& out) {
    for (JsonReader& o : r.objects("occluders")) {
        Occluder oc;
        oc.kind = o.choice("kind", "", {"sphere", "rock", "mesh"});
        if (oc.kind == "sphere") {
            oc.center = vec3Of(o, "center", oc.center, -kHuge, kHuge, true);
            oc.radius = float(o.requiredNumber("radius", 1e-5, 1e4));
        } else if (oc.kind == "rock") {
            oc.center = vec3Of(o, "center", oc.center, -kHuge, kHuge, true);
            oc.size = float(o.requiredNumber("size", 1e-5, 1e4));
            oc.seed = std::uint64_t(o.integer("seed", int(oc.seed), 0, 1 << 30));
            oc.color = glm::vec3(0.42f, 0.40f, 0.37f);
        } else {
            oc.path = meshFile(o, "path", baseDir);
            oc.translate = vec3Of(o, "translate", oc.translate, -kHuge, kHuge);
            oc.scale = float(o.number("scale", double(oc.scale), 1e-6, 1e6));
        }
        oc.color = vec3Of(o, "color", oc.color, 0, 1);
        oc.onTerrain = o.boolean("on_terrain", oc.onTerrain);
        o.finish();
        out.push_back(oc);
    }
}

// effects: on, off or auto for each (docs/design.md §5).
void readEffects(JsonReader& r, Effects& fx) {
    JsonReader e = r.object("effects");
    fx.silhouettes = toggle(e, "silhouettes", fx.silhouettes);
    fx.externalOcclusion = toggle(e, "external_occlusion", fx.externalOcclusion);
    fx.seamBlending = toggle(e, "seam_blending", fx.seamBlending);
    fx.chroma = toggle(e, "chroma", fx.chroma);
    fx.lod = toggle(e, "lod", fx.lod);
    fx.pyramid = toggle(e, "pyramid", fx.pyramid);
    fx.shadows = toggle(e, "shadows", fx.shadows);
    fx.selfShadows = toggle(e, "self_shadows", fx.selfShadows);
    fx.coverage = e.choice("coverage", fx.coverage, {"discard", "fractional"});
    e.finish();
}

}  // namespace

Scene sceneFromJsonText(const std::string& text, const std::string& name,
                        const std::filesystem::path& baseDir) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        throw InputError(name, "(json)", std::string("invalid JSON: ") + jsonMessage(e));
    }
    Scene s;
    s.file = name;
    JsonReader r(j, name, "");
    readCamera(r, name, s.camera);
    readSun(r, name, s);
    readSky(r, s);
    readTerrain(r, name, baseDir, s.terrain);
    readGrass(r, baseDir, s.grass);
    readOccluders(r, baseDir, s.occluders);
    readEffects(r, s.effects);
    r.finish();
    return s;
}

Scene readScene(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) throw InputError(path.string(), "(file)", "does not exist");
    if (std::filesystem::is_directory(path))
        throw InputError(path.string(), "(file)", "is a folder; a scene is one .json file");
    json j = parseJsonFile(path.string());  // line:column on syntax errors
    return sceneFromJsonText(j.dump(), path.string(), path.parent_path());
}

const char* defaultSceneJson() {
    return R"({
  "camera": { "position": [0.0, -4.6, 0.55], "look_at": [0.0, 1.0, 0.9], "up": [0, 0, 1],
              "fov_y_deg": 50, "near": 0.05, "far": 200, "width": 960, "height": 540 },
  "sun": { "direction": [-0.45, 0.55, 0.35], "radiance": [3.2, 3.0, 2.7] },
  "terrain": { "kind": "hills", "size": [12, 12], "resolution": [160, 160],
               "amplitude": 1.0, "seed": 4 },
  "grass": { "btf": "preset:demo", "tile_size": 0.25 },
  "occluders": [
    { "kind": "rock", "center": [-0.55, -2.6, 0.02], "size": 0.32, "seed": 3, "on_terrain": true },
    { "kind": "rock", "center": [0.9, -1.6, 0.06], "size": 0.45, "seed": 8, "on_terrain": true },
    { "kind": "sphere", "center": [0.15, -3.1, 0.07], "radius": 0.11, "color": [0.85, 0.82, 0.75],
      "on_terrain": true }
  ],
  "effects": { "silhouettes": "auto", "external_occlusion": "auto",
               "seam_blending": "auto", "chroma": "auto", "lod": "off" }
})";
}

Scene defaultScene() {
    return sceneFromJsonText(defaultSceneJson(), "(built-in default scene)", ".");
}

}  // namespace turf
