// The GL back end on whatever GL this machine has (llvmpipe in CI): the
// shaders compile with glslangValidator, shared functions agree bit for bit,
// fragment replay is bit-identical, and the whole pipeline differs only on
// triangles llvmpipe clips. A test may skip only when no display can be made
// and TURF_REQUIRE_GL is not set (scripts/test sets it).
#include <bit>
#include <cstdlib>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "base/denormals.h"
#include "btf/direction_textures.h"
#include "btf/shader_cpu.h"
#include "gpu/gl_context.h"
#include "gpu/gl_probe.h"
#include "gpu/gl_program.h"
#include "gpu/gl_renderer.h"
#include "gpu/replay_kit.h"
#include "gpu/viewer.h"
#include "lab/parity.h"
#include "lab/pixel_verdict.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "test_support.h"

using namespace turf;

namespace {

bool requireGl() {
    const char* r = std::getenv("TURF_REQUIRE_GL");
    return r && std::string(r) == "1";
}

#define NEED_GL()                                                                       \
    do {                                                                                \
        std::string why;                                                                \
        if (!gpu::GlContext::available(&why)) {                                         \
            if (requireGl()) FAIL() << "no GL context, and TURF_REQUIRE_GL=1: " << why; \
            GTEST_SKIP() << "no GL context: " << why;                                   \
        }                                                                               \
    } while (0)

}  // namespace

TEST(Glsl, EveryStageCompilesWithGlslangValidator) {
    if (std::system("command -v glslangValidator >/dev/null 2>&1") != 0) {
        if (requireGl()) FAIL() << "glslangValidator missing (Debian glslang-tools)";
        GTEST_SKIP() << "glslangValidator missing";
    }
    // Every stage of every program, as the renderer builds them.
    struct Case {
        gpu::ShaderStage stage;
        std::string defines;
    };
    std::vector<Case> cases;
    for (gpu::Program p : {gpu::Program::Grass, gpu::Program::GrassCapture, gpu::Program::GrassReplay,
                           gpu::Program::GrassReplaySteps, gpu::Program::Lambert, gpu::Program::ShadowCaster})
        for (const gpu::ShaderStage& st : gpu::programStages(p)) cases.push_back({st, ""});
    for (const gpu::ShaderStage& st : gpu::programStages(gpu::Program::Grass))
        if (st.type == GL_FRAGMENT_SHADER) cases.push_back({st, "#define TURF_WRITES_DEPTH 1\n"});
    int i = 0;
    for (const Case& c : cases) {
        const char* ext = c.stage.type == GL_VERTEX_SHADER ? "vert" : "frag";
        std::string src = gpu::stageSource(c.stage, c.defines);
        std::string path =
            (std::filesystem::temp_directory_path() /
             ("turf_glsl_" + std::to_string(::getpid()) + "_" + std::to_string(i++) + "." + ext))
                .string();
        std::ofstream(path) << src;
        int rc = std::system(("glslangValidator " + path + " > " + path + ".log 2>&1").c_str());
        std::ifstream log(path + ".log");
        std::string text((std::istreambuf_iterator<char>(log)), {});
        EXPECT_EQ(rc, 0) << c.stage.files.back() << ":\n" << text;
    }
}

