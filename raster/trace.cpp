// `turf trace`: one pixel's fragment stage, step by step, through the very
// functions of shaders/grass.glsl that `turf render` runs, ending in the
// value render wrote, compared bit for bit.
#include <bit>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "base/denormals.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"

namespace turf::raster {

namespace sh = turf::shader;

namespace {

struct Out {
    std::string text;
    void operator()(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
        char buf[1024];
        va_list ap;
        va_start(ap, fmt);
        std::vsnprintf(buf, sizeof buf, fmt, ap);
        va_end(ap);
        text += buf;
    }
};

std::string bits(float f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%08x", std::bit_cast<std::uint32_t>(f));
    return buf;
}

// Angles for humans only; the fragment stage itself never calls these.
void angles(glm::vec3 d, double& theta, double& phi) {
    double len = std::sqrt(double(d.x) * double(d.x) + double(d.y) * double(d.y) + double(d.z) * double(d.z));
    theta = len > 0 ? std::acos(std::clamp(double(d.z) / len, -1.0, 1.0)) * 180.0 / M_PI : 0.0;
    phi = std::atan2(double(d.y), double(d.x)) * 180.0 / M_PI;
    if (phi < 0) phi += 360.0;
}

void printWeights(Out& o, const char* what, const sh::DirectionWeights& w, const DirectionSet& set) {
    for (int k = 0; k < 3; ++k) {
        glm::vec3 d = set.directions[w.ids[k]];
        double th, ph;
        angles(d, th, ph);
        o("    %s %2d  (theta %5.1f, phi %5.1f)  weight %.7f\n", what, w.ids[k], th, ph, double(w.w[k]));
    }
}

}  // namespace

// The steps' textures, in the order grassFragment takes them.
struct Steps {
    const BtfTextures& t;
    sh::GrassDirections directions(const sh::GrassInputs& in, const sh::GrassParams& p) const {
        return sh::grassDirections(in, p, t.views.topologySampler(), t.views.pointSampler(),
                                   t.lights.topologySampler(), t.lights.pointSampler());
    }
    sh::GrassTexels texels(const sh::GrassDirections& d, const sh::TexelFootprint& f,
                           const sh::GrassInputs& in, const sh::GrassParams& p) const {
        return sh::grassTexels(d, f, in, p, t.meanSampler(), t.eigenSampler(0), t.eigenSampler(1),
                               t.eigenSampler(2), t.weightSampler(0), t.weightSampler(1), t.weightSampler(2));
    }
    sh::GrassDepth depth(const sh::GrassDirections& d, const sh::TexelFootprint& f, const sh::GrassInputs& in,
                         const sh::GrassParams& p) const {
        return sh::grassDepth(d, f, in, sh::layerRay(in, p), p, t.depthSampler(), t.depthShareSampler(),
                              t.views.pointSampler());
    }
    sh::ViewFootprints footprints(const sh::GrassDirections& d, const sh::TexelFootprint& f,
                                  const sh::PyramidLod& lod, const sh::GrassInputs& in,
                                  const sh::GrassDepth& z, const sh::GrassParams& p) const {
        return sh::viewFootprints(d, f, lod, in, z, p, t.views.pointSampler());
    }
    sh::GrassViewTexels viewTexels(const sh::GrassDirections& d, const sh::ViewFootprints& vf,
                                   const sh::GrassInputs& in, const sh::GrassParams& p) const {
        return sh::grassViewTexels(d, vf, in, p, t.meanSampler(), t.eigenSampler(0), t.eigenSampler(1),
                                   t.eigenSampler(2), t.weightSampler(0), t.weightSampler(1),
                                   t.weightSampler(2));
    }
    sh::GrassSun sun(const sh::GrassDirections& d, const sh::TexelFootprint& f, const sh::ViewFootprints& vf,
                     const sh::GrassInputs& in, const sh::GrassDepth& z, const sh::GrassParams& p,
                     const ShadowMap& sm) const {
        return sh::grassSun(d, f, vf, in, z, p, t.views.topologySampler(), t.views.pointSampler(),
                            t.depthSampler(), t.skySampler(), sm.sampler());
    }
};

double traceDepthDistance(const Frame& fr, const sh::GrassInputs& cellInputs) {
    DenormalsFlushed denormals;
    const Steps steps{fr.btf};
    const sh::GrassInputs in = sh::inCellFrame(cellInputs, sh::tileCellOf(cellInputs.uv, fr.grass), fr.grass);
    const sh::GrassDirections d = steps.directions(in, fr.grass);
    const sh::PyramidLod lod = sh::pyramidLod(in.worldPos, in.viewLocal, fr.grass);
    const sh::GrassDepth z = steps.depth(d, sh::pyramidFootprint(in.uv, lod, fr.grass), in, fr.grass);
    return z.reached > 0 ? double(z.distanceSum) / double(z.reached) : -1.0;
}

namespace {

// What each step returned, printed; tracePixel calls the steps.
void printInputs(Out& o, const sh::GrassInputs& in) {
    o("\nInputs (interpolated varyings, shaders/grass_inputs.glsl grassVertex)\n");
    o("    tile coordinates  uv = (%.7g, %.7g)\n", double(in.uv.x), double(in.uv.y));
    o("    view, local frame     (%.7f, %.7f, %.7f)\n", double(in.viewLocal.x), double(in.viewLocal.y),
      double(in.viewLocal.z));
    o("    light, local frame    (%.7f, %.7f, %.7f)\n", double(in.lightLocal.x), double(in.lightLocal.y),
      double(in.lightLocal.z));
    o("    world position        (%.7g, %.7g, %.7g), gl_FragCoord.z = %.9g\n", double(in.worldPos.x),
      double(in.worldPos.y), double(in.worldPos.z), double(in.fragCoordZ));
    o("    soil curvature (T, B) kTT %.6g  kTB %.6g  kBB %.6g per metre\n", double(in.curvature.x),
      double(in.curvature.y), double(in.curvature.z));
    double th, ph;
    angles(in.viewLocal, th, ph);
    o("    view  theta %.2f deg, phi %.2f deg", th, ph);
    angles(in.lightLocal, th, ph);
    o(";  light theta %.2f deg, phi %.2f deg\n", th, ph);
}

void printCell(Out& o, const sh::TileCell& c, const sh::GrassInputs& in, const sh::GrassParams& p) {
    o("\nStep cell: which turn of the tile the fragment's cell shows (grass_additions.glsl tileCellOf)\n");
    if (p.tiling == 0) {
        o("    periodic tiling (grass.tiling): every cell shows the one tile as it is\n");
        return;
    }
    static const char* const kTurns[8] = {"as it is",
                                          "mirrored in u",
                                          "mirrored in v",
                                          "turned by 180 degrees",
                                          "mirrored in its diagonal u = v",
                                          "turned by 270 degrees counter-clockwise",
                                          "turned by 90 degrees counter-clockwise",
                                          "mirrored in its diagonal u + v = 1"};
    o("    turned tiling (grass.tiling): cell (%d, %d) shows the tile %s (turn %d) and shifted by (%.6g, "
      "%.6g) "
      "tiles (btf_common.glsl cellHash)\n",
      c.cell.x, c.cell.y, kTurns[c.turn & 7], c.turn, double(c.shift.x), double(c.shift.y));
    o("    in the tile's frame (inCellFrame): uv = (%.7g, %.7g), view (%.7f, %.7f, %.7f), light (%.7f, %.7f, "
      "%.7f)\n",
      double(in.uv.x), double(in.uv.y), double(in.viewLocal.x), double(in.viewLocal.y),
      double(in.viewLocal.z), double(in.lightLocal.x), double(in.lightLocal.y), double(in.lightLocal.z));
}

void printDirections(Out& o, const sh::GrassDirections& d, const sh::GrassParams& p, const Frame& fr) {
    o("\nStep directions: three-direction interpolation (paper §3.3; grass.glsl grassDirections)\n");
    if (p.nearestDirection != 0)
        o("    nearest-direction interpolation (grass.direction_interpolation): one view, one light\n");
    printWeights(o, "view ", d.view, fr.views);
    printWeights(o, "light", d.light, fr.lights);
}

void printFootprint(Out& o, const sh::PyramidLod& lod, const sh::TexelFootprint& f,
                    const sh::GrassParams& p) {
    o("\nStep footprint: the texels, wrapping across tiles (§3.3; grass.glsl texelFootprint)\n");
    if (p.pyramidLevels > 1)
        o("    pyramid (grass_additions.glsl pyramidLod): level %d of %d at weight %.6f, level %d at %.6f "
          "(atlas "
          "coordinates)\n",
          lod.level, p.pyramidLevels, double(1.0f - lod.frac), lod.level + 1, double(lod.frac));
    for (int k = 0; k < f.count; ++k)
        o("    texel (%3d, %3d)  weight %.7f\n", f.texel[k].x, f.texel[k].y, double(f.w[k]));
}

// Fractional coverage's footprint (grass.glsl ReachFootprint): the spread
// of the pixel's rays' reach at the fragment and how deep each of its four
// sub-rays gets, as depthCoverage judges them, and the pass's coverage.
void printFootprint(Out& o, const sh::GrassDepth& z, const sh::GrassInputs& in, const sh::GrassParams& p,
                    const sh::GrassDirections& d, const BtfTextures& t) {
    const sh::LayerRay r = sh::layerRay(in, p);
    if (r.reachTiles >= 0 && r.reachTiles < r.layerTiles && r.reachTiles - r.entryTiles > 0) {
        // The path's share, for the view of most weight (grass.glsl pathShare).
        int b = 0;
        for (int k = 1; k < 3; ++k)
            if (d.view.w[k] > d.view.w[b]) b = k;
        const int id = d.view.ids[b];
        const sh::vec3 sampled = sh::directionOfPoint(sh::pointAt(t.views.pointSampler(), id));
        const float m = sh::pathMultiplicity(r.reachTiles - r.entryTiles, r.along, sh::tanOfSampled(sampled));
        // Of the samples inside the field, as depthCoverage conditions them.
        const sh::sampler2D table = t.depthShareSampler();
        const sh::TileEntry entry = sh::tileEntry(table, id, r.entryTiles, p);
        o("    the path's share (grass.glsl pathShare): its path inside is %.3g lengths of view %d's rays; "
          "the "
          "first meets what its texels hold, the rest what the tile holds: a share %.4f of view %d's blades "
          "lies above its reach (tileShare)\n",
          double(m), id, double(sh::tileShareInside(table, id, r.reachTiles, entry, p)), id);
    }
    const double tile = double(p.tileSize), width = double(r.px.widthTiles) * tile;
    // Over the field's wall (layerWalls): the reach centred above the top.
    const bool above = r.passedAbove;
    const float centre = r.centreTiles;
    if (above)
        o("    its ray passed %.4g m above the field's wall on the way (grass.glsl layerWalls): its "
          "pixel's reach is centred that far above the top\n",
          double(r.aboveTiles) * tile);
    if (!r.spreads) {
        o("    the pixel's footprint (grass.glsl reachFootprint): %.4g m here; %s, so the centre ray "
          "alone decides\n",
          width,
          !above && r.reachTiles < 0            ? "its rays never leave the layer"
          : !(r.px.widthTiles > 0)              ? "it has no width here"
          : !(r.shallowestTiles < r.layerTiles) ? "every ray of it reaches the soil"
          : above                               ? "no ray of it passes below the wall's top"
                                                : "its centre ray gets no deeper than it enters");
        return;
    }
    o("    the pixel's footprint (grass.glsl reachFootprint): its rays' reach spreads %.4g m here (%s), so "
      "its four sub-rays get",
      width, r.px.curved ? "under the curved top" : "at an end wall");
    const char* sep = "";
    for (float u : {-0.375f, -0.125f, 0.125f, 0.375f}) {
        const float reach = centre + u * r.px.widthTiles;
        o("%s %.4g m (%s)", sep, double(reach) * tile,
          reach >= r.layerTiles         ? "the soil"
          : reach - r.entryTiles > 0.0f ? "partial"
                                        : "no deeper than it enters: nothing");
        sep = ",";
    }
    o(" below the top; the coverage is their mean, %.6f (depthCoverage)\n", double(z.coverage));
}

void printDepth(Out& o, const sh::GrassDepth& z, const sh::GrassInputs& in, const sh::GrassParams& p) {
    o("\nStep depth: silhouette and depth (§3.3; grass.glsl grassDepth)\n");
    const float curved = p.silhouettes ? sh::layerExit(in.viewLocal, in.curvature, p.layerHeight) : -1.0f;
    if (z.exitDistance < 0)
        o("    the view ray never leaves the layer (grass.glsl layerExit, layerEnd): every depth sample but "
          "the "
          "sentinel is reached\n");
    else
        o("    the view ray leaves the layer after %.6g m, %s (grass.glsl %s)\n", double(z.exitDistance),
          curved >= 0 && curved <= z.exitDistance ? "the curved layer's top" : "the field's end",
          curved >= 0 && curved <= z.exitDistance ? "layerExit" : "layerEnd");
    if (z.entryDistance >= 3e38f)
        o("    the fragment lies on the proxy's apron, outside the field, and its ray never enters it "
          "(grass.glsl "
          "layerWalls): its centre ray reaches nothing\n");
    else if (z.entryDistance > 0)
        o("    the fragment lies on the proxy's apron, outside the field: its ray enters through the side "
          "wall "
          "after %.6g m (grass.glsl layerWalls); the samples met before lie outside\n",
          double(z.entryDistance));
    if (z.reachDepth >= 0 && z.reachDepth < p.layerHeight)
        o("    before that it gets %.4g m below the top, %.0f %% of the layer (grass.glsl reachDepth): a "
          "sample "
          "is reached\n    where its blade lies no deeper, and the share reached grows with the ray's longer "
          "path (depthCoverage)\n",
          double(z.reachDepth), 100.0 * double(z.reachDepth / p.layerHeight));
    else if (z.exitDistance >= 0)
        o("    before that it gets as deep as the soil (grass.glsl reachDepth): every sample is reached\n");
    o("    coverage %.6f (the share of the weight its ray meets blades in), reached weight %.6f, mean "
      "distance %.6f tile units\n",
      double(z.coverage), double(z.reached), z.reached > 0 ? double(z.distanceSum / z.reached) : -1.0);
    if (p.coveragePass == 0)
        o("    silhouette test %s: %s\n", p.silhouettes ? "on" : "off",
          z.keep ? "kept" : "discarded (coverage below 0.5)");
    else
        o("    fractional coverage, pass %d (docs/design.md §1.4): %s\n", p.coveragePass,
          p.coveragePass == 1 ? (z.keep ? "drawn whole: its rays meet every sample" : "not this pass's")
                              : (z.keep ? "drawn at alpha the share met" : "not this pass's"));
    o("    depth offset %s: window depth %.9g -> %.9g\n", p.depthOffset ? "on" : "off", double(in.fragCoordZ),
      double(z.depth));

    o("    blade point (where the view ray meets the blades) (%.6g, %.6g, %.6g)\n", double(z.point.x),
      double(z.point.y), double(z.point.z));
}

void printLod(Out& o, int used, const sh::GrassParams& p) {
    if (used != p.coefY)
        o("    level of detail (grass_additions.glsl lodCoefficients): %d of %d luminance coefficients "
          "here\n",
          used, p.coefY);
}

// The coefficients and colour steps with parallax: a footprint per sampled view.
sh::vec3 printParallaxColour(Out& o, const Steps& steps, const sh::GrassDirections& d,
                             const sh::ViewFootprints& vf, const sh::GrassInputs& in,
                             const sh::GrassParams& p) {
    o("\nStep footprint, parallax: where each sampled view saw the point the view ray meets "
      "(docs/design.md §1.4;\n"
      "    grass_additions.glsl viewFootprints)\n");
    for (int b = 0; b < 3; ++b) {
        if (d.view.w[b] == 0.0f) continue;
        o("    view %2d: uv (%.6f, %.6f), moved (%+.6f, %+.6f) tiles;", d.view.ids[b], double(vf.uv[b].x),
          double(vf.uv[b].y), double(vf.uv[b].x - in.uv.x), double(vf.uv[b].y - in.uv.y));
        for (int k = 0; k < vf.view[b].count; ++k)
            o(" (%d, %d) %.4f", vf.view[b].texel[k].x, vf.view[b].texel[k].y, double(vf.view[b].w[k]));
        o("\n");
    }
    const sh::GrassViewTexels t = steps.viewTexels(d, vf, in, p);
    o("\nStep coefficients, per sampled view: g_b = sum over lights wl wv_b F' (eq. 5), mean + U g_b at "
      "that view's own\n"
      "   footprint (eq. 4; grass_additions.glsl grassViewTexels)\n");
    printLod(o, t.count[0], p);
    for (int b = 0; b < 3; ++b)
        o("    view %2d (weight %.6f): Y %.7f  Cb %+.7f  Cr %+.7f\n", d.view.ids[b], double(d.view.w[b]),
          double(t.view[b].x), double(t.view[b].y), double(t.view[b].z));
    const sh::vec3 ycbcr = sh::blendViews(t);
    o("\nStep colour: the three views summed (grass_additions.glsl blendViews)\n");
    o("    Y %.7f  Cb %+.7f  Cr %+.7f\n", double(ycbcr.x), double(ycbcr.y), double(ycbcr.z));
    return ycbcr;
}

// The coefficients and colour steps on the footprint's texels.
sh::vec3 printTexelColour(Out& o, const Steps& steps, const sh::GrassDirections& d,
                          const sh::TexelFootprint& f, const sh::GrassInputs& in, const sh::GrassParams& p) {
    const sh::GrassTexels t = steps.texels(d, f, in, p);
    o("\nStep coefficients: g = sum wl wv F' (eq. 5) and eigen-texture sums per texel, mean + U g (eq. "
      "4;\n"
      "   grass.glsl grassTexels)\n");
    printLod(o, t.count[0], p);
    for (int ch = 0; ch < 3; ++ch) {
        o("    %-2s  %3d coefficients; first: ", kChannelNames[ch], t.count[ch]);
        for (int i = 0; i < std::min(4, t.count[ch]); ++i) o("%+.6f ", double(t.first[ch][i]));
        o("\n");
    }
    for (int k = 0; k < f.count; ++k) {
        o("    texel %d:", k);
        for (int ch = 0; ch < 3; ++ch) {
            if (t.count[ch] == 0 && ch > 0) continue;
            o("  %s = mean %.5f + sum %+.5f = %.6f;", kChannelNames[ch], double(t.mean[k][ch]),
              double(t.sum[k][ch]), double(t.mean[k][ch] + t.sum[k][ch]));
        }
        o("\n");
    }

    const sh::vec3 ycbcr = sh::blendTexels(t, f, p);
    o("\nStep colour: blended with the footprint's weights (grass.glsl blendTexels)\n");
    o("    Y %.7f  Cb %+.7f  Cr %+.7f\n", double(ycbcr.x), double(ycbcr.y), double(ycbcr.z));
    return ycbcr;
}

void printSun(Out& o, const sh::GrassSun& sun, sh::vec3 ycbcr, const sh::GrassParams& p) {
    o("\nStep sun: the local horizon and the shadow map (docs/design.md §5; grass_additions.glsl "
      "grassSun)\n");
    o("    above the local horizon (sun.glsl sunAboveHorizon, lowest sampled light z %.4f): %.6f\n",
      double(p.lowestLightZ), double(sun.horizon));
    if (p.shadows != 0)
        o("    shadow map %dx%d, %.3g mm texels (sun.glsl sunVisibility, 4x4 filter at the blade point): "
          "visibility %.6f\n",
          p.shadowMapSize, p.shadowMapSize, double(p.shadowTexelMeters) * 1000.0, double(sun.visibility));
    else
        o("    shadows off: visibility 1\n");
    if (p.selfShadows != 0)
        o("    self-shadowing at run time (grass_additions.glsl runtimeSelfShadow, a shadow-free BTF): "
          "%.6f\n",
          double(sun.selfShadow));
    if (sun.direct < 1.0f) {
        o("    sky's part alone (sky maps, same weights): Y %.7f  Cb %+.7f  Cr %+.7f\n", double(sun.sky.x),
          double(sun.sky.y), double(sun.sky.z));
        const sh::vec3 lit = sh::sunlit(ycbcr, sun, p);
        o("    sky + %.6f (btf - sky) = Y %.7f  Cb %+.7f  Cr %+.7f\n", double(sun.direct), double(lit.x),
          double(lit.y), double(lit.z));
    } else {
        o("    all of the sun arrives: the colour step's colour unchanged\n");
    }
}

// The steps before the depth step, printed: the inputs, the directions and
// the footprint, as grassSteps computes them.
struct FirstSteps {
    sh::GrassInputs in;
    sh::GrassDirections d;
    sh::PyramidLod lod;
    sh::TexelFootprint f;
};

FirstSteps printFirstSteps(Out& o, const Frame& fr, const sh::GrassInputs& cellInputs) {
    const sh::GrassParams& p = fr.grass;
    printInputs(o, cellInputs);
    const sh::TileCell cell = sh::tileCellOf(cellInputs.uv, p);
    const sh::GrassInputs in = sh::inCellFrame(cellInputs, cell, p);
    printCell(o, cell, in, p);
    FirstSteps s{in, Steps{fr.btf}.directions(in, p), sh::pyramidLod(in.worldPos, in.viewLocal, p), {}};
    printDirections(o, s.d, p, fr);
    s.f = sh::pyramidFootprint(in.uv, s.lod, p);
    printFootprint(o, s.lod, s.f, p);
    return s;
}

// A sky pixel of a frame with silhouettes on: the grass fragment the frame
// would show there with silhouettes off, and the depth step that cut it.
void traceCutFragment(Out& o, const Frame& fr, std::size_t pix) {
    Frame open = fr;
    open.grass.silhouettes = 0;
    open.effects.fractionalCoverage = false;
    RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    const RenderOutput r = renderCpu(open, opt);
    if (r.coverage.draw[pix] != grassDrawIndex(open)) {
        o("  nothing was drawn here: no proxy triangle covers the pixel's centre.\n");
        return;
    }
    DenormalsFlushed denormals;
    o("  the grass was a silhouette: the nearest proxy fragment here, cut by the depth step:\n\n");
    const FirstSteps s = printFirstSteps(o, fr, capturedInputs(r.fb, pix));
    // With fractional coverage, pass 2's depth step: the share it met.
    sh::GrassParams p = fr.grass;
    if (fr.effects.fractionalCoverage) p.coveragePass = 2;
    const sh::GrassDepth z = Steps{fr.btf}.depth(s.d, s.f, s.in, p);
    printDepth(o, z, s.in, p);
    if (fr.effects.fractionalCoverage) {
        printFootprint(o, z, s.in, p, s.d, fr.btf);
        o("    fractional coverage: no sample reached, so neither pass draws it\n");
    }
}

}  // namespace

std::string tracePixel(const Frame& fr, int x, int yTop) {
    const int W = fr.scene.camera.width, H = fr.scene.camera.height;
    const int y = H - 1 - yTop;  // GL rows count from the bottom
    RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    RenderOutput r = renderCpu(fr, opt);
    const std::size_t pix = r.fb.index(x, y);
    const glm::vec4 written = r.fb.color[pix];
    Out o;
    o("turf trace: pixel (%d, %d) of %dx%d (GL window row %d)\n", x, yTop, W, H, y);
    for (const std::string& w : fr.effects.warnings) o("  warning: %s\n", w.c_str());
    const int drawId = r.coverage.draw[pix];
    if (drawId != grassDrawIndex(fr)) {
        const char* what = drawId < 0 ? "the sky (nothing was drawn here, or the grass was a silhouette)"
                                      : "an occluder (Lambert)";
        o("  this pixel shows %s; no grass fragment survived here.\n", what);
        o("  value written: (%.7g, %.7g, %.7g)\n", double(written.x), double(written.y), double(written.z));
        if (drawId < 0 && fr.grass.silhouettes != 0) traceCutFragment(o, fr, pix);
        return o.text;
    }

    // The steps of grassFragment (shaders/grass_steps.glsl), called in its order;
    // every decision is made inside them, this only prints what they return.
    DenormalsFlushed denormals;
    const Steps steps{fr.btf};
    const FirstSteps first = printFirstSteps(o, fr, capturedInputs(r.fb, pix));
    const sh::GrassInputs& in = first.in;
    const sh::GrassDirections& d = first.d;
    const sh::PyramidLod& lod = first.lod;
    const sh::TexelFootprint& f = first.f;

    // The depth step runs before the coefficients, as in grassSteps (parallax
    // reads its distance).
    // Fractional coverage (docs/design.md §1.4): the pass whose fragment the
    // pixel shows, pass 2's where it draws one (its capture is kept there).
    const bool fractional = fr.effects.fractionalCoverage;
    sh::GrassParams drawn = fr.grass;
    if (fractional) {
        drawn.coveragePass = 2;
        if (!steps.depth(d, f, in, drawn).keep) drawn.coveragePass = 1;
    }
    const sh::GrassParams& p = drawn;
    const sh::GrassDepth z = steps.depth(d, f, in, p);
    printDepth(o, z, in, p);
    if (fractional) {
        printFootprint(o, z, in, p, d, fr.btf);
        if (p.coveragePass == 2)
            o("    fractional coverage: the pixel's rays reach a share %.6f of its samples' coverage: pass 2 "
              "draws it at that alpha over what pass 1 drew behind (grass_additions.glsl coverageOver)\n",
              double(z.alpha));
        else
            o("    fractional coverage: the ray reaches every sample: pass 1 draws it whole\n");
    }

    const sh::ViewFootprints vf = steps.footprints(d, f, lod, in, z, p);
    const sh::vec3 ycbcr = p.parallax != 0 ? printParallaxColour(o, steps, d, vf, in, p)
                                           : printTexelColour(o, steps, d, f, in, p);

    const sh::GrassSun sun = steps.sun(d, sh::texelFootprint(in.uv, p), vf, in, z, p, r.shadowMap);
    printSun(o, sun, ycbcr, p);

    const sh::GrassFragment frag = sh::grassOutput(sh::sunlit(ycbcr, sun, p), z, p);
    o("\nStep output: YCbCr -> linear RGB under the sun (grass.glsl grassOutput)\n");
    o("    rgb = (%.7g, %.7g, %.7g), alpha %.7g\n", double(frag.color.x), double(frag.color.y),
      double(frag.color.z), double(frag.color.w));
    sh::vec4 pixel = frag.color;
    if (p.coveragePass == 2 && pix < r.behindPartial.size()) {
        // Pass 2's fragment over pass 1's pixel (coverage.frag, the oracle's partialPass).
        const glm::vec4 b = r.behindPartial[pix];
        pixel = sh::coverageOver(frag.color, sh::vec4(b.x, b.y, b.z, b.w));
        o("    composited over pass 1's pixel (%.7g, %.7g, %.7g, alpha %.7g) (grass_additions.glsl "
          "coverageOver):\n    (%.7g, %.7g, %.7g), alpha %.7g\n",
          double(b.x), double(b.y), double(b.z), double(b.w), double(pixel.x), double(pixel.y),
          double(pixel.z), double(pixel.w));
    }
    bool same = true;
    for (int c = 0; c < 4; ++c)
        same = same && std::bit_cast<std::uint32_t>(pixel[c]) == std::bit_cast<std::uint32_t>(written[c]);
    o("\nturf render wrote (%s, %s, %s, %s): %s\n", bits(written.x).c_str(), bits(written.y).c_str(),
      bits(written.z).c_str(), bits(written.w).c_str(), same ? "the same bits" : "DIFFERENT BITS (a bug)");
    return o.text;
}

}  // namespace turf::raster
