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

double traceDepthDistance(const Frame& fr, const GrassInputs& in) {
    DenormalsFlushed denormals;
    const BtfTextures& t = fr.btf;
    glm::vec3 vl(in.viewLocal[0], in.viewLocal[1], in.viewLocal[2]);
    sh::DirectionWeights vw = sh::directionWeights(vl, t.views.topologySampler(), t.views.pointSampler());
    sh::GrassParams p;
    p.btfWidth = fr.grass.btfWidth;
    p.btfHeight = fr.grass.btfHeight;
    p.seamBlending = fr.grass.seamBlending;
    sh::TexelFootprint f = sh::texelFootprint(glm::vec2(in.uv[0], in.uv[1]), p);
    sh::vec2 cd = sh::depthCoverage(f, vw, t.depthSampler());
    return cd.x > 0 ? double(cd.y) / double(cd.x) : -1.0;
}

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
    const int drawId = r.coverage.draw[pix];
    const bool isBackstop = fr.hasBackstop && drawId == backstopDrawIndex(fr);
    if (drawId != grassDrawIndex(fr) && !isBackstop) {
        const char* what = drawId < 0 ? "the sky (nothing was drawn here)" : "an occluder (Lambert)";
        o("  this pixel shows %s; no grass fragment survived here.\n", what);
        o("  value written: (%.7g, %.7g, %.7g)\n", double(written.x), double(written.y), double(written.z));
        return o.text;
    }

    DenormalsFlushed denormals;
    const float* c = &r.fb.capture[pix * r.fb.captureStride];
    glm::vec2 uv(c[0], c[1]);
    glm::vec3 vl(c[2], c[3], c[4]), ll(c[5], c[6], c[7]), wp(c[8], c[9], c[10]);
    const float fragZ = c[11];
    const sh::GrassParams p = sh::toGrassParams(isBackstop ? fr.backstop : fr.grass);
    const BtfTextures& t = fr.btf;

    if (isBackstop)
        o("  the grass proxy discarded a silhouette here; this is the backstop (the same grass stage on the\n"
          "  soil surface, silhouettes and depth offset off)\n");
    o("\n1. Inputs (interpolated varyings, shaders/grass.glsl grassVertex)\n");
    o("    tile coordinates  uv = (%.7g, %.7g)\n", double(uv.x), double(uv.y));
    o("    view, local frame     (%.7f, %.7f, %.7f)\n", double(vl.x), double(vl.y), double(vl.z));
    o("    light, local frame    (%.7f, %.7f, %.7f)\n", double(ll.x), double(ll.y), double(ll.z));
    o("    world position        (%.7g, %.7g, %.7g), gl_FragCoord.z = %.9g\n", double(wp.x), double(wp.y),
      double(wp.z), double(fragZ));
    double th, ph;
    angles(vl, th, ph);
    o("    view  theta %.2f deg, phi %.2f deg", th, ph);
    angles(ll, th, ph);
    o(";  light theta %.2f deg, phi %.2f deg\n", th, ph);

    o("\n2. Three-direction interpolation (paper §3.3; btf_common.glsl directionWeights)\n");
    sh::DirectionWeights vw = sh::directionWeights(vl, t.views.topologySampler(), t.views.pointSampler());
    sh::DirectionWeights lw = sh::directionWeights(ll, t.lights.topologySampler(), t.lights.pointSampler());
    if (p.nearestDirection != 0) {
        vw = sh::nearestOnly(vw);
        lw = sh::nearestOnly(lw);
        o("    nearest-direction interpolation (grass.direction_interpolation): one view, one light\n");
    }
    printWeights(o, "view ", vw, fr.views);
    printWeights(o, "light", lw, fr.lights);

    o("\n3. Interpolated coefficients g = sum wl wv F' (eq. 5; grass.glsl coefficientGroup)\n");
    const int coefY = sh::lodCoefficients(wp, p);
    if (coefY != p.coefY)
        o("    level of detail (grass.glsl lodCoefficients): %d of %d luminance coefficients here\n", coefY,
          p.coefY);
    const int groups[3] = {(coefY + 3) / 4, p.chroma ? (p.coefCb + 3) / 4 : 0,
                           p.chroma ? (p.coefCr + 3) / 4 : 0};
    const int counts[3] = {coefY, p.coefCb, p.coefCr};
    static sh::vec4 g[3][sh::MAX_GROUPS];
    for (int ch = 0; ch < 3; ++ch) {
        for (int k = 0; k < groups[ch]; ++k)
            g[ch][k] =
                sh::coefficientGroup(t.weightSampler(ch), k, sh::imagePairs(lw, vw, p.numViews), counts[ch]);
        o("    %-2s  %3d coefficients; first: ", kChannelNames[ch], groups[ch] ? counts[ch] : 0);
        for (int i = 0; i < std::min(4, groups[ch] * 4); ++i) o("%+.6f ", double(g[ch][i / 4][i % 4]));
        o("\n");
    }

    o("\n4. Texel footprint, wrapping across tiles (§3.3; grass.glsl texelFootprint)\n");
    sh::TexelFootprint f = sh::texelFootprint(uv, p);
    for (int k = 0; k < 4; ++k)
        o("    texel (%3d, %3d)  weight %.7f\n", f.texel[k].x, f.texel[k].y, double(f.w[k]));

    o("\n5. Eigen-texture sums per texel (eq. 4: mean + U g; grass.glsl eigenSum)\n");
    float sum[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k) {
        sh::vec4 m = sh::texelFetch(t.meanSampler(), f.texel[k], 0);
        o("    texel %d:", k);
        for (int ch = 0; ch < 3; ++ch) {
            if (ch > 0 && !p.chroma) continue;
            float e = sh::eigenSum(t.eigenSampler(ch), f.texel[k], g[ch], groups[ch]);
            float v = m[ch] + e;
            sum[ch] = sum[ch] + f.w[k] * v;
            sh::vec4 u0 = sh::texelFetch(t.eigenSampler(ch), sh::ivec3(f.texel[k].x, f.texel[k].y, 0), 0);
            o("  %s = mean %.5f + (U0 g0 %+.5f, ...) total %+.5f = %.6f;", kChannelNames[ch], double(m[ch]),
              double(u0.x * g[ch][0].x), double(e), double(v));
        }
        o("\n");
    }
    o("    blended: Y %.7f  Cb %+.7f  Cr %+.7f\n", double(sum[0]), double(sum[1]), double(sum[2]));

    o("\n6. Silhouette and depth (§3.3; grass.glsl depthCoverage, offsetDepth)\n");
    sh::vec2 cd = sh::depthCoverage(f, vw, t.depthSampler());
    float fade = sh::horizonFade(vl, p.viewHullRadius);
    bool keep = p.silhouettes == 0 || cd.x * fade >= 0.5f;
    o("    coverage %.6f (weight of samples that hit a blade), mean distance %.6f tile units\n", double(cd.x),
      cd.x > 0 ? double(cd.y / cd.x) : -1.0);
    o("    horizon fade %.6f (1 inside the view set's hull, 0 at the horizon): coverage %.6f\n", double(fade),
      double(cd.x * fade));
    o("    silhouette test %s: %s\n", p.silhouettes ? "on" : "off",
      keep ? "kept" : "discarded (coverage below 0.5)");
    float depth = sh::offsetDepth(wp, vl, cd, fragZ, p);
    o("    depth offset %s: window depth %.9g -> %.9g\n", p.depthOffset ? "on" : "off", double(fragZ),
      double(depth));

    o("\n7. YCbCr -> linear RGB under the sun (btf_common.glsl ycbcrToRgb)\n");
    sh::vec3 rgb = sh::ycbcrToRgb(sum[0], sum[1], sum[2]) * p.sunRadiance;
    o("    rgb = (%.7g, %.7g, %.7g)\n", double(rgb.x), double(rgb.y), double(rgb.z));
    bool same = std::bit_cast<std::uint32_t>(rgb.x) == std::bit_cast<std::uint32_t>(written.x) &&
                std::bit_cast<std::uint32_t>(rgb.y) == std::bit_cast<std::uint32_t>(written.y) &&
                std::bit_cast<std::uint32_t>(rgb.z) == std::bit_cast<std::uint32_t>(written.z);
    o("\nturf render wrote (%s, %s, %s): %s\n", bits(written.x).c_str(), bits(written.y).c_str(),
      bits(written.z).c_str(), same ? "the same bits" : "DIFFERENT BITS (a bug)");
    return o.text;
}

}  // namespace turf::raster