TEST(GlProbe, SharedFunctionsAgreeBitForBit) {
    NEED_GL();
    gpu::GlContext ctx(16, 16);
    flushDenormals();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-2, 2);
    std::vector<glm::vec4> a(30000), b(30000);
    for (auto& v : a) v = glm::vec4(u(rng), u(rng), u(rng), u(rng));
    for (auto& v : b) v = glm::vec4(u(rng), u(rng), u(rng), std::abs(u(rng)) + 0.05f);
    // Hard inputs too: zeros, denormals, huge values, exact poles.
    a[0] = glm::vec4(0), a[1] = glm::vec4(0, 0, 1, 0), a[2] = glm::vec4(1e-40f, 1e-40f, 1e-40f, 0);
    a[3] = glm::vec4(3e38f, 1, 1, 1), a[4] = glm::vec4(0, 0, -1, 0);
    struct Case {
        const char* glsl;
        glm::vec4 (*cpu)(glm::vec4, glm::vec4);
    };
    const Case cases[] = {
        {"vec4 probe(vec4 a, vec4 b) { vec3 n = normalize3(vec3(a.x, a.y, a.z));"
         " return vec4(n.x, n.y, n.z, dot3(vec3(a.x, a.y, a.z), vec3(b.x, b.y, b.z))); }",
         [](glm::vec4 a, glm::vec4 b) {
             glm::vec3 n = shader::normalize3(glm::vec3(a));
             return glm::vec4(n, shader::dot3(glm::vec3(a), glm::vec3(b)));
         }},
        {"vec4 probe(vec4 a, vec4 b) { vec2 p = paraboloidPoint(vec3(a.x, a.y, a.z));"
         " vec3 c = ycbcrToRgb(a.w, b.x * 0.1f, b.y * 0.1f); return vec4(p.x, p.y, c.x, c.y + c.z); }",
         [](glm::vec4 a, glm::vec4 b) {
             glm::vec2 p = shader::paraboloidPoint(glm::vec3(a));
             glm::vec3 c = shader::ycbcrToRgb(a.w, b.x * 0.1f, b.y * 0.1f);
             return glm::vec4(p.x, p.y, c.x, c.y + c.z);
         }},
        {"vec4 probe(vec4 a, vec4 b) { vec3 w = barycentric(vec2(a.x, a.y), vec2(a.z, a.w),"
         " vec2(b.x, b.y), vec2(b.z, b.w)); return vec4(w.x, w.y, w.z, a.x / b.w); }",
         [](glm::vec4 a, glm::vec4 b) {
             glm::vec3 w = shader::barycentric(glm::vec2(a.x, a.y), glm::vec2(a.z, a.w), glm::vec2(b.x, b.y),
                                               glm::vec2(b.z, b.w));
             return glm::vec4(w, a.x / b.w);
         }},
    };
    for (const Case& c : cases) {
        auto gl = gpu::runProbe({"lanes.glsl", "btf_common.glsl"}, c.glsl, a, b);
        int differing = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            glm::vec4 e = c.cpu(a[i], b[i]);
            for (int k = 0; k < 4; ++k) {
                bool same = std::bit_cast<std::uint32_t>(e[k]) == std::bit_cast<std::uint32_t>(gl[i][k]) ||
                            (std::isnan(e[k]) && std::isnan(gl[i][k]));
                differing += !same;
            }
        }
        EXPECT_EQ(differing, 0) << c.glsl;
    }
}

// The parity scenes, each with the terrain tessellation (a factor on the
// scene's resolution) of the suite before the oracle had llvmpipe's clipper
// (finer triangles moved the clip boundary to the image's edges, so that
// half of each scene's pixels were compared); kept, so that both coarse and
// fine meshes are clipped.
struct ParityScene {
    const char* name;
    int tessellation;
    // Fractional coverage's pass 2 keeps at least this many replayed
    // fragments (about half of what was measured: the scene's outline is
    // partial); -1 where the scene has one grass pass (silhouettes off, or
    // the paper's discard).
    int pass2Kept = -1;
};
std::ostream& operator<<(std::ostream& o, const ParityScene& p) {
    return o << p.name;
}

class Parity : public ::testing::TestWithParam<ParityScene> {};

