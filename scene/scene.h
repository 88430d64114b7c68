// A scene (docs/design.md §9): camera, sun, terrain, grass, occluders and the
// effects it asks for. Read strictly from JSON by scene/scene_file.cpp.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace turf {

struct Camera {
    glm::vec3 position{0, -3, 1.5f}, lookAt{0, 0, 0}, up{0, 0, 1};
    float fovYDeg = 45, nearPlane = 0.05f, farPlane = 500;
    int width = 1280, height = 720;
    int samples = 1;  // per pixel: 1, 4 or 16 on an ordered grid (scene/pixel_samples.h)

    glm::mat4 view() const;
    glm::mat4 projection() const;  // OpenGL convention, depth range [-1, 1] in NDC
    glm::mat4 viewProjection() const { return projection() * view(); }
};

struct Terrain {
    std::string kind = "plane";  // plane | hills | mesh
    std::array<float, 2> size{8, 8};
    bool sizeGiven = false;  // the scene file set terrain.size (else the 8 m default)
    std::array<int, 2> resolution{64, 64};
    float amplitude = 2.0f;
    std::uint64_t seed = 1;
    std::filesystem::path path;  // mesh
};

struct Occluder {
    std::string kind;  // sphere | rock | mesh
    glm::vec3 center{0};
    float radius = 0.1f;  // sphere
    float size = 0.5f;    // rock
    std::uint64_t seed = 1;
    std::filesystem::path path;  // mesh
    glm::vec3 translate{0};
    float scale = 1;
    glm::vec3 color{0.5f, 0.5f, 0.5f};
    bool onTerrain = false;  // center.z (or translate.z) is height above the terrain
};

enum class Toggle { Off, On, Auto };

struct Effects {
    Toggle silhouettes = Toggle::Auto, externalOcclusion = Toggle::Auto, seamBlending = Toggle::Auto,
           chroma = Toggle::Auto, lod = Toggle::Off, shadows = Toggle::Auto, selfShadows = Toggle::Auto,
           pyramid = Toggle::Off;  // the BTF pyramid (docs/design.md §1.4, filtering)
    // Where silhouettes cut a fragment: "fractional" (the default: the
    // reached share, composited over what lies behind) or "discard" (the
    // paper's: kept at half its samples reached); docs/design.md §1.4.
    std::string coverage = "fractional";
};

struct Grass {
    std::string btf = "preset:demo";  // a path or preset:NAME
    float tileSize = 0.25f;
    float layerHeight = -1;     // metres; < 0: the asset's h x tile size
    int lumaCoefficients = -1;  // < 0: all the asset has
    int chromaCoefficients = -1;
    bool nearestDirection = false;  // "direction_interpolation": "nearest" (the study's knob)
    bool parallax = false;          // "direction_interpolation": "parallax" (docs/design.md §1.4)
    // "tiling": "turned" shows each cell of the tile grid turned and shifted,
    // chosen by a hash of the cell (docs/design.md §1.4, tiling); "periodic"
    // repeats the one tile; "auto" (the default) turns where the asset was
    // baked in the turned context, else repeats.
    std::string tiling = "auto";
};

struct Scene {
    std::filesystem::path file;  // where it was read from ("" = built in)
    Camera camera;
    glm::vec3 sunDirection{0.3f, -0.5f, 0.8f};  // normalised on load
    glm::vec3 sunRadiance{3, 3, 3};
    int shadowMapSize = 1024;  // sun.shadow_map_size: texels per side of the sun's shadow map
    bool skyGiven = false;
    glm::vec3 skyRadiance{0.6f, 0.75f, 0.95f};
    Terrain terrain;
    Grass grass;
    std::vector<Occluder> occluders;
    Effects effects;
};

// Reads and validates a scene file; throws InputError "file: field: what".
Scene readScene(const std::filesystem::path& path);
Scene sceneFromJsonText(const std::string& text, const std::string& name,
                        const std::filesystem::path& baseDir);
// The built-in default scene: a hillside whose crest stands against the sky,
// two rocks and a ball in the grass, a low sun.
Scene defaultScene();
const char* defaultSceneJson();

}  // namespace turf
