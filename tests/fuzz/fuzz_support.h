// Shared by the libFuzzer targets and the regression test
// (BadInput.EveryFuzzRegressionInputIsRefusedOrRead in tests/stability_test.cpp):
// what one input means to each target. Each harness returns normally or
// throws InputError; anything else (another exception, a crash, a sanitizer
// report) is a bug. Every input a fuzz run finds goes into
// tests/data/regressions/<target>/ and is run by both.
#pragma once

#include <unistd.h>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bake/bake_config.h"
#include "base/error.h"
#include "base/float_image.h"
#include "btf/asset.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace turf::fuzz {

inline std::filesystem::path scratch(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("turf_fuzz_" + std::to_string(::getpid())) / name;
    std::filesystem::create_directories(p.parent_path());
    return p;
}

// A private copy of tests/data/small.btf to mutate.
inline std::filesystem::path copyOfTestAsset(const std::string& name) {
    std::filesystem::path d = scratch(name);
    std::filesystem::remove_all(d);
    std::filesystem::copy(std::filesystem::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf", d);
    return d;
}

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
}

// The scene parser.
inline void scene(const std::string& bytes) {
    turf::sceneFromJsonText(bytes, "fuzz.json", "/nonexistent");
}

// The bake config parser (a JSON syntax error is not its business).
inline void bakeConfig(const std::string& bytes) {
    nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
    if (j.is_discarded()) return;
    turf::BakeConfig c = turf::bakeConfigFromJson(j, "fuzz.json", turf::presetConfig("test"));
    (void)turf::toJson(c);
}

// The asset manifest and everything validated behind it: the input replaces
// manifest.json of a copy of tests/data/small.btf; checksums are off so that
// malformed sizes, direction sets and grids are reached.
inline void manifest(const std::string& bytes) {
    static const std::filesystem::path dir = copyOfTestAsset("manifest.btf");
    writeBytes(dir / "manifest.json", bytes);
    turf::loadAssetUnchecked(dir);
}

// One asset data file through the asset's EXR reader (OpenImageIO behind
// turf's size and value checks), as loadAsset reads weights_Cb.exr of
// tests/data/small.btf: 4 x 207 texels, one channel. Cheaper than loading a
// whole asset per input, so a run reaches far more inputs. Only inputs with
// OpenEXR's magic number are read: for anything else OpenImageIO tries every
// format it knows (LibRaw's alone costs ~10 ms an input), which is not the
// EXR decoder this target is for.
inline void exr(const std::string& bytes) {
    static const std::string magic("\x76\x2f\x31\x01", 4);
    if (bytes.compare(0, 4, magic) != 0) return;
    static const std::filesystem::path path = scratch("weights_Cb.exr");
    writeBytes(path, bytes);
    (void)turf::readExr(path, 4, 207, 1, "weights_Cb.exr");
}

// The OBJ loader (tinyobjloader behind turf's checks).
inline void obj(const std::string& bytes) {
    static const std::filesystem::path path = scratch("input.obj");
    writeBytes(path, bytes);
    (void)turf::loadObj(path);
}

// By target name (the folder names of tests/fuzz/corpus/ and
// tests/data/regressions/); false for an unknown name.
inline bool run(const std::string& target, const std::string& bytes) {
    if (target == "scene")
        scene(bytes);
    else if (target == "bake_config")
        bakeConfig(bytes);
    else if (target == "manifest")
        manifest(bytes);
    else if (target == "exr")
        exr(bytes);
    else if (target == "obj")
        obj(bytes);
    else
        return false;
    return true;
}

// The libFuzzer entry point's body: InputError is the expected answer.
inline int fuzzOne(void (*harness)(const std::string&), const std::uint8_t* data, std::size_t size) {
    try {
        harness(std::string(reinterpret_cast<const char*>(data), size));
    } catch (const turf::InputError&) {
    }
    return 0;
}

}  // namespace turf::fuzz