// Replay bit-identical; on llvmpipe, with its clipper in the oracle, the
// whole pipeline too, on every pixel. Returns the report, for what a test
// asks of its own scene.
ParityReport expectParity(const Frame& f, const std::string& name) {
    ParityReport r = runParity(f, "");
    // A failure leaves the heat-maps, both frames and summary.json (a second
    // run of the same, deterministic comparison, into the failure folder).
    struct OnFailure {
        const Frame& f;
        std::string name;
        ~OnFailure() {
            if (!::testing::Test::HasFailure()) return;
            const std::filesystem::path d = test::failureDir("parity/" + name);
            runParity(f, d);
            ADD_FAILURE() << name << ": parity heat-maps, the oracle's and GL's frames and summary.json in "
                          << d.string();
        }
    } onFailure{f, name};
    SCOPED_TRACE(r.summary());
    std::printf("%s: pass 2 keeps %zu of %zu replayed fragments\n", name.c_str(),
                std::size_t(r.replayPass2Kept), std::size_t(r.replayPass2Pixels));
    EXPECT_GT(r.replayPixels, 1000u);
    EXPECT_EQ(r.replayDiffering, 0u);
    // Fractional coverage: pass 2's stage replayed on the same fragments
    // (how many it keeps is the scene's: none where no ray leaves the
    // layer; the fractional tests below ask for some).
    EXPECT_EQ(r.replayPass2Pixels, f.effects.fractionalCoverage ? r.replayPixels : 0u);
    EXPECT_EQ(r.replayPass2Differing, 0u);
    // Every step of every fragment replayed.
    EXPECT_EQ(r.stepFragments, r.replayPixels);
    EXPECT_EQ(r.stepMaxUlp.at("output"), 0u);  // replay's own
    if (r.renderer.find("llvmpipe") != std::string::npos) {
        // On llvmpipe every step's value is the oracle's, the layer's exit
        // distance included since layerExit groups its cross term as
        // llvmpipe computes it (docs/parity.md).
        const auto& names = raster::grassStepValues();
        for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(r.stepValueMaxUlp[k], 0u) << names[k].name;
        EXPECT_EQ(r.stepOutsideGlsl, 0u);
        EXPECT_EQ(r.clipper, "llvmpipe");
        EXPECT_EQ(r.coverageDiffering, 0u);
        EXPECT_EQ(r.colorDiffering, 0u);
        EXPECT_EQ(r.depthDiffering, 0u);
        EXPECT_EQ(r.comparedPixels, r.coveredPixels);
        EXPECT_GT(r.coveredPixels, 1000u);
        // What `turf render` gives by default (the guard band), judged
        // against llvmpipe: every differing pixel within GL's rules.
        if (r.hasVerdict) {
            EXPECT_TRUE(r.hasRenderDefault);
            EXPECT_EQ(r.renderDefaultOutside, 0u);
            // Without a verdict only pass 2's keep on one side at a few
            // pixels (measured with fractional coverage the default: 0-5
            // of 17,000-38,000 covered, at the image's sides, where
            // llvmpipe clips triangles the guard band keeps whole).
            EXPECT_EQ(r.renderDefaultNone, f.effects.fractionalCoverage ? r.renderDefaultSilhouette : 0u);
            EXPECT_LE(r.renderDefaultSilhouette * 4000, r.coveredPixels);
        }
    }
    EXPECT_LT(r.maxColorError, 0.05);
    return r;
}

// Replay counts bits (base/ulp.h): a fragment whose colour is -0 where the
// oracle's is +0 differs, by 0 ULP; one whose keep differs is the worst.
TEST(Replay, ASignedZeroIsADifferenceOfZeroUlp) {
    const std::vector<std::vector<float>> oracle = {{0.0f, 0.25f, 0.5f, 1.0f, 0.0f, 0.25f, 0.5f, 1.0f},
                                                    {0.5f, 1.0f, 0.0f, 0.0f, 0.5f, 1.0f, 0.0f, 0.0f}};
    std::vector<std::vector<float>> gpu = oracle;
    gpu[0][0] = -0.0f;
    gpu[1][5] = 0.0f;  // the second fragment discarded
    const auto d = gpu::fragmentDifferences(oracle, gpu, 2);
    ASSERT_EQ(d.size(), 2u);
    EXPECT_TRUE(d[0].bits);
    EXPECT_EQ(d[0].ulp, 0u);
    EXPECT_TRUE(d[1].bits);
    EXPECT_EQ(d[1].ulp, 0xFFFFFFFFu);
    EXPECT_FALSE(gpu::fragmentDifferences(oracle, oracle, 2)[0].bits);
}

