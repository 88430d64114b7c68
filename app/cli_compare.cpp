// `turf compare`: how far one EXR is from another — RMSE, PSNR and SSIM of
// the colour, and where both have a coverage (an A channel, else Z < 1) how
// well their silhouettes agree (docs/design.md §6).
#include <cstdio>
#include <string>

#include "app/commands.h"
#include "base/error.h"
#include "base/float_image.h"
#include "base/image_metrics.h"

namespace turf {

void addCompareCommands(CLI::App& app, SetRun setRun) {
    auto* compare =
        app.add_subcommand("compare", "Compare two EXR images: colour error and silhouette agreement");
    static std::string first, second;
    static int band = 8;
    compare->add_option("a", first, "an EXR (a render's -o or --exr, or a truth)")->required();
    compare->add_option("b", second, "the EXR to compare it with (the reference, e.g. the truth)")
        ->required();
    compare
        ->add_option("--band", band, "score silhouettes within this many pixels of an edge (-1: everywhere)")
        ->check(CLI::Range(-1, 4096))
        ->capture_default_str();
    compare->callback([=] {
        setRun([] {
            const FloatImage a = readExr(first, "a"), b = readExr(second, "b");
            if (a.width != b.width || a.height != b.height)
                throw InputError(second, "size",
                                 std::to_string(b.width) + "x" + std::to_string(b.height) + " differs from " +
                                     first + "'s " + std::to_string(a.width) + "x" +
                                     std::to_string(a.height));
            if (a.channels.size() < 3 || b.channels.size() < 3)
                throw InputError(a.channels.size() < 3 ? first : second, "channels", "needs R, G and B");
            const ImageError e = compareImages(a, b);
            std::printf("colour: rmse %.5f  psnr %.2f dB  ssim %.4f\n", e.rmse, e.psnr, e.ssim);
            const CoverageAgreement g =
                compareCoverage(coverageOf(a, first), coverageOf(b, second), a.width, a.height, band);
            std::printf(
                "silhouettes (%zu pixels within %d of an edge): iou %.4f  mean |coverage difference| %.4f\n",
                g.pixels, band, g.iou, g.meanAbsDifference);
            const EdgeBandError eb = compareEdgeBand(a, coverageOf(a, first), b, coverageOf(b, second));
            std::printf(
                "edges (%s's partial coverage grown by 2 px, %zu pixels): rmse %.5f;  interior (%zu pixels): "
                "rmse %.5f;  edge position error %.3f px (signed %+.3f: + where %s covers more) over %.0f px "
                "of edge\n",
                second.c_str(), eb.bandPixels, eb.bandRmse, eb.interiorPixels, eb.interiorRmse,
                eb.positionError, eb.signedPositionError, first.c_str(), eb.edgeLength);
            return 0;
        });
    });
}

}  // namespace turf
