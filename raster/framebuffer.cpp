#include "raster/framebuffer.h"

namespace turf::raster {

namespace {

FloatImage imageOf(const Framebuffer& fb, bool withCoverage) {
    FloatImage img;
    img.width = fb.width;
    img.height = fb.height;
    img.channels = withCoverage ? std::vector<std::string>{"R", "G", "B", "A", "Z"}
                                : std::vector<std::string>{"R", "G", "B", "Z"};
    const std::size_t nc = img.channels.size();
    img.pixels.resize(std::size_t(fb.width) * fb.height * nc);
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            std::size_t src = fb.index(x, fb.height - 1 - y), dst = (std::size_t(y) * fb.width + x) * nc;
            for (int c = 0; c < 3; ++c) img.pixels[dst + c] = fb.color[src][c];
            if (withCoverage) img.pixels[dst + 3] = fb.color[src].w;
            img.pixels[dst + nc - 1] = fb.depth[src];
        }
    return img;
}

}  // namespace

FloatImage toImage(const Framebuffer& fb) {
    return imageOf(fb, false);
}

FloatImage toImageWithCoverage(const Framebuffer& fb) {
    return imageOf(fb, true);
}

}  // namespace turf::raster