TEST_P(Parity, ReplayAndWholePipelineBitIdentical) {
    NEED_GL();
    const ParityScene& p = GetParam();
    Scene s = readScene(test::sceneFile(p.name));
    for (int& r : s.terrain.resolution) r *= p.tessellation;
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    const ParityReport r = expectParity(f, p.name);
    EXPECT_EQ(f.effects.fractionalCoverage, p.pass2Kept >= 0);
    // Every frame of one sample per pixel is judged pixel by pixel, both
    // passes where there are two (Parity.FractionalCoverageAtACrest asked
    // this of crest before fractional coverage was the default).
    if (s.camera.samples == 1 && r.renderer.find("llvmpipe") != std::string::npos) {
        EXPECT_TRUE(r.hasVerdict);
    }
    EXPECT_GE(r.replayPass2Kept, std::uint64_t(std::max(p.pass2Kept, 0)));
}

// Self-shadowing at run time (a BTF baked without shadows) on the tall
// post's scene: replay to the bit, the pipeline as the other scenes.
TEST(Parity, RuntimeSelfShadowsOfAShadowFreeBtf) {
    NEED_GL();
    BakeConfig free = presetConfig("test");
    free.effects.shadows = false;
    Scene s;
    test::loadFrame("tall_shadow", &s);
    for (int& r : s.terrain.resolution) r *= 4;
    Frame f = prepareFrame(s, bakeInMemory(free));
    ASSERT_TRUE(f.effects.selfShadows);
    expectParity(f, "runtime_self_shadows");
}

// Supersampling: every pass jittered alike on both back ends, the same
// host resolve; replay of the first pass (its own uniforms) to the bit.
TEST(Parity, SupersampledFrame) {
    NEED_GL();
    Scene s;
    test::loadFrame("occluders", &s);
    for (int& r : s.terrain.resolution) r *= 2;
    s.camera.samples = 4;
    expectParity(prepareFrame(s, loadAsset(s.grass.btf)), "supersampled");
}

// Fractional coverage's two passes per sample: every pass's partial target
// starts from zero on GL too (a pass that kept the last one's partial
// fragments composites them again), checked at 4 samples per pixel, where
// each pixel's passes differ.
TEST(Parity, SupersampledFractionalCoverage) {
    NEED_GL();
    Scene s;
    test::loadFrame("lawn_fractional", &s);
    s.camera.samples = 4;
    s.camera.width /= 2;  // a quarter of the pixels: the passes are what is tested
    s.camera.height /= 2;
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    ASSERT_TRUE(f.effects.fractionalCoverage);
    EXPECT_GT(expectParity(f, "supersampled fractional coverage").replayPass2Kept, 20u);
}

