// Renders a scene with turf's CPU oracle from an installed turf and compares
// it with a golden EXR to the bit: render_golden SCENE.json GOLDEN.exr.
#include <cstdio>
#include <cstring>

#include "base/float_image.h"
#include "btf/asset.h"
#include "raster/renderer.h"
#include "scene/frame.h"
#include "scene/scene.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: render_golden SCENE.json GOLDEN.exr\n");
        return 2;
    }
    const turf::Scene scene = turf::readScene(argv[1]);
    const turf::Frame frame = turf::prepareFrame(scene, turf::loadAsset(scene.grass.btf));
    const turf::FloatImage actual = turf::raster::toImage(turf::raster::renderCpu(frame).fb);
    const turf::FloatImage golden = turf::readExr(argv[2], actual.width, actual.height, 4, "golden");
    std::size_t differing = 0;
    for (std::size_t i = 0; i < actual.pixels.size(); ++i)
        differing += std::memcmp(&actual.pixels[i], &golden.pixels[i], sizeof(float)) != 0;
    std::printf("%dx%d: %zu of %zu floats differ from %s\n", actual.width, actual.height, differing,
                actual.pixels.size(), argv[2]);
    return differing == 0 ? 0 : 1;
}
