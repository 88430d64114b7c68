#include "raster/framebuffer.h"

namespace turf::raster {

FloatImage toImage(const Framebuffer& fb) {
    FloatImage img;
    img.width = fb.width;
    img.height = fb.height;
    img.channels = {"R", "G", "B", "Z"};
    img.pixels.resize(std::size_t(fb.width) * fb.height * 4);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            std::size_t src = fb.index(x, fb.height - 1 - y), dst = (std::size_t(y) * fb.width + x) * 4;
            for (int c = 0; c < 3; ++c) img.pixels[dst + c] = fb.color[src][c];
            img.pixels[dst + 3] = fb.depth[src];
        }
    return img;
}

}  // namespace turf::raster