// The guard-band oracle (what a GPU is compared with) against llvmpipe: the
// pixels of triangles llvmpipe clips differ (their varyings are
// interpolated at new vertices), and nothing else does.
TEST(Parity, GuardBandDiffersOnlyOnTrianglesLlvmpipeClips) {
    NEED_GL();
    Scene s;
    test::loadFrame("occluders", &s);
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    ParityReport r = runParity(f, "", ParityClipper::GuardBand);
    SCOPED_TRACE(r.summary());
    EXPECT_EQ(r.clipper, "guard band");
    EXPECT_EQ(r.replayDiffering, 0u);
    if (r.renderer.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not llvmpipe";
    EXPECT_EQ(r.coverageDiffering, 0u);
    EXPECT_EQ(r.differingEdge + r.differingOther, 0u);
    EXPECT_GT(r.differingClipped,
              1000u);  // the scene's clipping is real: else the clipper test proves nothing
    EXPECT_LT(r.comparedPixels, r.coveredPixels);
    // Every pixel the guard band changes gets a verdict from llvmpipe's own
    // inputs (lab/pixel_verdict.h), no pixel excused for where it lies: all
    // within GL's rules, none outside; occluder pixels have none yet.
    ASSERT_TRUE(r.hasVerdict);
    EXPECT_EQ(r.captureUnlikeRender, 0u);
    EXPECT_EQ(r.verdictOutside, 0u);
    EXPECT_EQ(r.verdictNoCoverageRule + r.verdictStageUnknown, 0u);
    EXPECT_GT(r.verdictInterpolation + r.verdictStage, 1000u);
    EXPECT_LE(r.verdictOccluder, r.verdictDiffering / 10);
}

// The coverage rule on a view of the field's corner against the sky, no
// triangle behind the eye: with the grass drawn a quarter pixel aside
// (the coverage mutation) the pixels it newly covers or uncovers lie
// farther from the oracle's edges than GL lets a sample move: outside.
TEST(Parity, CoverageOffTheEdgeIsOutside) {
    NEED_GL();
    Scene s;
    test::loadFrame("crest", &s);
    s.terrain.kind = "plane";
    s.terrain.size = {2.0f, 2.0f};
    s.terrain.sizeGiven = true;
    s.camera.position = {2.5f, 2.0f, 2.5f};
    s.camera.lookAt = {0.0f, 0.0f, 0.0f};
    s.effects.silhouettes = Toggle::Off;  // with them a discard decides inside the proxy too
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    const ParityReport clean = runParity(f, "", ParityClipper::GuardBand);
    SCOPED_TRACE("clean: " + clean.summary());
    ASSERT_TRUE(clean.hasVerdict);
    EXPECT_EQ(clean.verdictOutside, 0u);
    ::setenv("TURF_GL_MUTATION", "coverage", 1);
    const ParityReport r = runParity(f, "", ParityClipper::GuardBand);
    ::unsetenv("TURF_GL_MUTATION");
    SCOPED_TRACE("coverage mutation: " + r.summary());
    EXPECT_GT(r.verdictOutsideCoverage, 10u);
}

// A fractional frame is judged pass by pass (lab/pixel_verdict.h): with
// the oracle's own passes as "GL's" captures nothing differs; a pass-2
// fragment's alpha moved far, or a pass-1 pixel's red, is outside and named
// by its pass; a frame pixel whose passes both hold the oracle's bits is
// the composite's, unexplained. No GL needed.
TEST(ParityVerdict, FractionalFramesAreJudgedPassByPass) {
    const Frame f = test::fractionalFrame("crest", 120, 80);
    ASSERT_TRUE(f.effects.fractionalCoverage);
    raster::RenderOptions opt;
    opt.captureGrass = opt.coverage = opt.keepPasses = true;
    const raster::RenderOutput o = raster::renderCpu(f, opt);
    ASSERT_EQ(o.grassPasses.size(), 2u);
    const int grassDraw = raster::grassDrawIndex(f);
    std::array<gpu::GlCapture, 2> passes;
    for (std::size_t k = 0; k < 2; ++k) {
        const raster::GrassPassOutput& p = o.grassPasses[k];
        passes[k].width = f.scene.camera.width, passes[k].height = f.scene.camera.height;
        passes[k].color = p.fb.color;
        passes[k].depth = p.fb.depth;
        passes[k].inputs = p.fb.capture;
        passes[k].subpixelBits = 8;
        for (std::size_t i = 0; i < p.coverage.draw.size(); ++i) {
            passes[k].grass.push_back(p.coverage.draw[i] == grassDraw);
            passes[k].inputs[i * shader::kCaptureFloats + 14] =
                0.0f;  // the mark's float, as GL's capture leaves it
        }
    }
    gpu::GlImage gl;
    gl.width = f.scene.camera.width, gl.height = f.scene.camera.height;
    gl.color = o.fb.color;
    gl.depth = o.fb.depth;
    const PixelVerdicts same = judgeFractionalPixels(f, o, gl, passes[0], passes[1], {});
    EXPECT_EQ(same.differing, 0u);
    // A partial pixel (pass 2 drew) and a pixel pass 2 left alone.
    std::size_t partial = 0, whole = 0;
    for (std::size_t i = 0; i < passes[1].grass.size(); ++i) {
        if (passes[1].grass[i] && passes[1].color[i].w > 0.1f && passes[1].color[i].w < 0.9f) partial = i;
        if (!passes[1].grass[i] && passes[0].grass[i]) whole = i;
    }
    ASSERT_GT(partial, 0u);
    ASSERT_GT(whole, 0u);
    auto over = [](glm::vec4 p, glm::vec4 b) {
        const shader::vec4 c =
            shader::coverageOver(shader::vec4(p.x, p.y, p.z, p.w), shader::vec4(b.x, b.y, b.z, b.w));
        return glm::vec4(c.x, c.y, c.z, c.w);
    };
    std::array<gpu::GlCapture, 2> moved = passes;
    gpu::GlImage movedGl = gl;
    moved[1].color[partial].w += 0.25f;
    movedGl.color[partial] = over(moved[1].color[partial], moved[0].color[partial]);
    moved[0].color[whole].x += 0.25f;
    movedGl.color[whole] = moved[0].color[whole];
    const PixelVerdicts v = judgeFractionalPixels(f, o, movedGl, moved[0], moved[1], {});
    EXPECT_EQ(v.differing, 2u);
    EXPECT_EQ(v.outside, 2u);
    EXPECT_EQ(v.pixel[partial], PixelVerdict::Outside);
    EXPECT_EQ(v.pixel[whole], PixelVerdict::Outside);
    // Row-major from the bottom: the first outside pixel is the lower one.
    const char* first = partial < whole ? "pass 2: stage value alpha" : "pass 1: stage value red";
    EXPECT_EQ(v.firstWhat, first);
    // The frame alone moved: both passes the oracle's.
    gpu::GlImage composite = gl;
    composite.color[partial].y += 0.25f;
    const PixelVerdicts c = judgeFractionalPixels(f, o, composite, passes[0], passes[1], {});
    EXPECT_EQ(c.differing, 1u);
    EXPECT_EQ(c.unexplained, 1u);
    EXPECT_EQ(c.pixel[partial], PixelVerdict::NoVerdict);
}

// The verdict can say "outside": each deliberate fault of the GL side
// (gpu/gl_program.cpp, TURF_GL_MUTATION) puts pixels outside GL's rules,
// with the first one named. tests/softpipe_test.sh does the same on softpipe.
TEST(Parity, GlMutationsAreReportedOutside) {
    NEED_GL();
    const Frame f = test::discardFrame("crest");
    // With fractional coverage each pass is judged on its own capture, and
    // the first outside pixel names its pass.
    const Frame fractional = test::fractionalFrame("crest");
#ifdef TURF_SANITIZED_BUILD
    // Under the sanitizers the fractional frame alone (its pass 1 runs the
    // same stage; both frames: a minute there).
    for (const Frame* frame : {&fractional})
#else
    for (const Frame* frame : {&f, &fractional})
#endif
        for (const char* m : {"varying", "coefficient", "coverage", "ycbcr"}) {
            ::setenv("TURF_GL_MUTATION", m, 1);
            const ParityReport r = runParity(*frame, "");
            ::unsetenv("TURF_GL_MUTATION");
            SCOPED_TRACE(std::string(m) + (frame == &f ? "" : ", fractional") + ": " + r.summary());
            ASSERT_TRUE(r.hasVerdict);
            EXPECT_GT(r.verdictOutside, 100u);
            EXPECT_GE(r.firstOutsideX, 0);
            EXPECT_FALSE(r.firstOutsideWhat.empty());
            if (frame == &fractional) {
                EXPECT_EQ(r.firstOutsideWhat.rfind("pass ", 0), 0u) << r.firstOutsideWhat;
            }
            EXPECT_GT(r.firstOutsideBy, 0.0);
        }
}

// llvmpipe's clipper on cameras the scenes do not have: low, wide, looking
// along the ground so that triangles cross the near plane and several sides
// at once (seeded, so any failure is reproducible by its index).
TEST(Parity, LlvmpipeClipperOnRandomCameras) {
    NEED_GL();
    Scene s;
    test::loadFrame("occluders", &s);
    const BtfAsset btf = loadAsset(s.grass.btf);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 8; ++k) {
        s.camera.width = 128;
        s.camera.height = 80;
        s.camera.fovYDeg = 30 + 90 * u(rng);
        s.camera.nearPlane = k % 2 ? 0.01f : 0.3f;
        s.camera.position = {4 * u(rng) - 2, 4 * u(rng) - 2, 0.02f + 0.6f * u(rng)};
        const float a = 6.2831853f * u(rng);
        s.camera.lookAt = s.camera.position + glm::vec3(std::cos(a), std::sin(a), -0.6f * u(rng));
        const Frame f = prepareFrame(s, btf);
        ParityReport r = runParity(f, "");
        SCOPED_TRACE("camera " + std::to_string(k) + ": " + r.summary());
        EXPECT_EQ(r.replayDiffering, 0u);
        if (r.renderer.find("llvmpipe") == std::string::npos) continue;
        EXPECT_EQ(r.coverageDiffering, 0u);
        EXPECT_EQ(r.colorDiffering, 0u);
        EXPECT_EQ(r.depthDiffering, 0u);
        EXPECT_GT(r.coveredPixels, 100u);
    }
}

// The golden scenes and scenes built to be hard: the pole (straight down),
// a view along the triangulation's edges, a low sun beyond the last ring;
// the level of detail and nearest-direction interpolation; the study's
// walking height, low-sun hillside and half-sunk ball; parallax-corrected
// view interpolation with 4 samples per pixel; the pyramid with its level
// of detail far away; the lawns (the field's end), one that sets fractional
// coverage in its file, one seen from outside, one with turned tiling (the
// pyramid and a rock's grass shadow in turned cells); the crest with the
// paper's discard. Fractional coverage, the default, draws two grass
// passes wherever silhouettes are on (the pole's pass 2 keeps none).
INSTANTIATE_TEST_SUITE_P(
    Scenes, Parity,
    ::testing::Values(ParityScene{"flat_top", 1}, ParityScene{"grazing", 4}, ParityScene{"crest", 1, 120},
                      ParityScene{"occluders", 2, 300}, ParityScene{"pole", 8, 0},
                      ParityScene{"low_sun", 2, 80}, ParityScene{"far_field_lod", 4, 100},
                      ParityScene{"nearest", 4, 200}, ParityScene{"walking_height", 4, 120},
                      ParityScene{"hillside_low_sun", 1, 150}, ParityScene{"ball_close_up", 4, 450},
                      ParityScene{"tall_shadow", 4, 180}, ParityScene{"parallax_samples", 1, 120},
                      ParityScene{"pyramid_far", 4, 110}, ParityScene{"lawn_standing", 2, 200},
                      ParityScene{"lawn_fractional", 2, 190}, ParityScene{"lawn_outside", 2, 190},
                      ParityScene{"lawn_turned", 2, 180}, ParityScene{"crest_discard", 1}),
    [](const auto& info) { return std::string(info.param.name); });

// The sun's shadow map of both back ends, texel for texel: the same
// rasterization rules (llvmpipe's) give the same bits; elsewhere the
// differing texels are counted.
TEST(GlRender, ShadowMapIsTheOraclesToTheBit) {
    NEED_GL();
    for (const char* name : {"occluders", "hillside_low_sun", "tall_shadow"}) {
        Frame f = test::loadFrame(name);
        ASSERT_TRUE(f.effects.shadows) << name;
        gpu::GlContext ctx(f.scene.camera.width, f.scene.camera.height);
        gpu::GlRenderer gl(f);
        gl.render(false);
        const std::vector<float> g = gl.shadowMap();
        const raster::ShadowMap c = raster::renderShadowMap(f);
        ASSERT_EQ(g.size(), c.depth.size()) << name;
        std::size_t differ = 0, casters = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            differ += std::bit_cast<std::uint32_t>(g[i]) != std::bit_cast<std::uint32_t>(c.depth[i]);
            casters += c.depth[i] < 1.0f;
        }
        EXPECT_GT(casters, 1000u) << name;
        if (ctx.renderer().find("llvmpipe") != std::string::npos && differ != 0) {
            ADD_FAILURE() << name << ": " << differ
                          << " shadow-map texels differ; GL's map, the oracle's and "
                          << "the difference in "
                          << test::writeFailureImages("shadow_map", name, test::greyImage(c.size, c.size, g),
                                                      test::greyImage(c.size, c.size, c.depth));
        }
        std::printf("%s: shadow map %d^2, %zu caster texels, %zu differ\n", name, c.size, casters, differ);
    }
}

// A whole frame of the default-sized occluders scene: every pixel's colour
// within 0.05 of the oracle's (the bound of a clipped triangle's varyings on
// llvmpipe; a real GPU may differ more in coverage, not here). The bit-exact
// claims are the Parity tests' above.
TEST(GlRender, WholeFrameColourWithinParityBound) {
    NEED_GL();
    Frame f = test::loadFrame("occluders");
    gpu::GlContext ctx(f.scene.camera.width, f.scene.camera.height);
    gpu::GlRenderer gl(f);
    gpu::GlImage img = gl.render();
    raster::RenderOutput cpu = raster::renderCpu(f);
    ASSERT_EQ(img.color.size(), cpu.fb.color.size());
    double worst = 0;
    for (std::size_t i = 0; i < img.color.size(); ++i)
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, double(std::abs(img.color[i][k] - cpu.fb.color[i][k])));
    EXPECT_LT(worst, 0.05);
}

TEST(Viewer, ScriptedRunWritesTheScreenshot) {
    NEED_GL();
    // The viewer's window is GLFW's and needs a display (scripts/test starts
    // Xvfb for this test alone); every other GL test runs headless on EGL.
    if (!std::getenv("DISPLAY")) {
        if (requireGl() && std::getenv("TURF_REQUIRE_VIEWER")) FAIL() << "no DISPLAY for the viewer";
        GTEST_SKIP() << "the viewer's window needs a display (DISPLAY is unset)";
    }
    Frame f = test::loadFrame("crest");
    auto png = std::filesystem::temp_directory_path() / ("turf_view_" + std::to_string(::getpid()) + ".png");
    std::filesystem::remove(png);
    gpu::ViewerOptions opt;
    opt.frames = 12;
    opt.screenshot = png.string();
    EXPECT_EQ(gpu::runViewer(f, opt), 0);
    ASSERT_TRUE(std::filesystem::exists(png));
    EXPECT_GT(std::filesystem::file_size(png), 1000u);
    // The scripted orbit moved the camera: 12 frames of half a degree.
    Frame start = test::loadFrame("crest");
    EXPECT_NE(f.scene.camera.position, start.scene.camera.position);
}

TEST(GlRender, UniformStructsMatch) {
    // The names expanded from the one field list (shaders/interface.glsl) are
    // exactly the linked program's active u_grass uniforms: no field is
    // misspelt, unused or optimised away, and none is missing from the list.
    NEED_GL();
    Frame f = test::loadFrame("occluders");
    gpu::GlContext ctx(16, 16);
    gpu::GlRenderer gl(f);
    auto ours = gpu::GlRenderer::grassUniformNames();
    std::sort(ours.begin(), ours.end());
    EXPECT_EQ(gl.activeGrassUniforms(), ours);
}

namespace {

// `turf ARGS` with DISPLAY unset (and `extraEnv` set), stdout and stderr.
std::pair<int, std::string> turfHeadless(const std::string& extraEnv, const std::string& args) {
    const std::string cmd =
        "env -u DISPLAY " + extraEnv + " '" + std::string(TURF_BINARY) + "' " + args + " 2>&1";
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return {-1, ""};
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int st = pclose(p);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), out};
}

}  // namespace

// Off-screen GL needs no display: the EGL device platform (Mesa's software
// device here, a GPU's on a server), chosen by --gl-device or
// TURF_GL_DEVICE; a device that does not exist is one clear line and exit 1.
TEST(GlContext, HeadlessOnEglWithAChosenDevice) {
    NEED_GL();
    const std::string out = (std::filesystem::temp_directory_path() / "turf_headless.png").string();
    const std::string render =
        "render '" + test::sceneFile("flat_top").string() + "' --backend gl -o '" + out + "'";
    auto [status, text] = turfHeadless("", render);
    EXPECT_EQ(status, 0) << text;
    EXPECT_NE(text.find("EGL device 0 of"), std::string::npos) << text;
    auto [badStatus, badText] = turfHeadless("", "--gl-device 40 " + render);
    EXPECT_EQ(badStatus, 1) << badText;
    EXPECT_NE(badText.find("EGL device(s), 0 to"), std::string::npos) << badText;
    auto [envStatus, envText] = turfHeadless("TURF_GL_DEVICE=x", render);
    EXPECT_EQ(envStatus, 1) << envText;
    EXPECT_NE(envText.find("TURF_GL_DEVICE is \"x\""), std::string::npos) << envText;
}
